// The size the estimate works at (src/working_scale.cpp): a large photo is halved until its
// diagonal is the method's, and the model and the report come back in the photo's pixels.
#include "test_precomp.hpp"
#include "test_scene_case.hpp"
#include "working_scale.hpp"

namespace opencv_test {
namespace {

using cv::ld::detail::WorkingScale;

TEST(WorkingScale, HalvesUntilTheDiagonalIsTheMethods)
{
    // diagonal <= 1621 px stays; above, halved as often as it takes
    EXPECT_EQ(WorkingScale(Size(1000, 750), true).workingSize(), Size(1000, 750));
    EXPECT_EQ(WorkingScale(Size(1072, 712), true).workingSize(), Size(1072, 712));
    EXPECT_EQ(WorkingScale(Size(1280, 960), true).workingSize(), Size(1280, 960)); // diagonal 1600
    EXPECT_EQ(WorkingScale(Size(2000, 1500), true).workingSize(), Size(1000, 750));
    EXPECT_EQ(WorkingScale(Size(1920, 1080), true).workingSize(), Size(960, 540));
    EXPECT_EQ(WorkingScale(Size(1280, 1280), true).workingSize(), Size(640, 640)); // diagonal 1810
    EXPECT_EQ(WorkingScale(Size(4000, 3000), true).workingSize(), Size(1000, 750));
    EXPECT_EQ(WorkingScale(Size(4000, 3000), true).factor(), 4.0);
    EXPECT_EQ(WorkingScale(Size(4000, 3000), false).workingSize(), Size(4000, 3000));
    EXPECT_EQ(WorkingScale(Size(4000, 3000), false).factor(), 1.0);
    // an odd side rounds: lengths scale by the geometric mean of the two axes' factors
    EXPECT_EQ(WorkingScale(Size(2001, 1501), true).workingSize(), Size(1000, 750));
    EXPECT_DOUBLE_EQ(WorkingScale(Size(2001, 1501), true).lengthScale(), std::sqrt(2.001 * (1501.0 / 750)));
    EXPECT_EQ(WorkingScale(Size(2000, 1500), true).lengthScale(), 2.0);
    // never below stage 1's 8 px across: a strip is halved only as far as that
    EXPECT_EQ(WorkingScale(Size(5000, 20), true).workingSize(), Size(2500, 10));
    EXPECT_EQ(WorkingScale(Size(5000, 10), true).workingSize(), Size(5000, 10));
    EXPECT_TRUE(WorkingScale(Size(1000, 750), true).note().empty());
    EXPECT_NE(WorkingScale(Size(2001, 1501), true).note().find("estimated at 1000x750"), std::string::npos)
        << WorkingScale(Size(2001, 1501), true).note();
}

TEST(WorkingScale, PointsLinesAndModelsComeBackAsTheSameScene)
{
    const WorkingScale s(Size(2000, 1500), true);
    // a working pixel is the mean of a 2x2 block: its centre is the block's
    EXPECT_EQ(s.toFrame(Point2f(0, 0)), Point2f(0.5f, 0.5f));
    EXPECT_EQ(s.toFrame(Point2f(999, 749)), Point2f(1998.5f, 1498.5f));
    // a line through two working points goes through their images
    const Point2f a(100.25f, 30.5f), b(700.75f, 610.0f);
    const double angle = std::atan2(b.x - a.x, -(b.y - a.y)); // the normal of a -> b
    HoughLine l;
    l.angle = angle;
    l.distance = -(std::cos(angle) * a.x + std::sin(angle) * a.y);
    const HoughLine m = s.toFrame(l);
    for (const Point2f& q : { s.toFrame(a), s.toFrame(b) })
        EXPECT_NEAR(std::cos(m.angle) * q.x + std::sin(m.angle) * q.y + m.distance, 0.0, 1e-3);
    // the model maps the images of points as it maps the points
    const DivisionModel work = DivisionModel::fromP(1.2, Size(1000, 750));
    const DivisionModel frame = s.toFrame(work);
    EXPECT_EQ(frame.center, imageCenter(Size(2000, 1500)));
    EXPECT_DOUBLE_EQ(frame.k1, work.k1 / 4);
    const Point2d u = work.undistortPoint(Point2d(a));
    const Point2d uf = frame.undistortPoint(Point2d(s.toFrame(a)));
    EXPECT_NEAR(uf.x, 2 * (u.x + 0.5) - 0.5, 1e-3);
    EXPECT_NEAR(uf.y, 2 * (u.y + 0.5) - 0.5, 1e-3);
}

/* A photo twice the method's size: the same lens in more pixels. Rendered natively at 2000x1500
(not resized), so its edges are as sharp as a large sensor's; the model comes back in its pixels
and names the size it was estimated at. */
TEST(WorkingScale, ALargePhotoGivesItsLensInItsOwnPixels)
{
    const ld_test::SceneCase c{ SCENE_FACADE, Size(2000, 1500), 0.87, 3.0, 90, true };
    DivisionModel truth;
    const Mat image = ld_test::renderScene(c, 1, truth);
    EstimationReport report;
    const DivisionModel model = estimateDivisionModel(image, EstimationParams(), &report);
    EXPECT_NEAR(report.p, c.p, 0.01);
    EXPECT_NEAR(model.k1, truth.k1, 0.01 * std::abs(truth.k1));
    EXPECT_EQ(model.center, truth.center);
    EXPECT_EQ(report.imageSize, c.size);
    EXPECT_DOUBLE_EQ(report.rMax, maxRadius(c.size, imageCenter(c.size)));
    bool noted = false;
    for (const String& w : report.warnings)
        noted = noted || w.find("the photo (2000x1500) was estimated at 1000x750") != String::npos;
    EXPECT_TRUE(noted);
    // the lines' points are the photo's: they reach past the working size
    float far = 0;
    for (const DetectedLine& l : report.lines)
        for (const Point2f& p : l.points)
        {
            EXPECT_TRUE(p.x >= -0.5f && p.x <= 1999.5f && p.y >= -0.5f && p.y <= 1499.5f) << p;
            far = std::max(far, p.x);
        }
    EXPECT_GT(far, 1000.0f);
    // the lines are straight under the model, in the photo's pixels: E is the working one's times 4
    EXPECT_NEAR(report.error, straightnessError(report.lines, model), 1e-6 + 1e-3 * report.error);

    // and at full size, as asked: no note, the same lens
    EstimationParams full;
    full.reduceLargeImages = false;
    EstimationReport fullReport;
    estimateDivisionModel(image, full, &fullReport);
    EXPECT_NEAR(fullReport.p, c.p, 0.01);
    for (const String& w : fullReport.warnings)
        EXPECT_EQ(w.find("was estimated at"), String::npos) << w;
}

TEST(WorkingScale, AJointEstimateOfLargePhotosIsInTheirPixels)
{
    std::vector<Mat> images;
    DivisionModel truth;
    for (int seed = 1; seed <= 2; ++seed)
        images.push_back(ld_test::renderScene({ SCENE_FACADE, Size(2000, 1500), 0.87, 2.0, 0, false }, seed, truth));
    JointEstimationReport report;
    const DivisionModel model = estimateDivisionModelJoint(images, EstimationParams(), &report);
    EXPECT_NEAR(report.joint.p, 0.87, 0.01);
    EXPECT_NEAR(model.k1, truth.k1, 0.01 * std::abs(truth.k1));
    EXPECT_EQ(report.joint.imageSize, Size(2000, 1500));
    EXPECT_EQ(report.joint.workingSize, Size(1000, 750));
    const double rMax = maxRadius(Size(2000, 1500), imageCenter(Size(2000, 1500)));
    EXPECT_NEAR(report.joint.searchRadius, rMax, 1e-6);
    ASSERT_EQ(report.images.size(), 2u);
    for (const EstimationReport& r : report.images)
    {
        EXPECT_EQ(r.imageSize, Size(2000, 1500));
        EXPECT_EQ(r.workingSize, Size(1000, 750));
        EXPECT_NEAR(r.searchRadius, rMax, 1e-6);
        EXPECT_NEAR(r.rMax, rMax, 1e-6);
        // each image's E in the photo's pixels: its lines under the joint model
        EXPECT_NEAR(r.error, straightnessError(r.lines, model), 1e-6 + 1e-3 * r.error);
    }
}

TEST(WorkingScale, TheSamePictureInEveryDepthIsReducedAlike)
{
    const ld_test::SceneCase c{ SCENE_CHECKERBOARD, Size(1920, 1080), 0.62, 3.0, 0, false };
    const Mat image8 = ld_test::renderScene(c, 2);
    ASSERT_EQ(image8.depth(), CV_8U);
    Mat image16, imageF;
    image8.convertTo(image16, CV_16U, 257.0);
    image8.convertTo(imageF, CV_32F, 1.0 / 255.0);
    EstimationReport r8, r16, rF;
    estimateDivisionModel(image8, EstimationParams(), &r8);
    estimateDivisionModel(image16, EstimationParams(), &r16);
    estimateDivisionModel(imageF, EstimationParams(), &rF);
    EXPECT_EQ(r8.p, r16.p);
    EXPECT_EQ(r8.p, rF.p);
    EXPECT_NEAR(r8.p, c.p, 0.01);
}

} // namespace
} // namespace opencv_test
