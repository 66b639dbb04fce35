// The performance tests inside OpenCV (opencv_perf_ld: ocv_define_module with BUILD_PERF_TESTS=ON),
// in OpenCV's PERF_TEST_P style. The standalone build times the same stages with Google Benchmark
// instead (bin/ld_perf, modules/ld/bench/), whose figures doc/performance.md quotes.
#ifndef LD_PERF_PRECOMP_HPP
#define LD_PERF_PRECOMP_HPP

#include "opencv2/ts.hpp"
#include "opencv2/ld.hpp"
#include "synthetic_scene.hpp"

namespace opencv_test {
using namespace perf;
using namespace cv::ld;

//! The scene of the benchmarks (bench/perf_common.cpp): a facade seen through a barrel lens
//! (p = 1.23, off the Hough grid), 8-bit grey with mild noise.
inline Mat perfScene(Size size)
{
    DivisionModel truth;
    return renderDistortedScene(SyntheticSceneParams(SCENE_FACADE, size, 1.23, 2.0, 7), truth);
}

} // namespace opencv_test

#endif
