// Inputs shared by the benchmarks: building.png and rendered scenes at the sizes of the
// performance targets, each made once per process.
#ifndef LD_PERF_COMMON_HPP
#define LD_PERF_COMMON_HPP

#include <benchmark/benchmark.h>
#include "opencv2/ld.hpp"

#include <string>

namespace ld_perf {

/** The sizes of the scaling table (doc/performance.md): 0.3, 0.76, 2, 8 and 24 megapixels. Index
1 is building.png's size, so that the rendered scene and the photograph can be compared. */
const cv::Size kSizes[] = { { 640, 480 }, { 1072, 712 }, { 1920, 1080 }, { 3840, 2160 }, { 6000, 4000 } };
const int kSizeCount = 5;

/** A facade seen through a barrel lens (p = 1.23, off the Hough grid), 8-bit gray with mild noise:
the kind of picture the method is for. Rendered once per size. */
const cv::Mat& scene(int sizeIndex);

/** building.png from the folder in the environment variable LD_TEST_DATA; empty (and the
benchmark skipped, saying why) when it is not there. */
const cv::Mat& building();

//! The image of a benchmark argument: -1 is building.png, 0..4 index kSizes. Skips the
//! benchmark and returns an empty image when building.png is missing.
const cv::Mat& imageFor(benchmark::State& state, int arg);

//! Names the image in the benchmark's label and reports its pixels per second.
void reportPixels(benchmark::State& state, const cv::Mat& image, int arg);

//! The edge points of an image (stage 1 at the paper's defaults), computed once per image.
struct Edges
{
    std::vector<cv::Point2f> points;
    std::vector<float> orientations;
};
const Edges& edgesFor(int arg);

} // namespace ld_perf

#endif
