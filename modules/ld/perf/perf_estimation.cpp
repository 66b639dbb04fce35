// Stages 1-3 and the whole estimate on rendered scenes of 0.3 to 2 megapixels.
#include "perf_precomp.hpp"

namespace opencv_test {
namespace {

typedef TestBaseWithParam<Size> EstimateSize;
#define LD_PERF_SIZES Values(Size(640, 480), Size(1072, 712), Size(1920, 1080))

PERF_TEST_P(EstimateSize, Stage1_Edges, LD_PERF_SIZES)
{
    const Mat image = perfScene(GetParam());
    std::vector<Point2f> points;
    std::vector<float> orientations;
    TEST_CYCLE() detectOrientedEdges(image, points, orientations);
    ASSERT_FALSE(points.empty());
    SANITY_CHECK_NOTHING();
}

PERF_TEST_P(EstimateSize, Stage2_Hough, LD_PERF_SIZES)
{
    const Mat image = perfScene(GetParam());
    std::vector<Point2f> points;
    std::vector<float> orientations;
    detectOrientedEdges(image, points, orientations);
    const EstimationParams params;
    HoughResult r;
    TEST_CYCLE() r = houghDivisionLines(points, orientations, image.size(), params);
    ASSERT_FALSE(r.lines.empty());
    SANITY_CHECK_NOTHING();
}

PERF_TEST_P(EstimateSize, Estimate, LD_PERF_SIZES)
{
    const Mat image = perfScene(GetParam());
    const EstimationParams params;
    EstimationReport report;
    DivisionModel model;
    TEST_CYCLE() model = estimateDivisionModel(image, params, report);
    EXPECT_NEAR(model.pForImage(image.size()), 1.23, 0.05);
    SANITY_CHECK_NOTHING();
}

} // namespace
} // namespace opencv_test
