// Benchmarks of stage 4: making the maps, and undistorting with them against cv::remap alone.
#include "perf_common.hpp"
#include "synthetic_scene.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <map>

namespace {

using namespace cv;
using namespace cv::ld;

const Size kMapSizes[] = { { 1072, 712 }, { 1920, 1080 }, { 6000, 4000 } };

void mapArgs(benchmark::internal::Benchmark* b)
{
    for (int s = 0; s < 3; ++s)
        for (int type : { CV_32FC1, CV_16SC2 })
            b->Args({ s, type });
    b->Unit(benchmark::kMillisecond)->UseRealTime();
}

//! A strong barrel model (p = 1.5) about the image centre, what an estimate typically returns.
DivisionModel modelFor(Size size) { return DivisionModel::fromP(1.5, size); }

void setLabel(benchmark::State& state, Size size, int type)
{
    state.SetLabel(format("%dx%d %s", size.width, size.height, type == CV_32FC1 ? "CV_32FC1" : "CV_16SC2"));
    state.counters["px_per_s"] =
        benchmark::Counter((double)size.area(), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Stage4_InitMap(benchmark::State& state)
{
    const Size size = kMapSizes[state.range(0)];
    const int type = (int)state.range(1);
    const DivisionModel model = modelFor(size);
    Mat map1, map2;
    for (auto _ : state)
        initUndistortDivisionMap(model, size, type, map1, map2);
    setLabel(state, size, type);
}
BENCHMARK(BM_Stage4_InitMap)->Apply(mapArgs);

//! A BGR frame of the given size (a rendered scene: realistic content for the interpolation).
Mat frameFor(Size size)
{
    SyntheticSceneParams sp;
    sp.size = size;
    sp.color = true;
    sp.p = 1.5;
    DivisionModel truth;
    return renderDistortedScene(sp, truth);
}

const Mat& frameCached(int sizeIndex)
{
    static std::map<int, Mat> frames;
    Mat& frame = frames[sizeIndex];
    if (frame.empty())
        frame = frameFor(kMapSizes[sizeIndex]);
    return frame;
}

/* Undistorting a frame with maps made once (the video case, as samples/ld_video does): ld's part
per frame is cv::remap with ld's maps, nothing else. The reference is cv::remap with the maps
OpenCV's own cv::initUndistortRectifyMap makes for the same distortion (ld's rational-model
export): same call, same size and type, so the ratio shows whether ld's maps cost more to apply. */
void remapWith(benchmark::State& state, bool ldMaps)
{
    const Size size = kMapSizes[state.range(0)];
    const int type = (int)state.range(1);
    const Mat& frame = frameCached((int)state.range(0));
    const DivisionModel model = modelFor(size);
    Mat map1, map2, out;
    if (ldMaps)
        initUndistortDivisionMap(model, size, type, map1, map2);
    else
    {
        const OpenCVCameraExport cam = exportRationalModel(model, size);
        initUndistortRectifyMap(cam.cameraMatrix, cam.distCoeffs, noArray(), cam.cameraMatrix, size, type, map1, map2);
    }
    for (auto _ : state)
        remap(frame, out, map1, map2, INTER_LINEAR, BORDER_CONSTANT);
    setLabel(state, size, type);
}
void BM_Stage4_RemapLdMaps(benchmark::State& state) { remapWith(state, true); }
void BM_Stage4_RemapOpenCVMaps(benchmark::State& state) { remapWith(state, false); }
BENCHMARK(BM_Stage4_RemapLdMaps)->Apply(mapArgs);
BENCHMARK(BM_Stage4_RemapOpenCVMaps)->Apply(mapArgs);

//! undistortDivision: maps and remap on every call (one photograph).
void BM_Stage4_UndistortDivision(benchmark::State& state)
{
    const Size size = kMapSizes[state.range(0)];
    const Mat& frame = frameCached((int)state.range(0));
    const DivisionModel model = modelFor(size);
    Mat out;
    for (auto _ : state)
        undistortDivision(frame, out, model);
    setLabel(state, size, CV_32FC1);
}
BENCHMARK(BM_Stage4_UndistortDivision)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

} // namespace
