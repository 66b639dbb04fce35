// Bad input never crashes and never returns garbage: each case is a cv::Exception with the right
// code and a message naming the problem, or the documented "no lines found" outcome.
#include "test_precomp.hpp"
#include "synthetic_scene.hpp"

#include <limits>

namespace opencv_test {
namespace {

//! Runs f, expects a cv::Exception with this code whose message contains `text`.
template <typename F>
void expectError(F f, int code, const std::string& text)
{
    try
    {
        f();
        ADD_FAILURE() << "expected an exception containing '" << text << "'";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, code) << e.err;
        EXPECT_NE(e.err.find(text), std::string::npos) << "message: " << e.err;
    }
}

Mat someImage()
{
    SyntheticSceneParams sp;
    sp.size = Size(320, 240);
    sp.p = 0.5;
    DivisionModel m;
    return renderDistortedScene(sp, m);
}

DivisionModel estimateWith(const Mat& img, const EstimationParams& p) { return estimateDivisionModel(img, p); }

TEST(BadInput, Images)
{
    const EstimationParams p;
    expectError([&] { estimateWith(Mat(), p); }, Error::StsBadArg, "image is empty");
    expectError([&] { estimateWith(Mat(1, 1, CV_8U, Scalar(0)), p); }, Error::StsBadSize, "image is 1x1");
    expectError([&] { estimateWith(Mat(100, 100, CV_8UC2, Scalar(0)), p); }, Error::StsUnsupportedFormat,
                "image has 2 channels");
    expectError([&] { estimateWith(Mat(100, 100, CV_64F, Scalar(0)), p); }, Error::StsUnsupportedFormat,
                "image has depth CV_64F");
    Mat nan(64, 64, CV_32F, Scalar(1));
    nan.at<float>(5, 5) = std::numeric_limits<float>::quiet_NaN();
    expectError([&] { estimateWith(nan, p); }, Error::StsBadArg, "image contains NaN or infinite values");
    // the same for a photo large enough to be estimated halved (working_scale.cpp): its own faults
    expectError([&] { estimateWith(Mat(1500, 2000, CV_8UC2, Scalar(0)), p); }, Error::StsUnsupportedFormat,
                "image has 2 channels");
    expectError([&] { estimateWith(Mat(1500, 2000, CV_64F, Scalar(0)), p); }, Error::StsUnsupportedFormat,
                "image has depth CV_64F");
    Mat bigNan(1500, 2000, CV_32F, Scalar(1));
    bigNan.at<float>(700, 900) = std::numeric_limits<float>::infinity();
    expectError([&] { estimateWith(bigNan, p); }, Error::StsBadArg, "image contains NaN or infinite values");
    expectError([&] { estimateWith(Mat(4, 5000, CV_8U, Scalar(0)), p); }, Error::StsBadSize, "image is 5000x4");
    // finite levels near FLT_MAX stay finite when the photo is halved (not "infinite values"): its
    // one straight edge through the centre is read as at any size, one line that says nothing of p
    Mat bigHuge(1500, 2000, CV_32F, Scalar(0));
    bigHuge.colRange(1000, 2000).setTo(3e38f);
    EstimationReport r;
    EXPECT_NO_THROW(estimateDivisionModel(bigHuge, p, &r));
    EXPECT_EQ(r.numLines, 1);
    EXPECT_FALSE(r.reliable);
}

TEST(BadInput, Parameters)
{
    const Mat img = someImage();
    auto with = [&](std::function<void(EstimationParams&)> change) {
        EstimationParams p;
        change(p);
        return [=] { estimateWith(img, p); };
    };
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    expectError(with([](EstimationParams& p) { p.pMin = -0.5; }), Error::StsOutOfRange, "p-min must be > -0.5");
    expectError(with([](EstimationParams& p) { p.pMin = -0.7; }), Error::StsOutOfRange, "p-min must be > -0.5");
    expectError(with([](EstimationParams& p) { p.pMax = -0.1; }), Error::StsBadArg,
                "p-max (-0.1) must not be smaller than p-min (0)");
    expectError(with([=](EstimationParams& p) { p.pStep = nan; }), Error::StsBadArg, "p-step must be a finite number");
    expectError(with([=](EstimationParams& p) { p.cannySigma = inf; }), Error::StsBadArg,
                "canny-sigma must be a finite number");
    expectError(with([=](EstimationParams& p) { p.maxDistance = nan; }), Error::StsBadArg,
                "max-distance must be a finite number");
    expectError(with([](EstimationParams& p) { p.pStep = 0; }), Error::StsOutOfRange, "p-step must be > 0");
    expectError(with([](EstimationParams& p) { p.pStep = -0.1; }), Error::StsOutOfRange, "p-step must be > 0");
    expectError(with([](EstimationParams& p) { p.angleStep = 0; }), Error::StsOutOfRange, "angle-step must be");
    expectError(with([](EstimationParams& p) { p.distanceStep = -1; }), Error::StsOutOfRange, "distance-step must be");
    expectError(with([](EstimationParams& p) { p.maxLines = 0; }), Error::StsOutOfRange, "max-lines must be in [1, 10000]");
    expectError(with([](EstimationParams& p) { p.cannyLow = 0.9; }), Error::StsBadArg,
                "canny-low (0.9) must not exceed canny-high (0.8)");
    expectError(with([](EstimationParams& p) { p.minLength = 1; }), Error::StsOutOfRange, "min-length must be >= 2");
    expectError(with([](EstimationParams& p) { p.refineMethod = 7; }), Error::StsOutOfRange, "parameter refine must be");
}

TEST(BadInput, ImagesWithoutLinesGiveTheNoLinesOutcome)
{
    Mat uniform(240, 320, CV_8UC3, Scalar(90, 120, 30));
    Mat noise(240, 320, CV_8U);
    randu(noise, 0, 256);
    Mat smoothNoise(480, 640, CV_8U);
    randn(smoothNoise, 128, 40);
    Mat disk(480, 640, CV_8U, Scalar(0)); // a circular fisheye frame with nothing inside
    circle(disk, Point(320, 240), 230, Scalar(200), FILLED, LINE_AA);
    for (const Mat& img : { uniform, noise, smoothNoise, disk })
    {
        EstimationReport report;
        report.linesFound = true;
        try
        {
            estimateDivisionModel(img, EstimationParams(), &report);
            ADD_FAILURE() << "expected no lines found for a " << img.size() << " image";
        }
        catch (const cv::Exception& e)
        {
            EXPECT_EQ(e.code, Error::StsObjectNotFound);
            EXPECT_EQ(e.err.rfind("no lines found", 0), 0u) << e.err;
        }
        EXPECT_FALSE(report.linesFound);
    }
}

TEST(BadInput, ARunawaySaysWhichBoundTheRefinementCrossed)
{
    /* One straight line (its two edges) off the centre: the sum of the 30 best Hough lines is
    highest at p0 = 2.9, where the bent line splits into several peaks, and the refinement goes
    to the line's own p = 0, farther than the runaway bound. The message must name that bound,
    not the searched range or the fold, and say how many lines there were. */
    Mat img(480, 640, CV_8UC3, Scalar::all(40));
    line(img, Point(0, 100), Point(639, 130), Scalar::all(230), 3);
    try
    {
        estimateDivisionModel(img, EstimationParams());
        FAIL() << "expected no lines found";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, Error::StsObjectNotFound);
        EXPECT_EQ(e.err.rfind("no lines found: the 2 lines found do not agree with the Hough peak (the refinement "
                              "went from the Hough estimate p0 = 2.90 to p = ",
                              0),
                  0u)
            << e.err;
        EXPECT_NE(e.err.find(", 2.900 away, farther than the 1.95 it moves when the Hough peak is the lines' own): "
                             "they are not straight lines under one distortion, or too few to tell"),
                  std::string::npos)
            << e.err;
    }
}

TEST(BadInput, StageFunctions)
{
    std::vector<Point2f> pts(3, Point2f(1, 1));
    std::vector<float> ori(2, 0.f);
    expectError([&] { houghDivisionLines(pts, ori, Size(100, 100)); }, Error::StsUnmatchedSizes,
                "points (3) and orientations (2) must have the same length");
    ori.push_back(std::numeric_limits<float>::infinity());
    expectError([&] { houghDivisionLines(pts, ori, Size(100, 100)); }, Error::StsBadArg, "is not finite");
    expectError([&] { houghDivisionLines(pts, std::vector<float>(3, 0.f), Size(0, 10)); }, Error::StsBadSize,
                "imageSize is 0x10");
    std::vector<Point2f> e;
    std::vector<float> o;
    expectError([&] { detectOrientedEdges(Mat(50, 50, CV_8U), e, o, -1.0); }, Error::StsOutOfRange, "sigma must be");
    expectError([&] { detectOrientedEdges(Mat(50, 50, CV_8U), e, o, 2.0, 0.9, 0.8); }, Error::StsOutOfRange,
                "percentiles must satisfy");
    expectError([&] { refineDivisionNewton({}, -0.6, Point2d(0, 0), 10.0); }, Error::StsOutOfRange,
                "p0 must be finite and > -0.5");
}

} // namespace
} // namespace opencv_test

namespace opencv_test {
namespace {

// Found by the C API fuzzer: finite float pixels near FLT_MAX overflowed the gradient norm and
// the percentile histogram was indexed with NaN.
TEST(BadInput, FloatImageNearFltMaxDoesNotOverflow)
{
    Mat img(16, 16, CV_32F, Scalar(0));
    img.colRange(8, 16).setTo(3e38f);
    std::vector<Point2f> pts;
    std::vector<float> ori;
    detectOrientedEdges(img, pts, ori);
    ASSERT_FALSE(pts.empty()); // the step edge at x = 7.5 is found like any other
    for (const Point2f& q : pts)
        EXPECT_NEAR(q.x, 7.5, 1.0);
}

// A framing that reaches far out (model near its pole, alpha = 1) must not build a huge table.
TEST(BadInput, FarReachingFramingStaysSmallAndCorrect)
{
    const Size size(64, 64);
    const double r = maxRadius(size, imageCenter(size));
    const DivisionModel m(0.999 / (r * r), imageCenter(size));
    Mat mx, my;
    const int64 t0 = getTickCount();
    initUndistortDivisionMap(m, size, CV_32FC1, mx, my, 1.0);
    EXPECT_LT((getTickCount() - t0) / getTickFrequency(), 1.0);
    // every valid map entry lands on the distorted position of its corrected point
    const Matx33d H = getUndistortedFraming(m, size, 1.0);
    for (int y = 0; y < size.height; y += 9)
        for (int x = 0; x < size.width; x += 9)
        {
            if (mx.at<float>(y, x) < 0)
                continue;
            const Point2d u((x - H(0, 2)) / H(0, 0), (y - H(1, 2)) / H(1, 1));
            const Point2d d = m.distortPoint(u);
            EXPECT_NEAR(mx.at<float>(y, x), d.x, 1e-2);
            EXPECT_NEAR(my.at<float>(y, x), d.y, 1e-2);
        }
}

} // namespace
} // namespace opencv_test
