// Stage 3 benchmarks (Google Benchmark): time and solver iterations of each refinement and model.
//
// No main() here: the perf target links benchmark::benchmark_main (or the module's own perf main)
// and globs every perf/*.cpp. Each benchmark reports, besides its time, the counters
// "iterations" (outer iterations of the solver, RefinementResult::iterations), "p" and "E" (px^2),
// so a run shows at once what a refinement costs and what it reaches. Run e.g.
//   build/bin/ld_perf_module --benchmark_filter=Refine
//
// The lines are made once per scene, by stages 1-2 on a rendered synthetic image, so the
// Refine* benchmarks time stage 3 alone on realistic lines (a few thousand edge points on 20-30
// lines of a 640x480 image); the Estimate* ones time the whole estimate for each option.
// Ceres benchmarks skip, saying why, in a build without Ceres.
#include <benchmark/benchmark.h>
#include "opencv2/ld.hpp"
#include "synthetic_scene.hpp"

#include <map>

namespace {

using namespace cv;
using namespace cv::ld;

//! A rendered scene, its exact model and the lines stages 1-2 find on it, made once.
struct Scene
{
    Mat image;
    DivisionModel truth;
    std::vector<DetectedLine> lines;
    double p0 = 0;
};

enum SceneId
{
    CENTRED = 0,    //!< facade, p = 1 about the image centre
    OFF_CENTRE = 1, //!< checkerboard, p = 1 about a centre 25 px off the image centre
    TWO_PARAM = 2   //!< checkerboard, p = 0.6 and k2 r_max^4 = 0.15, off centre
};

const Scene& scene(SceneId id)
{
    static std::map<int, Scene> cache;
    auto it = cache.find(id);
    if (it != cache.end())
        return it->second;
    SyntheticSceneParams sp;
    sp.noiseSigma = 2.0;
    sp.seed = 5;
    if (id == CENTRED)
    {
        sp.kind = SCENE_FACADE;
        sp.p = 1.0;
    }
    else
    {
        sp.kind = SCENE_CHECKERBOARD;
        sp.p = id == OFF_CENTRE ? 1.0 : 0.6;
        sp.center = imageCenter(sp.size) + Point2d(25, -15);
        if (id == TWO_PARAM)
            sp.k2 = 0.15 / std::pow(maxRadius(sp.size, sp.center), 4);
    }
    Scene s;
    s.image = renderDistortedScene(sp, s.truth);
    const EstimationParams params;
    std::vector<Point2f> points;
    std::vector<float> orientations;
    detectOrientedEdges(s.image, points, orientations, params.cannySigma, params.cannyLow, params.cannyHigh);
    const HoughResult hough = houghDivisionLines(points, orientations, s.image.size(), params);
    s.p0 = hough.p0;
    s.lines = associateEdgePoints(points, orientations, DivisionModel::fromP(hough.p0, s.image.size()), hough.lines,
                                  params);
    return cache.emplace(id, std::move(s)).first->second;
}

void report(benchmark::State& state, const RefinementResult& r)
{
    state.counters["iterations"] = r.iterations;
    state.counters["p"] = r.p;
    state.counters["E"] = r.error;
}

bool skipWithoutCeres(benchmark::State& state)
{
    if (haveCeresRefinement())
        return false;
    state.SkipWithError("this build of ld has no Ceres (rebuild with -DLD_WITH_CERES=ON and libceres-dev)");
    return true;
}

// ---- Stage 3 alone, on fixed lines -----------------------------------------------------------

//! The one-parameter model of the centred scene's lines from its p0: Newton (Algorithm 2) or Ceres.
void refineK1(benchmark::State& state, bool ceres)
{
    if (ceres && skipWithoutCeres(state))
        return;
    const Scene& s = scene(CENTRED);
    const Point2d c = imageCenter(s.image.size());
    const double rMax = maxRadius(s.image.size(), c);
    RefinementResult r;
    for (auto _ : state)
        benchmark::DoNotOptimize(r = ceres ? refineDivisionCeres(s.lines, s.p0, c, rMax)
                                           : refineDivisionNewton(s.lines, s.p0, c, rMax));
    report(state, r);
}
void BM_RefineNewton_K1(benchmark::State& state) { refineK1(state, false); }
void BM_RefineCeres_K1(benchmark::State& state) { refineK1(state, true); }
BENCHMARK(BM_RefineNewton_K1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RefineCeres_K1)->Unit(benchmark::kMillisecond);

//! The extended models: refineDivisionModelCeres of a scene's lines, from the model at its p0.
void refineCeres(benchmark::State& state, SceneId id, int model)
{
    if (skipWithoutCeres(state))
        return;
    const Scene& s = scene(id);
    const DivisionModel start = DivisionModel::fromP(s.p0, s.image.size());
    RefinementResult r;
    for (auto _ : state)
        benchmark::DoNotOptimize(r = refineDivisionModelCeres(s.lines, start, s.image.size(), model));
    report(state, r);
}
void BM_RefineCeres_K1Center(benchmark::State& state) { refineCeres(state, OFF_CENTRE, MODEL_K1_CENTER); }
void BM_RefineCeres_K1K2Center(benchmark::State& state) { refineCeres(state, TWO_PARAM, MODEL_K1K2_CENTER); }
BENCHMARK(BM_RefineCeres_K1Center)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RefineCeres_K1K2Center)->Unit(benchmark::kMillisecond);

// ---- The whole estimate, per option (stage 3 includes its re-association rounds) -------------

void estimate(benchmark::State& state, SceneId id, int refineMethod, int model)
{
    if ((refineMethod != REFINE_NEWTON || model != MODEL_K1) && skipWithoutCeres(state))
        return;
    const Scene& s = scene(id);
    EstimationParams params;
    params.refineMethod = refineMethod;
    params.model = model;
    EstimationReport rep;
    for (auto _ : state)
        benchmark::DoNotOptimize(estimateDivisionModel(s.image, params, rep));
    const RefinementResult& r = (model != MODEL_K1 || refineMethod == REFINE_CERES) ? rep.ceres : rep.newton;
    report(state, r);
    state.counters["refine_ms"] = rep.timings.refine;
    state.counters["centre_error_px"] = cv::norm(rep.ceres.iterations ? rep.ceres.model.center - s.truth.center
                                                                      : rep.newton.model.center - s.truth.center);
}

void BM_Estimate_Newton_K1(benchmark::State& state) { estimate(state, CENTRED, REFINE_NEWTON, MODEL_K1); }
void BM_Estimate_Ceres_K1(benchmark::State& state) { estimate(state, CENTRED, REFINE_CERES, MODEL_K1); }
void BM_Estimate_Both_K1(benchmark::State& state) { estimate(state, CENTRED, REFINE_BOTH, MODEL_K1); }
void BM_Estimate_Ceres_K1Center(benchmark::State& state) { estimate(state, OFF_CENTRE, REFINE_CERES, MODEL_K1_CENTER); }
void BM_Estimate_Ceres_K1K2Center(benchmark::State& state)
{
    estimate(state, TWO_PARAM, REFINE_CERES, MODEL_K1K2_CENTER);
}
BENCHMARK(BM_Estimate_Newton_K1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Estimate_Ceres_K1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Estimate_Both_K1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Estimate_Ceres_K1Center)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Estimate_Ceres_K1K2Center)->Unit(benchmark::kMillisecond);

} // namespace
