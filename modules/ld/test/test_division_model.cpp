// The model itself: p <-> k1 (Equations 5-6), point maps and their inverse, persistence.
#include "test_precomp.hpp"

namespace opencv_test {
namespace {

TEST(DivisionModel, PAndK1AreInverse)
{
    const Size size(1072, 712);
    const double rMax = maxRadius(size, imageCenter(size));
    EXPECT_NEAR(rMax, std::hypot(535.5, 355.5), 1e-12);
    for (double p : { -0.4, 0.0, 0.1, 1.0, 1.638, 3.0 })
    {
        const DivisionModel m = DivisionModel::fromP(p, size);
        EXPECT_NEAR(m.k1, -p / ((1 + p) * rMax * rMax), 1e-18);
        EXPECT_NEAR(m.toP(rMax), p, 1e-12);
        EXPECT_NEAR(m.pForImage(size), p, 1e-12);
        // Equation 5: p is the relative change of r_max
        EXPECT_NEAR(m.undistortRadius(rMax), (1 + p) * rMax, 1e-9);
    }
}

TEST(DivisionModel, RejectsPAtOrBelowMinusHalf)
{
    try
    {
        DivisionModel::fromP(-0.5, Size(640, 480));
        FAIL() << "expected an exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, Error::StsOutOfRange);
        EXPECT_NE(e.err.find("p must be finite and > -0.5"), std::string::npos) << e.err;
    }
    EXPECT_THROW(DivisionModel::fromP(std::nan(""), Size(640, 480)), cv::Exception);
}

TEST(DivisionModel, OneToOneMatchesEquation8)
{
    const Size size(800, 600);
    const double rMax = maxRadius(size, imageCenter(size));
    EXPECT_TRUE(DivisionModel::fromP(-0.49, size).isOneToOne(rMax));
    EXPECT_TRUE(DivisionModel::fromP(3.0, size).isOneToOne(rMax));
    // k1 r_max^2 = 1 is exactly the limit of Equation 7
    EXPECT_FALSE(DivisionModel(1.0 / (rMax * rMax), imageCenter(size)).isOneToOne(rMax));
    EXPECT_TRUE(DivisionModel(0.99 / (rMax * rMax), imageCenter(size)).isOneToOne(rMax));
}

TEST(DivisionModel, DistortUndistortRoundTripOverTheWholeImage)
{
    for (const Size size : { Size(640, 480), Size(1920, 1080) })
        for (double p : { -0.3, 0.1, 1.0, 2.5 })
        {
            const DivisionModel m = DivisionModel::fromP(p, size);
            double worst = 0;
            for (int y = 0; y < size.height; y += 7)
                for (int x = 0; x < size.width; x += 7)
                {
                    const Point2d q(x, y);
                    const Point2d back = m.distortPoint(m.undistortPoint(q));
                    worst = std::max(worst, cv::norm(back - q));
                }
            EXPECT_LT(worst, 1e-9) << size << " p=" << p;
        }
}

TEST(DivisionModel, TwoParameterRoundTrip)
{
    const Size size(1280, 720);
    const Point2d c(650, 350);
    const double rMax = maxRadius(size, c);
    const DivisionModel m(-0.25 / (rMax * rMax), c, -0.05 / std::pow(rMax, 4));
    ASSERT_TRUE(m.isOneToOne(rMax));
    double worst = 0;
    for (int y = 0; y < size.height; y += 11)
        for (int x = 0; x < size.width; x += 11)
        {
            const Point2d q(x, y);
            worst = std::max(worst, cv::norm(m.distortPoint(m.undistortPoint(q)) - q));
        }
    EXPECT_LT(worst, 1e-9);
}

TEST(DivisionModel, TwoParameterInverseBeyondThePoleRadius)
{
    // Barrel k1 and k2 < 0: D = 1 + k1 r^2 + k2 r^4 has a pole, and corrected radii far beyond the
    // pole's radius (the corners of a strong lens's corrected image) have their photo radius just
    // inside it. Starting the inverse on the pole, where D rounds to a tiny value, used to return
    // the pole itself on about 12 % of these models (their corrected radius then ~1e18).
    const double R = 600;
    RNG rng(7);
    int checked = 0;
    for (int k = 0; k < 1000; ++k)
    {
        const double k1n = rng.uniform(-0.9, -0.1), k2n = rng.uniform(-0.3, -0.001);
        const DivisionModel m(k1n / (R * R), Point2d(0, 0), k2n / std::pow(R, 4));
        const double pole = m.monotonicRadius();
        ASSERT_TRUE(std::isfinite(pole));
        for (int i = 0; i < 20; ++i)
        {
            const double rHat = pole * rng.uniform(0.5, 20.0);
            const double r = m.distortRadius(rHat);
            ASSERT_GT(r, 0.0) << "k1n " << k1n << " k2n " << k2n << " rHat " << rHat;
            ASSERT_LT(r, pole);
            ASSERT_NEAR(m.undistortRadius(r), rHat, 1e-9 * rHat) << "k1n " << k1n << " k2n " << k2n;
            ++checked;
        }
    }
    EXPECT_EQ(checked, 20000);
}

TEST(DivisionModel, PointArraysMatchSinglePoints)
{
    const DivisionModel m = DivisionModel::fromP(0.8, Size(640, 480));
    std::vector<Point2f> pts = { { 0, 0 }, { 100, 50 }, { 639, 479 } };
    std::vector<Point2f> und, back;
    undistortPointsDivision(pts, und, m);
    distortPointsDivision(und, back, m);
    ASSERT_EQ(und.size(), pts.size());
    for (size_t i = 0; i < pts.size(); ++i)
    {
        const Point2d e = m.undistortPoint(Point2d(pts[i]));
        EXPECT_NEAR(und[i].x, e.x, 1e-3);
        EXPECT_NEAR(und[i].y, e.y, 1e-3);
        EXPECT_NEAR(back[i].x, pts[i].x, 1e-3);
        EXPECT_NEAR(back[i].y, pts[i].y, 1e-3);
    }
    Mat nx2 = (Mat_<double>(2, 2) << 10, 20, 600, 400), out;
    undistortPointsDivision(nx2, out, m);
    ASSERT_EQ(out.type(), CV_64F);
    EXPECT_NEAR(out.at<double>(1, 0), m.undistortPoint(Point2d(600, 400)).x, 1e-9);
    EXPECT_THROW(undistortPointsDivision(Mat(3, 3, CV_32F, Scalar(0)), out, m), cv::Exception);
}

TEST(DivisionModel, FileStorageRoundTrip)
{
    const DivisionModel m(-1.5e-6, Point2d(321.5, 240.25), 3e-13);
    for (const char* ext : { ".yml", ".json", ".xml" })
    {
        FileStorage fs(std::string("model") + ext, FileStorage::WRITE | FileStorage::MEMORY);
        fs << "model" << m;
        const std::string text = fs.releaseAndGetString();
        FileStorage in(text, FileStorage::READ | FileStorage::MEMORY);
        DivisionModel r;
        in["model"] >> r;
        EXPECT_DOUBLE_EQ(r.k1, m.k1) << ext;
        EXPECT_DOUBLE_EQ(r.k2, m.k2) << ext;
        EXPECT_DOUBLE_EQ(r.center.x, m.center.x) << ext;
        EXPECT_DOUBLE_EQ(r.center.y, m.center.y) << ext;
    }
    FileStorage bad("%YAML:1.0\nmodel: { k1: abc }\n", FileStorage::READ | FileStorage::MEMORY);
    DivisionModel r;
    try
    {
        bad["model"] >> r;
        FAIL();
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, Error::StsParseError);
    }
}

} // namespace
} // namespace opencv_test
