// Stage 4 as a user frames it: types, framing, maps reused with cv::remap.
#include "test_precomp.hpp"

#include <opencv2/imgproc.hpp>

namespace opencv_test {
namespace {

TEST(UndistortDivision, KeepsTypeAndSizeForEveryChannelCountAndDepth)
{
    const Size size(96, 64);
    const DivisionModel m = DivisionModel::fromP(0.8, size);
    for (int depth : { CV_8U, CV_16U, CV_32F })
        for (int cn : { 1, 3, 4 })
        {
            Mat src(size, CV_MAKETYPE(depth, cn));
            randu(src, Scalar::all(0), Scalar::all(depth == CV_8U ? 255 : depth == CV_16U ? 65535 : 1));
            Mat dst;
            undistortDivision(src, dst, m);
            EXPECT_EQ(dst.type(), src.type());
            EXPECT_EQ(dst.size(), size);
        }
}

TEST(UndistortDivision, OutputPixelShowsTheDistortedSource)
{
    // a smooth ramp so that bilinear sampling is exact: I(x, y) = x + 2 y
    const Size size(200, 150);
    Mat src(size, CV_32F);
    for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
            src.at<float>(y, x) = (float)(x + 2 * y);
    const DivisionModel m = DivisionModel::fromP(1.2, size);
    Mat dst;
    undistortDivision(src, dst, m);
    for (const Point q : { Point(10, 10), Point(100, 75), Point(190, 140), Point(30, 120) })
    {
        const Point2d s = m.distortPoint(Point2d(q));
        // cv::remap interpolates at 1/32 px: |gradient| * 1/64 px is its rounding
        EXPECT_NEAR(dst.at<float>(q), s.x + 2 * s.y, 0.08) << q;
    }
}

TEST(UndistortDivision, FramingZeroHasNoBlackAndOneKeepsEverySourcePixel)
{
    const Size size(320, 240);
    const Mat white(size, CV_8U, Scalar(255));
    for (double p : { -0.3, 0.5, 2.0 })
    {
        const DivisionModel m = DivisionModel::fromP(p, size);
        Mat valid;
        undistortDivision(white, valid, m, 0.0);
        // every output pixel comes from inside the input (the border row may blend with it)
        EXPECT_EQ(countNonZero(valid(Rect(1, 1, size.width - 2, size.height - 2)) < 250), 0) << "p = " << p;

        // alpha = 1: every input pixel, the corners included, lands inside the output
        const Matx33d H = getUndistortedFraming(m, size, 1.0);
        for (const Point2d corner : { Point2d(0, 0), Point2d(size.width - 1, 0), Point2d(0, size.height - 1),
                                      Point2d(size.width - 1, size.height - 1), Point2d(size.width / 2.0, 0) })
        {
            const Point2d u = m.undistortPoint(corner);
            const Point2d q(H(0, 0) * u.x + H(0, 2), H(1, 1) * u.y + H(1, 2));
            EXPECT_GE(q.x, -0.5 - 1e-6);
            EXPECT_GE(q.y, -0.5 - 1e-6);
            EXPECT_LE(q.x, size.width - 0.5 + 1e-6);
            EXPECT_LE(q.y, size.height - 0.5 + 1e-6);
        }
        Mat all;
        undistortDivision(white, all, m, 1.0);
        if (p > 0)
        {   // barrel: the corrected frame is a cushion, so alpha = 1 shows black corners
            EXPECT_GT(countNonZero(all == 0), 0);
        }
    }
}

TEST(UndistortDivision, MapsAreReusableWithRemap)
{
    const Size size(160, 120);
    const DivisionModel m = DivisionModel::fromP(1.0, size);
    Mat frame(size, CV_8UC3);
    randu(frame, Scalar::all(0), Scalar::all(255));
    GaussianBlur(frame, frame, Size(0, 0), 2.0);
    Mat expected;
    undistortDivision(frame, expected, m);
    Mat mx, my, xy, fixed1, fixed2;
    initUndistortDivisionMap(m, size, CV_32FC1, mx, my);
    initUndistortDivisionMap(m, size, CV_32FC2, xy, noArray());
    initUndistortDivisionMap(m, size, CV_16SC2, fixed1, fixed2);
    Mat a, b, c;
    remap(frame, a, mx, my, INTER_LINEAR, BORDER_CONSTANT);
    remap(frame, b, xy, noArray(), INTER_LINEAR, BORDER_CONSTANT);
    remap(frame, c, fixed1, fixed2, INTER_LINEAR, BORDER_CONSTANT);
    EXPECT_EQ(cv::norm(a, expected, NORM_INF), 0.0);
    EXPECT_EQ(cv::norm(b, expected, NORM_INF), 0.0);
    EXPECT_LE(cv::norm(c, expected, NORM_INF), 2.0); // fixed-point maps round to 1/32 px
    EXPECT_EQ(fixed1.type(), CV_16SC2);
}

TEST(UndistortDivision, NewSizeAndPointsFollowTheFraming)
{
    const Size size(320, 240), bigger(400, 300);
    const DivisionModel m = DivisionModel::fromP(0.7, size);
    Mat mx, my;
    initUndistortDivisionMap(m, size, CV_32FC1, mx, my, 0.5, bigger);
    EXPECT_EQ(mx.size(), bigger);
    const Matx33d H = getUndistortedFraming(m, size, 0.5, bigger);
    // the output pixel of a corrected point samples that point's distorted position
    const Point2d src(40, 30);
    const Point2d u = m.undistortPoint(src);
    const Point2d q(H(0, 0) * u.x + H(0, 2), H(1, 1) * u.y + H(1, 2));
    const Point qi(cvRound(q.x), cvRound(q.y));
    const Point2d back = m.distortPoint(Point2d((qi.x - H(0, 2)) / H(0, 0), (qi.y - H(1, 2)) / H(1, 1)));
    EXPECT_NEAR(mx.at<float>(qi), back.x, 1e-3);
    EXPECT_NEAR(my.at<float>(qi), back.y, 1e-3);
}

TEST(UndistortDivision, RefusesModelsThatFoldTheImage)
{
    const Size size(100, 100);
    const double rMax = maxRadius(size, imageCenter(size));
    const DivisionModel folding(1.2 / (rMax * rMax), imageCenter(size)); // k1 r_max^2 > 1: Equation 7 fails
    Mat dst;
    try
    {
        undistortDivision(Mat(size, CV_8U, Scalar(1)), dst, folding);
        FAIL() << "expected an exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, Error::StsBadArg);
        EXPECT_NE(e.err.find("is not one-to-one"), std::string::npos) << e.err;
    }
    EXPECT_THROW(undistortDivision(Mat(), dst, DivisionModel()), cv::Exception);
    EXPECT_THROW(initUndistortDivisionMap(DivisionModel(), size, CV_8U, dst, noArray()), cv::Exception);
    EXPECT_THROW(getUndistortedFraming(DivisionModel::fromP(0.5, size), size, 1.5), cv::Exception);
}

} // namespace
} // namespace opencv_test
