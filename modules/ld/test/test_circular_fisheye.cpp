// Circular fisheyes (issue: real lenses, item 2): a lens whose division model has its singular
// circle inside the frame has no p; ld finds the image circle, estimates in its disc, reports
// kappa, and frames the correction to a field of view. The lens of these tests is an equidistant
// fisheye (renderFisheyeRoom), not a division model, so they judge as on a real lens: the
// chessboard's rows straightened, the image circle where the renderer put it.
#include "test_precomp.hpp"
#include "precomp.hpp"
#include "fisheye_room.hpp"
#include "synthetic_scene.hpp"

#include <opencv2/imgproc.hpp>

namespace opencv_test {
namespace {

/** RMS distance of the chessboard's rows and columns to their total-least-squares lines, after
@p model, in the photo's scale: each line's residuals times its length in the photo over its
corrected length (a correction magnifies the periphery, and with it any residual). */
double patternStraightness(const FisheyeRoomPhoto& photo, const DivisionModel* model)
{
    double sum = 0;
    int count = 0;
    for (int pass = 0; pass < 2; ++pass)
        for (int a = 0; a < (pass ? photo.cols : photo.rows); ++a)
        {
            std::vector<Point2f> raw, line;
            for (int b = 0; b < (pass ? photo.rows : photo.cols); ++b)
            {
                const Point2d q = photo.corners[pass ? b * photo.cols + a : a * photo.cols + b];
                raw.push_back(Point2f(q));
                line.push_back(Point2f(model ? model->undistortPoint(q) : q));
            }
            const double scale = cv::norm(raw.back() - raw.front()) / cv::norm(line.back() - line.front());
            Vec4f fit;
            fitLine(line, fit, DIST_L2, 0, 0.01, 0.01);
            for (const Point2f& q : line)
            {
                const double d = scale * ((q.x - fit[2]) * fit[1] - (q.y - fit[3]) * fit[0]);
                sum += d * d;
                ++count;
            }
        }
    return std::sqrt(sum / count);
}

TEST(CircularFisheye, TheImageCircleIsFound)
{
    for (double fraction : { 0.72, 0.55 }) // cut by the frame's top and bottom; wholly inside
    {
        FisheyeRoomParams fp;
        fp.circleFraction = fraction;
        fp.seed = 3;
        const FisheyeRoomPhoto photo = renderFisheyeRoom(fp);
        const double truth = fraction * maxRadius(fp.size, imageCenter(fp.size));
        const double found = ld::detail::imageCircleRadius(photo.image, 2.0);
        EXPECT_NEAR(found, truth, 0.015 * truth) << "circle of " << fraction << " r_max";
    }
}

TEST(CircularFisheye, AnOffCentreCircleOnAGreySurroundIsFound)
{
    // The lens's axis 18 px off the image centre, the surround at grey 22 (flare, a sensor's
    // offset): the largest disc about the image centre inside the circle is found.
    FisheyeRoomParams fp;
    fp.circleFraction = 0.6;
    fp.principalOffset = Point2d(15, -10);
    fp.surround = 22;
    fp.seed = 5;
    const FisheyeRoomPhoto photo = renderFisheyeRoom(fp);
    const double circle = 0.6 * maxRadius(fp.size, imageCenter(fp.size));
    const double inside = circle - cv::norm(fp.principalOffset);
    EXPECT_NEAR(ld::detail::imageCircleRadius(photo.image, 2.0), inside, 0.015 * circle);
}

TEST(CircularFisheye, OrdinaryFramesHaveNoImageCircle)
{
    SyntheticSceneParams sp;
    sp.noiseSigma = 1.0;
    DivisionModel truth;
    const Mat facade = renderDistortedScene(sp, truth);
    EXPECT_EQ(ld::detail::imageCircleRadius(facade, 2.0), 0.0);
    // Letterbox bars: dark corners, but their inner rim is no circle about the centre.
    Mat letterbox = facade.clone();
    letterbox.rowRange(0, 70).setTo(0);
    letterbox.rowRange(letterbox.rows - 70, letterbox.rows).setTo(0);
    EXPECT_EQ(ld::detail::imageCircleRadius(letterbox, 2.0), 0.0);
    EXPECT_EQ(ld::detail::imageCircleRadius(Mat::zeros(480, 640, CV_8U), 2.0), 0.0);
    // A dark night sky in the top corners only.
    Mat night = facade.clone();
    night.rowRange(0, 200).setTo(3);
    EXPECT_EQ(ld::detail::imageCircleRadius(night, 2.0), 0.0);
}

TEST(CircularFisheye, EstimateInTheDiscReportsKappaAndNoP)
{
    FisheyeRoomParams fp;
    const FisheyeRoomPhoto photo = renderFisheyeRoom(fp);
    EstimationReport r;
    const DivisionModel m = estimateDivisionModel(photo.image, EstimationParams(), &r);
    const double rMax = maxRadius(fp.size, imageCenter(fp.size));
    EXPECT_NEAR(r.imageCircleRadius, 0.72 * rMax, 0.015 * 0.72 * rMax);
    EXPECT_DOUBLE_EQ(r.searchRadius, ld::detail::kImageCircleDisc * r.imageCircleRadius);
    // One parameter cannot follow a fisheye's projection: k2 and the centre are fitted (with Ceres).
    if (haveCeresRefinement())
    {
        EXPECT_EQ(r.fittedModel, MODEL_K1K2_CENTER);
        EXPECT_LT(cv::norm(m.center - imageCenter(fp.size)), 0.05 * rMax);
    }
    EXPECT_DOUBLE_EQ(r.rMax, maxRadius(fp.size, m.center));
    // The equidistant lens of 95 degrees puts its horizon (90 degrees) at 90/95 of the image circle:
    // the model's singular circle lies inside the frame, so p is not defined.
    EXPECT_LT(singularRadius(m), r.rMax);
    EXPECT_NEAR(r.kappa, m.k1 * r.rMax * r.rMax, 1e-12);
    EXPECT_TRUE(std::isnan(r.p));
    EXPECT_TRUE(std::isnan(m.pForImage(fp.size)));
    EXPECT_GT(r.kappaStd, 0.0);
    EXPECT_NEAR(singularRadius(m), 90.0 / 95.0 * r.imageCircleRadius, 0.05 * r.imageCircleRadius);
    bool noted = false;
    for (const String& w : r.warnings)
        noted |= w.rfind("circular fisheye: ", 0) == 0;
    EXPECT_TRUE(noted);
    // Every line lies in the disc, and the chessboard comes out straight.
    for (const DetectedLine& l : r.lines)
        for (const Point2f& q : l.points)
            ASSERT_LT(cv::norm(Point2d(q) - imageCenter(fp.size)), r.searchRadius);
    const double raw = patternStraightness(photo, nullptr), corrected = patternStraightness(photo, &m);
    EXPECT_LT(corrected, 0.15 * raw) << "pattern: " << raw << " px raw, " << corrected << " px corrected";
}

TEST(CircularFisheye, AFullFrameFisheyeOf180DegreesIsSearchedFarEnough)
{
    // 180 degrees across the diagonal, no surround: the Hough stage's best p lies inside its range
    // (p0 5.9 in [0, 6]) while the lines want p = 12 (kappa -0.92). That was "no lines found" (the
    // runaway rule); the estimate now searches up to where the refinement went and starts again.
    FisheyeRoomParams fp;
    fp.halfFovDeg = 90;
    fp.circleFraction = 1.0;
    fp.seed = 0;
    const FisheyeRoomPhoto photo = renderFisheyeRoom(fp);
    EstimationReport r;
    const DivisionModel m = estimateDivisionModel(photo.image, EstimationParams(), &r);
    EXPECT_TRUE(r.linesFound);
    EXPECT_EQ(r.imageCircleRadius, 0.0); // no black surround: not a circular fisheye
    EXPECT_GT(r.pValues.back(), 6.0 + 1e-9);
    EXPECT_TRUE(std::isfinite(m.k1));
    if (r.fittedModel == MODEL_K1)
    {
        EXPECT_GT(r.p, 6.0);
        EXPECT_LT(r.kappa, -0.85);
    }
    else
    {   // the rule for strong lenses fitted k2 and the centre: an equidistant lens is no division
        // model, and the second term follows it (refineStage3); its kappa is k1's alone
        EXPECT_EQ(r.fittedModel, MODEL_K1K2_CENTER);
        EXPECT_LT(r.kappa, -0.7);
    }
    const double raw = patternStraightness(photo, nullptr), corrected = patternStraightness(photo, &m);
    EXPECT_LT(corrected, 0.15 * raw) << "pattern: " << raw << " px raw, " << corrected << " px corrected";
    // One image in the joint estimate is the same estimate.
    JointEstimationReport jr;
    const DivisionModel j = estimateDivisionModelJoint(std::vector<Mat>{ photo.image }, EstimationParams(), &jr);
    EXPECT_NEAR(j.k1, m.k1, 1e-9 * std::abs(m.k1));
    EXPECT_EQ(jr.joint.p0, r.p0);
}

TEST(CircularFisheye, AFullFrameFisheyeBeyond180DegreesIsEstimatedInItsInscribedDisc)
{
    /* 190 degrees across the diagonal, no surround: the best division model of the whole frame has
    its singular circle inside the corners (kappa -1.075), which no p expresses, so the search runs
    to its top and the lines still want more ("no lines found" on 4 of 6 such renders before). The
    estimate starts again in the frame's inscribed disc, where the lens has a p. */
    for (int seed : { 0, 1 })
    {
        FisheyeRoomParams fp;
        fp.circleFraction = 1.0;
        fp.seed = seed;
        const FisheyeRoomPhoto photo = renderFisheyeRoom(fp);
        EstimationReport r;
        const DivisionModel m = estimateDivisionModel(photo.image, EstimationParams(), &r);
        EXPECT_TRUE(r.linesFound);
        EXPECT_EQ(r.imageCircleRadius, 0.0);
        EXPECT_DOUBLE_EQ(r.searchRadius, 0.5 * std::min(fp.size.width, fp.size.height));
        for (const DetectedLine& l : r.lines)
            for (const Point2f& q : l.points)
                ASSERT_LT(cv::norm(Point2d(q) - imageCenter(fp.size)), r.searchRadius);
        bool noted = false;
        for (const String& w : r.warnings)
            noted |= w.rfind("full-frame fisheye beyond the reach of p: ", 0) == 0;
        EXPECT_TRUE(noted) << "seed " << seed;
        const double horizon = photo.focal * CV_PI / 2; // the lens's 90 degrees, 591 px
        double straightened = 0.15;                     // what the estimate leaves of the pattern's bend
        if (haveCeresRefinement())
        {
            EXPECT_EQ(r.fittedModel, MODEL_K1K2_CENTER);
            // The horizon (90 of the lens's 95 degrees) lies inside the frame's corners: no p there.
            EXPECT_LT(singularRadius(m), r.rMax);
        }
        else
        {   /* Without Ceres (OpenCV's own build of the module, -DLD_WITH_CERES=OFF) the model is one
            parameter, and one parameter cannot follow an equidistant lens to its corners: fitted in
            the disc, its horizon lands beyond the lens's, at 633 and 625 px for the two seeds against
            591 (and the corners' 624), and it leaves 0.18 of the pattern's bend on seed 0 where the
            extended model leaves under 0.15. Still the lens's horizon to 10 %. */
            EXPECT_EQ(r.fittedModel, MODEL_K1);
            EXPECT_NEAR(singularRadius(m), horizon, 0.1 * horizon) << "seed " << seed;
            straightened = 0.2;
        }
        const double raw = patternStraightness(photo, nullptr), corrected = patternStraightness(photo, &m);
        EXPECT_LT(corrected, straightened * raw) << "seed " << seed << ": pattern " << raw << " px raw, " << corrected
                                                 << " px corrected";
        // One image in the joint estimate is the same estimate.
        JointEstimationReport jr;
        const DivisionModel j = estimateDivisionModelJoint(std::vector<Mat>{ photo.image }, EstimationParams(), &jr);
        EXPECT_NEAR(j.k1, m.k1, 1e-9 * std::abs(m.k1));
        EXPECT_DOUBLE_EQ(jr.joint.searchRadius, r.searchRadius);
    }
}

TEST(CircularFisheye, SingularRadiusAndP)
{
    EXPECT_DOUBLE_EQ(singularRadius(DivisionModel(-1e-6, Point2d(0, 0))), 1000.0);
    EXPECT_TRUE(std::isinf(singularRadius(DivisionModel(1e-6, Point2d(0, 0)))));
    EXPECT_TRUE(std::isinf(singularRadius(DivisionModel())));
    // 1 + k1 s + k2 s^2 = 0 with k1 = -3e-6, k2 = 2e-12: s = 5e5 (the first root), r = 707.1
    EXPECT_NEAR(singularRadius(DivisionModel(-3e-6, Point2d(0, 0), 2e-12)), std::sqrt(5e5), 1e-6);
    // p is defined while the singular circle lies beyond r_max
    const DivisionModel m(-2.0 / (500.0 * 500.0), Point2d(0, 0)); // kappa = -2 at r_max = 500
    EXPECT_TRUE(std::isnan(m.toP(500)));
    EXPECT_NEAR(m.toP(250), -(-0.5) / (1 - 0.5), 1e-12); // kappa = -0.5 at 250: p = 1
}

TEST(CircularFisheye, FramedToAFieldOfView)
{
    const Size size(1000, 750);
    const double rMax = maxRadius(size, imageCenter(size));
    const DivisionModel m(-2.0 / (rMax * rMax), imageCenter(size));
    const double horizon = singularRadius(m), f = 2 * horizon / CV_PI;
    for (double fov : { 90.0, 120.0, 150.0 })
    {
        const Matx33d H = getUndistortedFramingFov(m, size, fov);
        // The corrected radius f tan(fov / 2) lands on the output's half diagonal.
        const double shown = f * std::tan(fov / 2 * CV_PI / 180);
        const Vec3d corner = H * Vec3d(m.center.x + shown * 0.8, m.center.y + shown * 0.6, 1);
        EXPECT_NEAR(cv::norm(Point2d(corner[0], corner[1]) - imageCenter(size)), rMax, 1e-6) << fov;
    }
    // The default framing of such a model is the default field of view, whatever alpha.
    const Matx33d byDefault = getUndistortedFramingFov(m, size, kDefaultFovDeg);
    for (double alpha : { -1.0, 0.0, 1.0 })
        EXPECT_LT(cv::norm(getUndistortedFraming(m, size, alpha) - byDefault), 1e-12);
    // The maps: every output pixel's source corrects back to that pixel, and sources stay inside
    // the singular circle.
    Mat mapX, mapY;
    initUndistortDivisionMapWithFraming(m, size, byDefault, Size(), CV_32FC1, mapX, mapY);
    for (int y = 0; y < size.height; y += 37)
        for (int x = 0; x < size.width; x += 41)
        {
            const Point2d src(mapX.at<float>(y, x), mapY.at<float>(y, x));
            ASSERT_LT(cv::norm(src - m.center), horizon);
            const Vec3d back = byDefault * Vec3d(m.undistortPoint(src).x, m.undistortPoint(src).y, 1);
            EXPECT_NEAR(back[0], x, 0.05);
            EXPECT_NEAR(back[1], y, 0.05);
        }
}

TEST(CircularFisheye, FieldOfViewErrorsSayWhatIsWrong)
{
    const Size size(1000, 750);
    const DivisionModel circular(-3e-6, imageCenter(size));
    try
    {
        getUndistortedFramingFov(circular, size, 180.0);
        ADD_FAILURE() << "a field of view of 180 degrees was accepted";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, Error::StsOutOfRange);
        EXPECT_EQ(e.err, "the field of view must be in (0, 180) degrees, got 180");
    }
    try
    {
        getUndistortedFramingFov(DivisionModel(1e-7, imageCenter(size)), size, 120.0);
        ADD_FAILURE() << "a model without a singular circle was framed by field of view";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, Error::StsBadArg);
        EXPECT_NE(e.err.find("has no singular circle"), std::string::npos) << e.err;
    }
}

TEST(CircularFisheye, ExportsSayWhyTheyCannotRepresentIt)
{
    const Size size(1000, 750);
    const double rMax = maxRadius(size, imageCenter(size));
    const DivisionModel m(-2.0 / (rMax * rMax), imageCenter(size));
    try
    {
        exportFisheyeModel(m, size);
        ADD_FAILURE() << "a circular fisheye's model was exported";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, Error::StsOutOfRange);
        EXPECT_NE(e.err.find("singular circle lies inside the image (a circular fisheye: kappa = k1 r_max^2 = -2 <= -1)"),
                  std::string::npos)
            << e.err;
    }
}

} // namespace
} // namespace opencv_test
