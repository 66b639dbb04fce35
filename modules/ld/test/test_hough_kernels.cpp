// The Hough voting kernels compiled for SSE4.1 against the baseline ones (src/
// hough_kernels_sse41.cpp): the same planes, hence the same peaks, bit for bit, with and
// without a threshold, and the same second votes when a threshold proves too high. The library
// picks one at run time; this test builds both, so a machine with SSE4.1 checks the pair.
#include "test_precomp.hpp"
#include "synthetic_scene.hpp"
#include "hough_accumulator.hpp"

namespace opencv_test {
namespace {
namespace hough = cv::ld::detail;  // not cv::detail

struct Edges
{
    hough::CenteredEdges centered;
    double rMax;
    Point2d center;
};

Edges sceneEdges(int kind, Size size, double p, double noise, int seed)
{
    DivisionModel truth;
    const Mat image = renderDistortedScene(SyntheticSceneParams(kind, size, p, noise, seed), truth);
    std::vector<Point2f> points;
    std::vector<float> orientations;
    detectOrientedEdges(image, points, orientations);
    Edges e;
    e.center = imageCenter(size);
    e.rMax = maxRadius(size, e.center);
    e.centered = hough::centerEdges(points, orientations, e.center);
    return e;
}

void expectSamePeaks(const std::vector<hough::HoughPeak>& a, const std::vector<hough::HoughPeak>& b)
{
    ASSERT_EQ(a.size(), b.size());
    for (size_t k = 0; k < a.size(); ++k)
    {
        EXPECT_EQ(a[k].votes, b[k].votes) << "line " << k;
        EXPECT_EQ(a[k].row, b[k].row) << "line " << k;
        EXPECT_EQ(a[k].cell, b[k].cell) << "line " << k;
    }
}

TEST(HoughKernels, Sse41VotesAreTheBaselineVotesBitForBit)
{
    if (!checkHardwareSupport(CV_CPU_SSE4_1))
        GTEST_SKIP() << "this processor has no SSE4.1";
    const EstimationParams params;
    const hough::HoughGeometry geometry(params.angleStep, params.distanceStep, params.maxAngle);
    std::unique_ptr<hough::HoughAccumulator> fast = hough::sse41::createHoughAccumulator(geometry);
    if (!fast)
        GTEST_SKIP() << "this build has no SSE4.1 kernels (LD_SSE41_KERNELS=OFF, or not x86 with GCC/Clang)";
    std::unique_ptr<hough::HoughAccumulator> base = hough::baseline::createHoughAccumulator(geometry);

    struct Case { int kind; Size size; double p; double noise; };
    const Case cases[] = { { 0, Size(640, 480), 1.2, 1.0 }, { 1, Size(800, 600), 2.4, 2.0 },
                           { 2, Size(1072, 712), 0.5, 0.0 }, { 0, Size(1280, 720), 2.9, 3.0 } };
    int seed = 77;
    for (const Case& c : cases)
    {
        const Edges e = sceneEdges(c.kind, c.size, c.p, c.noise, seed);
        seed += 12;
        ASSERT_GT(e.centered.size(), 1000u);
        for (double p : { 0.0, c.p, 3.0 })
        {
            const double k1 = DivisionModel::fromPWithCenter(p, e.center, e.rMax).k1;
            // Unthresholded (the reference), with the preview's own threshold, with a fair hint, and
            // with a hint far too high (the second vote) -- every path of vote().
            std::vector<hough::HoughPeak> reference;
            base->vote(e.centered, k1, params.maxLines, params.minAngleSep, params.minDistanceSep, reference, 0.f,
                       false);
            ASSERT_EQ((int)reference.size(), params.maxLines);
            const float fair = 0.85f * reference.back().votes, tooHigh = 3.f * reference.back().votes;
            for (int path = 0; path < 4; ++path)
            {
                SCOPED_TRACE(cv::format("kind %d p %.1f path %d", c.kind, p, path));
                const float hint = path == 2 ? fair : path == 3 ? tooHigh : 0.f;
                const bool preview = path != 0;
                std::vector<hough::HoughPeak> a, b;
                const double sa = base->vote(e.centered, k1, params.maxLines, params.minAngleSep,
                                             params.minDistanceSep, a, hint, preview);
                const double sb = fast->vote(e.centered, k1, params.maxLines, params.minAngleSep,
                                             params.minDistanceSep, b, hint, preview);
                EXPECT_EQ(sa, sb);
                expectSamePeaks(a, b);
                expectSamePeaks(reference, b);
                EXPECT_EQ(base->distanceOfCell(a[0].cell), fast->distanceOfCell(b[0].cell));
            }
        }
        EXPECT_EQ(base->fallbacks(), fast->fallbacks());
    }
    EXPECT_GT(fast->fallbacks(), 0);  // the too-high hints took the second vote
}

} // namespace
} // namespace opencv_test
