// Regressions on real photographs from $LD_TEST_DATA (skipped, saying so, when it is not set).
#include <gtest/gtest.h>
#include "opencv2/ld.hpp"

#include "test_data.hpp"

namespace {

using namespace cv;
using namespace cv::ld;

using ld_test::loadTestImage;

TEST(RealImages, Building)
{
    const Mat img = loadTestImage("building.png");
    if (img.empty())
        GTEST_SKIP() << "LD_TEST_DATA is not set or has no building.png: real-image regression skipped";
    EstimationReport report;
    const DivisionModel model = estimateDivisionModel(img, EstimationParams(), &report);
    // The authors' implementation reports p0 = 1.6, p = 1.638 with 26 lines (DESIGN.md). ld
    // finds p = 2.61: at that value the roof, the floors and the base of this flat facade are
    // straight, while at 1.638 they still bow (doc/tutorial.md shows both). The band below pins
    // ld's own result as a regression; see README "Accuracy" for the comparison.
    EXPECT_GT(report.p, 2.5);
    EXPECT_LT(report.p, 2.7);
    EXPECT_GE(report.numLines, 20);
    EXPECT_LT(report.error, report.error0);
    EXPECT_GT(report.numPoints, 3000);
    EXPECT_NEAR(model.pForImage(img.size()), report.p, 1e-9);
    EXPECT_EQ(report.pValues.size(), 31u);
    EXPECT_EQ(report.houghScores.size(), 31u);
}

TEST(RealImages, BuildingInEveryLayout)
{
    const Mat bgr = loadTestImage("building.png");
    if (bgr.empty())
        GTEST_SKIP() << "LD_TEST_DATA is not set: skipped";
    EstimationReport ref;
    estimateDivisionModel(bgr, EstimationParams(), &ref);
    Mat gray, bgra, deep;
    cvtColor(bgr, gray, COLOR_BGR2GRAY);
    cvtColor(bgr, bgra, COLOR_BGR2BGRA);
    bgr.convertTo(deep, CV_16U, 257.0);
    for (const Mat& img : { gray, bgra, deep })
    {
        EstimationReport r;
        estimateDivisionModel(img, EstimationParams(), &r);
        // the gray conversion rounds differently for 8 and 16 bits; the photograph's lines do not
        // all agree on one p (measured spread 0.04), so that moves p by a few hundredths
        EXPECT_NEAR(r.p, ref.p, 0.06) << "type " << typeToString(img.type());
    }
}

} // namespace
