// Benchmarks of the estimate, stage by stage and whole, on building.png and on rendered scenes of
// 0.3 to 24 megapixels (the scaling table of doc/performance.md). Wall time (the stages use
// cv::parallel_for_), with the image's pixels per second as a counter.
//
// Argument: -1 = building.png (LD_TEST_DATA), 0..4 = ld_perf::kSizes. Run e.g.
//   LD_TEST_DATA=/path/to/data build/bin/ld_perf --benchmark_filter='Estimate/'
#include "perf_common.hpp"

#include <map>

namespace {

using namespace cv;
using namespace cv::ld;
using ld_perf::imageFor;
using ld_perf::reportPixels;

void imageArgs(benchmark::internal::Benchmark* b)
{
    b->Arg(-1);
    for (int i = 0; i < ld_perf::kSizeCount; ++i)
        b->Arg(i);
    b->Unit(benchmark::kMillisecond)->UseRealTime();
}

// Stage 1: edges and their orientations.
void BM_Stage1_Edges(benchmark::State& state)
{
    const int arg = (int)state.range(0);
    const Mat& image = imageFor(state, arg);
    if (image.empty())
        return;
    std::vector<Point2f> points;
    std::vector<float> orientations;
    for (auto _ : state)
        detectOrientedEdges(image, points, orientations);
    reportPixels(state, image, arg);
    state.counters["edge_points"] = (double)points.size();
}
BENCHMARK(BM_Stage1_Edges)->Apply(imageArgs);

// Stage 2a: the improved Hough transform, with the default search of p and with the exhaustive one.
void hough(benchmark::State& state, bool fast)
{
    const int arg = (int)state.range(0);
    const Mat& image = imageFor(state, arg);
    if (image.empty())
        return;
    const ld_perf::Edges& e = ld_perf::edgesFor(arg);
    EstimationParams params;
    params.fastSearch = fast;
    HoughResult r;
    for (auto _ : state)
        r = houghDivisionLines(e.points, e.orientations, image.size(), params);
    reportPixels(state, image, arg);
    int scored = 0;
    for (double s : r.scores)
        scored += !std::isnan(s);
    state.counters["p_scored"] = scored;
    state.counters["p0"] = r.p0;
}
void BM_Stage2_HoughFast(benchmark::State& state) { hough(state, true); }
void BM_Stage2_HoughExhaustive(benchmark::State& state) { hough(state, false); }
BENCHMARK(BM_Stage2_HoughFast)->Apply(imageArgs);
BENCHMARK(BM_Stage2_HoughExhaustive)->Apply(imageArgs);

//! Stage 2a's result for an image, made once (with the coarse-to-fine search: the same p0 and
//! lines as the exhaustive one, in a fraction of the time).
const HoughResult& houghFor(int arg, Size size)
{
    static std::map<int, HoughResult> cache;
    auto it = cache.find(arg);
    if (it != cache.end())
        return it->second;
    const ld_perf::Edges& e = ld_perf::edgesFor(arg);
    EstimationParams params;
    params.fastSearch = true;
    return cache.emplace(arg, houghDivisionLines(e.points, e.orientations, size, params)).first->second;
}

//! What stages 2b and 3 start from: the image of the benchmark's argument, its edge points, its
//! Hough result (houghFor) and the model at its p0; made once per image.
struct AtP0
{
    int arg;
    const Mat* image;
    const ld_perf::Edges* edges;
    const HoughResult* hough;
    DivisionModel model;
};

//! The start of the benchmark's image; null (the benchmark skipped) when there is no image.
const AtP0* atP0(benchmark::State& state)
{
    static std::map<int, AtP0> cache;
    const int arg = (int)state.range(0);
    const Mat& image = imageFor(state, arg);
    if (image.empty())
        return nullptr;
    auto it = cache.find(arg);
    if (it == cache.end())
    {
        const HoughResult& h = houghFor(arg, image.size());
        const AtP0 start{ arg, &image, &ld_perf::edgesFor(arg), &h, DivisionModel::fromP(h.p0, image.size()) };
        it = cache.emplace(arg, start).first;
    }
    return &it->second;
}

// Stage 2b: association of the edge points to the Hough lines at p0.
void BM_Stage2_Association(benchmark::State& state)
{
    const AtP0* s = atP0(state);
    if (!s)
        return;
    const EstimationParams params;
    std::vector<DetectedLine> lines;
    for (auto _ : state)
        lines = associateEdgePoints(s->edges->points, s->edges->orientations, s->model, s->hough->lines, params);
    reportPixels(state, *s->image, s->arg);
    state.counters["lines"] = (double)lines.size();
}
BENCHMARK(BM_Stage2_Association)->Apply(imageArgs);

// Stage 3 (one round): the damped Newton refinement on the lines associated at p0. The estimate
// runs it up to 9 times, each after a re-association (see BM_Estimate's refine_ms).
void BM_Stage3_NewtonRound(benchmark::State& state)
{
    const AtP0* s = atP0(state);
    if (!s)
        return;
    const EstimationParams params;
    const std::vector<DetectedLine> lines =
        associateEdgePoints(s->edges->points, s->edges->orientations, s->model, s->hough->lines, params);
    const Point2d c = imageCenter(s->image->size());
    RefinementResult r;
    for (auto _ : state)
        r = refineDivisionNewton(lines, s->hough->p0, c, maxRadius(s->image->size(), c), params);
    reportPixels(state, *s->image, s->arg);
    state.counters["newton_iterations"] = r.iterations;
}
BENCHMARK(BM_Stage3_NewtonRound)->Apply(imageArgs);

/* The whole estimate (stages 1-3, as estimateDivisionModel runs them). The counters give the
stage times of the last run from EstimationReport::timings, so one line of the table shows where
the time goes. */
void estimate(benchmark::State& state, bool fast, bool reduce = true)
{
    const int arg = (int)state.range(0);
    const Mat& image = imageFor(state, arg);
    if (image.empty())
        return;
    EstimationParams params;
    params.fastSearch = fast;
    params.reduceLargeImages = reduce;
    EstimationReport rep;
    for (auto _ : state)
    {
        try
        {
            estimateDivisionModel(image, params, rep);
        }
        catch (const cv::Exception& ex)
        {
            state.SkipWithError(ex.what());
            return;
        }
    }
    reportPixels(state, image, arg);
    state.counters["edges_ms"] = rep.timings.edges;
    state.counters["hough_ms"] = rep.timings.hough;
    state.counters["association_ms"] = rep.timings.association;
    state.counters["refine_ms"] = rep.timings.refine;
    state.counters["p"] = rep.p;
    state.counters["lines"] = rep.numLines;
    state.counters["working_width"] = rep.workingSize.width;
}
// BM_Estimate: the coarse-to-fine search of p, the default of EstimationParams (fastSearch);
// BM_EstimateExhaustive: every p of the grid (the paper's Algorithm 1). Both with the defaults'
// working size: from 1920x1080 up, the photo is estimated halved (working_scale.cpp).
// BM_EstimateFullResolution: the default search at the photo's own size (--full-resolution), the
// method's growth with the pixels (doc/performance.md's growth table).
void BM_Estimate(benchmark::State& state) { estimate(state, true); }
void BM_EstimateExhaustive(benchmark::State& state) { estimate(state, false); }
void BM_EstimateFullResolution(benchmark::State& state) { estimate(state, true, false); }
BENCHMARK(BM_Estimate)->Apply(imageArgs);
BENCHMARK(BM_EstimateExhaustive)->Apply(imageArgs);
BENCHMARK(BM_EstimateFullResolution)->Apply(imageArgs);

} // namespace
