#include "perf_common.hpp"
#include "synthetic_scene.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <map>

namespace ld_perf {

const cv::Mat& scene(int sizeIndex)
{
    static std::map<int, cv::Mat> cache;
    auto it = cache.find(sizeIndex);
    if (it != cache.end())
        return it->second;
    const cv::ld::SyntheticSceneParams sp(cv::ld::SCENE_FACADE, kSizes[sizeIndex], 1.23, 2.0, 7);
    cv::ld::DivisionModel truth;
    return cache.emplace(sizeIndex, cv::ld::renderDistortedScene(sp, truth)).first->second;
}

const cv::Mat& building()
{
    static const cv::Mat image = [] {
        const char* dir = std::getenv("LD_TEST_DATA");
        return dir ? cv::imread(std::string(dir) + "/building.png", cv::IMREAD_UNCHANGED) : cv::Mat();
    }();
    return image;
}

const cv::Mat& imageFor(benchmark::State& state, int arg)
{
    if (arg >= 0)
        return scene(arg);
    const cv::Mat& b = building();
    if (b.empty())
        state.SkipWithError("building.png not found: set LD_TEST_DATA to the folder that holds it");
    return b;
}

void reportPixels(benchmark::State& state, const cv::Mat& image, int arg)
{
    const double pixels = (double)image.total();
    state.SetLabel(arg < 0 ? "building.png" : cv::format("synthetic %dx%d", image.cols, image.rows));
    state.counters["Mpx"] = pixels / 1e6;
    state.counters["px_per_s"] = benchmark::Counter(pixels, benchmark::Counter::kIsIterationInvariantRate);
}

const Edges& edgesFor(int arg)
{
    static std::map<int, Edges> cache;
    auto it = cache.find(arg);
    if (it != cache.end())
        return it->second;
    const cv::Mat& image = arg >= 0 ? scene(arg) : building();
    Edges e;
    cv::ld::detectOrientedEdges(image, e.points, e.orientations);
    return cache.emplace(arg, std::move(e)).first->second;
}

} // namespace ld_perf
