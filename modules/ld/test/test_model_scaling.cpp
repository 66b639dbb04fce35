// rescaleDivisionModel: a model carried to a resized image (same aspect ratio) corrects it exactly
// as the original corrects the original; another aspect ratio is refused.
#include "test_precomp.hpp"
#include "synthetic_scene.hpp"

#include <opencv2/imgproc.hpp>

namespace opencv_test {
namespace {

//! cv::resize's map of pixel-centre coordinates: pixel i covers [i - 0.5, i + 0.5].
Point2d resized(Point2d x, double sx, double sy) { return Point2d(sx * (x.x + 0.5) - 0.5, sy * (x.y + 0.5) - 0.5); }

TEST(ModelScaling, PointsMapExactlyUnderTheResize)
{
    const Size from(1072, 712);
    for (double s : { 0.5, 0.25, 2.0, 1.5 })
    {
        const Size to(cvRound(from.width * s), cvRound(from.height * s));
        for (const DivisionModel& m : { DivisionModel::fromP(1.3, from), DivisionModel::fromP(-0.3, from),
                                        DivisionModel(-2.1e-7, Point2d(520.25, 370.75), 3.0e-14) })
        {
            const DivisionModel r = rescaleDivisionModel(m, from, to);
            EXPECT_NEAR(r.k1, m.k1 / (s * s), 1e-15 * std::abs(m.k1) / (s * s));
            EXPECT_NEAR(r.k2, m.k2 / (s * s * s * s), 1e-15 * std::abs(m.k2) / (s * s * s * s) + 1e-30);
            EXPECT_NEAR(r.center.x, s * (m.center.x + 0.5) - 0.5, 1e-12);
            // p, the relative change of a radius, is the same at the scaled radius
            const double rMax = maxRadius(from, m.center);
            EXPECT_NEAR(r.toP(s * rMax), m.toP(rMax), 1e-12);
            if (m.center == imageCenter(from))
            {
                EXPECT_NEAR(r.center.x, (to.width - 1) / 2.0, 1e-12);
                EXPECT_NEAR(r.center.y, (to.height - 1) / 2.0, 1e-12);
                // ... but r_max goes to the corner pixel centres, which do not scale by s
                EXPECT_NEAR(r.pForImage(to), m.pForImage(from), 0.03);
            }
            for (int y = 0; y < from.height; y += 37)
                for (int x = 0; x < from.width; x += 41)
                {
                    const Point2d a = resized(m.undistortPoint(Point2d(x, y)), s, s);
                    const Point2d b = r.undistortPoint(resized(Point2d(x, y), s, s));
                    EXPECT_NEAR(a.x, b.x, 1e-9 * std::max(1.0, s));
                    EXPECT_NEAR(a.y, b.y, 1e-9 * std::max(1.0, s));
                }
            // there and back gives the model again
            const DivisionModel back = rescaleDivisionModel(r, to, from);
            EXPECT_NEAR(back.k1, m.k1, 1e-15 * std::abs(m.k1));
            EXPECT_NEAR(back.k2, m.k2, 1e-15 * std::abs(m.k2) + 1e-30);
            EXPECT_NEAR(back.center.x, m.center.x, 1e-9);
            EXPECT_NEAR(back.center.y, m.center.y, 1e-9);
        }
    }
}

TEST(ModelScaling, SameSizeIsIdentity)
{
    const DivisionModel m = DivisionModel::fromP(0.8, Size(640, 480));
    const DivisionModel r = rescaleDivisionModel(m, Size(640, 480), Size(640, 480));
    EXPECT_EQ(r.k1, m.k1);
    EXPECT_EQ(r.center, m.center);
}

TEST(ModelScaling, RoundedSidesKeepTheImageCentre)
{
    // 4000x3000 -> 1333x1000: the same 4:3 up to rounding to whole pixels.
    const Size from(4000, 3000), to(1333, 1000);
    EXPECT_TRUE(sameAspectRatio(from, to));
    const DivisionModel m = DivisionModel::fromP(0.6, from);
    const DivisionModel r = rescaleDivisionModel(m, from, to);
    EXPECT_NEAR(r.center.x, (to.width - 1) / 2.0, 1e-9);
    EXPECT_NEAR(r.center.y, (to.height - 1) / 2.0, 1e-9);
    EXPECT_NEAR(r.pForImage(to), 0.6, 2e-3);
}

TEST(ModelScaling, AnotherAspectRatioIsRefused)
{
    const DivisionModel m = DivisionModel::fromP(0.6, Size(1600, 1200));
    EXPECT_FALSE(sameAspectRatio(Size(1600, 1200), Size(1920, 1080)));
    try
    {
        rescaleDivisionModel(m, Size(1600, 1200), Size(1920, 1080));
        FAIL() << "expected an exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, Error::StsBadArg);
        EXPECT_NE(e.err.find("1600x1200"), std::string::npos) << e.err;
        EXPECT_NE(e.err.find("1920x1080"), std::string::npos) << e.err;
        EXPECT_NE(e.err.find("aspect ratio"), std::string::npos) << e.err;
    }
    EXPECT_THROW(rescaleDivisionModel(m, Size(0, 10), Size(10, 10)), cv::Exception);
    EXPECT_THROW(rescaleDivisionModel(m, Size(640, 480), Size(641, 480 * 2)), cv::Exception);
}

TEST(ModelScaling, ResizedPhotoIsCorrectedAsTheOriginal)
{
    // Correcting a half-size copy with the rescaled model gives the half-size copy of the
    // corrected original (up to the resampling of the two paths).
    SyntheticSceneParams sp;
    sp.kind = SCENE_FACADE;
    sp.size = Size(1280, 960);
    sp.p = 1.1;
    DivisionModel m;
    const Mat full = renderDistortedScene(sp, m);
    Mat fixedFull, expected, half, fixedHalf, wrongHalf;
    undistortDivision(full, fixedFull, m);
    resize(fixedFull, expected, Size(640, 480), 0, 0, INTER_AREA);
    resize(full, half, Size(640, 480), 0, 0, INTER_AREA);
    undistortDivision(half, fixedHalf, rescaleDivisionModel(m, full.size(), half.size()));
    // the unscaled model on the small image: the wrong correction the rescale avoids
    undistortDivision(half, wrongHalf, m);
    const double good = cv::norm(fixedHalf, expected, NORM_L1) / (double)expected.total();
    const double bad = cv::norm(wrongHalf, expected, NORM_L1) / (double)expected.total();
    EXPECT_LT(good, 3.0) << "mean |difference| in grey levels";
    EXPECT_GT(bad, 4 * good);
}

} // namespace
} // namespace opencv_test
