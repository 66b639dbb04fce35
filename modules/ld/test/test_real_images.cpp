// Regressions on real photographs from $LD_TEST_DATA (skipped, saying so, when it is not set).
#include "test_precomp.hpp"

#include "test_data.hpp"

namespace opencv_test {
namespace {

using ld_test::loadTestImage;

TEST(RealImages, Building)
{
    const Mat img = loadTestImage("building.png");
    if (img.empty())
        GTEST_SKIP() << "LD_TEST_DATA is not set or has no building.png: real-image regression skipped";
    EstimationReport report;
    const DivisionModel model = estimateDivisionModel(img, EstimationParams(), &report);
    // No truth is known for this photograph (DESIGN.md: its facade may be curved; its long
    // horizontals want p = 2.6, its verticals 1.6), so nothing pins its p: accuracy is tested
    // against calibrated truth in test/realgt_accuracy.cpp. What holds for any answer: a barrel
    // correction of a photo full of lines, E lowered, and the report consistent with the model.
    EXPECT_GT(report.p, 1.0);
    EXPECT_GE(report.numLines, 20);
    EXPECT_LT(report.error, report.error0);
    EXPECT_GT(report.numPoints, 3000);
    EXPECT_NEAR(model.pForImage(img.size()), report.p, 1e-9);
    EXPECT_EQ(report.pValues.size(), 31u);
    EXPECT_EQ(report.houghScores.size(), 31u);
    EXPECT_GT(report.pStd, 0.0);
}

TEST(RealImages, BuildingInEveryLayout)
{
    const Mat bgr = loadTestImage("building.png");
    if (bgr.empty())
        GTEST_SKIP() << "LD_TEST_DATA is not set: skipped";
    EstimationReport ref;
    estimateDivisionModel(bgr, EstimationParams(), &ref);
    // The same picture as 8-bit BGR, BGRA, 16-bit and float: the same answer (the issue: within
    // 0.005 in p; the colour is converted to grey at 16 bits whatever the input's depth).
    Mat bgra, deep, real;
    cvtColor(bgr, bgra, COLOR_BGR2BGRA);
    bgr.convertTo(deep, CV_16U, 257.0);
    bgr.convertTo(real, CV_32F, 1.0 / 255.0);
    for (const Mat& img : { bgra, deep, real })
    {
        EstimationReport r;
        estimateDivisionModel(img, EstimationParams(), &r);
        EXPECT_NEAR(r.p, ref.p, 0.005) << "type " << typeToString(img.type());
    }
    // A grey version is another picture (rounded to 8 bits by whoever made it): the photograph's
    // lines do not all agree on one p (measured spread 0.04), so that moves p by a few hundredths.
    Mat gray;
    cvtColor(bgr, gray, COLOR_BGR2GRAY);
    EstimationReport r;
    estimateDivisionModel(gray, EstimationParams(), &r);
    EXPECT_NEAR(r.p, ref.p, 0.06);
}

TEST(RealImages, ThePictureInEveryDepthGivesOneAnswer)
{
    /* Photos whose answer as float differed from their 8-bit answer before float pictures were read
    as their levels (pictureLevels): a few of 20000 edge points moved, and with them a near tie of
    two Hough values (left5: p = -0.006 as 8-bit, -0.104 as float) or a flat curve's choice of start
    (left15: -0.022 and 0.459). The same picture in any depth and scale now gives the same answer,
    bit for bit; so does its grey version in 8 and 16 bits and float. */
    for (const char* name : { "realgt/webcam960/left5.jpg", "realgt/webcam960/left15.jpg" })
    {
        const Mat bgr = loadTestImage(name, IMREAD_COLOR);
        if (bgr.empty())
            GTEST_SKIP() << "LD_TEST_DATA is not set or has no " << name << ": skipped";
        Mat grey;
        cvtColor(bgr, grey, COLOR_BGR2GRAY);
        for (const Mat& picture : { bgr, grey })
        {
            EstimationReport ref;
            estimateDivisionModel(picture, EstimationParams(), &ref);
            Mat deep, unit, whole, unit16;
            picture.convertTo(deep, CV_16U, 257.0);
            picture.convertTo(unit, CV_32F, 1.0 / 255.0);
            picture.convertTo(whole, CV_32F);           // numpy's astype(float32)
            deep.convertTo(unit16, CV_32F, 1.0 / 65535.0);
            for (const Mat& img : { deep, unit, whole, unit16 })
            {
                EstimationReport r;
                estimateDivisionModel(img, EstimationParams(), &r);
                EXPECT_EQ(r.p, ref.p) << name << " " << typeToString(picture.type()) << " as " << typeToString(img.type());
                EXPECT_EQ(r.numPoints, ref.numPoints) << name << " as " << typeToString(img.type());
            }
        }
    }
}

} // namespace
} // namespace opencv_test
