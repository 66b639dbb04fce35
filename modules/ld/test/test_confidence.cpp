// The uncertainty and the verdict of an estimate against a synthetic truth (issue: how far to
// trust an estimate): the true p lies within 3 standard deviations in most scenes, and a scene
// built to be unanswerable is flagged unreliable.
#include "test_precomp.hpp"
#include "synthetic_scene.hpp"
#include "refinement_pipeline.hpp" // fillReport

#include <opencv2/imgproc.hpp>

namespace opencv_test {
namespace {

/* How far the picture of model @p est is from the picture of @p truth, as imageStd measures it:
over a 9x7 grid of the frame, the photo position each corrected position (under est) shows moves
by u = truth.distort(est.undistort(g)) - g; the least-squares similarity (zoom and turn about
est's centre, shift) is taken out of u, and the RMS of what is left is the figure, px. */
double frameDeviation(const DivisionModel& est, const DivisionModel& truth, Size size)
{
    Mat A(2 * 63, 4, CV_64F), u(2 * 63, 1, CV_64F);
    int row = 0;
    for (int gy = 0; gy <= 6; ++gy)
        for (int gx = 0; gx <= 8; ++gx, row += 2)
        {
            const Point2d g(size.width * gx / 8.0 - 0.5, size.height * gy / 6.0 - 0.5);
            const Point2d d = truth.distortPoint(est.undistortPoint(g)) - g, c = g - est.center;
            A.at<double>(row, 0) = c.x, A.at<double>(row, 1) = -c.y, A.at<double>(row, 2) = 1, A.at<double>(row, 3) = 0;
            A.at<double>(row + 1, 0) = c.y, A.at<double>(row + 1, 1) = c.x, A.at<double>(row + 1, 2) = 0,
                                    A.at<double>(row + 1, 3) = 1;
            u.at<double>(row) = d.x, u.at<double>(row + 1) = d.y;
        }
    Mat similarity;
    solve(A, u, similarity, DECOMP_SVD);
    const Mat left = u - A * similarity;
    return std::sqrt(left.dot(left) / 63);
}

TEST(Confidence, TrueErrorWithinThreeStandardDeviations)
{
    // Scenes of every kind, with noise and JPEG, p from mild to strong, some with few lines
    // (segments) and curved distractors: the figure is the share of them whose true error lies
    // within 3 p_std (target: at least 80 %).
    int inside = 0, total = 0, insideFrame = 0;
    const double ps[] = { 0.15, 0.6, 1.1, 1.7, 2.4 };
    int seed = 11;
    for (int kind : { SCENE_FACADE, SCENE_CHECKERBOARD, SCENE_SEGMENTS })
        for (double p : ps)
        {
            SyntheticSceneParams sp;
            sp.kind = kind;
            sp.p = p;
            sp.noiseSigma = 2.0;
            sp.jpegQuality = 85;
            sp.seed = seed++;
            DivisionModel truth;
            const Mat img = renderDistortedScene(sp, truth);
            EstimationReport r;
            DivisionModel est;
            try
            {
                est = estimateDivisionModel(img, EstimationParams(), &r);
            }
            catch (const cv::Exception&)
            {
                continue;
            }
            ++total;
            EXPECT_GT(r.pStd, 0.0);
            EXPECT_GT(r.cornerStd, 0.0);
            const bool within = std::abs(r.p - p) <= 3 * r.pStd;
            inside += within;
            if (!within)
                std::printf("outside 3 sigma: kind %d, p %.2f: estimate %.4f +- %.4f\n", kind, p, r.p, r.pStd);
            // The same in the picture, for every model the estimate returns: the whole-image
            // deviation from the truth within 3 imageStd, which is below the corner figure.
            EXPECT_GT(r.imageStd, 0.0);
            EXPECT_LT(r.imageStd, r.cornerStd);
            const double deviation = frameDeviation(est, truth, img.size());
            const bool withinFrame = deviation <= 3 * r.imageStd;
            insideFrame += withinFrame;
            if (!withinFrame)
                std::printf("outside 3 sigma over the frame: kind %d, p %.2f (%s): %.3f px, image_px %.3f\n", kind, p,
                            distortionModelName(r.fittedModel).c_str(), deviation, r.imageStd);
        }
    ASSERT_GE(total, 12);
    std::printf("true error within 3 p_std: %d of %d; over the frame within 3 image_px: %d\n", inside, total,
                insideFrame);
    EXPECT_GE(inside, (int)std::ceil(0.8 * total));
    EXPECT_GE(insideFrame, (int)std::ceil(0.8 * total));
}

TEST(Confidence, LinesOnlyNearTheCentreAreFlagged)
{
    SyntheticSceneParams sp;
    sp.p = 1.0;
    sp.seed = 3;
    DivisionModel truth;
    Mat img = renderDistortedScene(sp, truth);
    // Everything farther than 35 % of r_max from the centre is a flat grey: the lines that remain
    // say little about the borders.
    const Point2d c = imageCenter(img.size());
    const double R = maxRadius(img.size(), c);
    Mat mask(img.size(), CV_8U, Scalar(0));
    circle(mask, Point(cvRound(c.x), cvRound(c.y)), cvRound(0.35 * R), Scalar(255), FILLED);
    Mat flat(img.size(), img.type(), Scalar::all(128));
    img.copyTo(flat, mask);
    EstimationReport r;
    try
    {
        estimateDivisionModel(flat, EstimationParams(), &r);
    }
    catch (const cv::Exception& e)
    {
        // "no lines found" is an acceptable answer too: nothing is claimed.
        EXPECT_EQ(e.code, Error::StsObjectNotFound);
        return;
    }
    EXPECT_FALSE(r.reliable);
    EXPECT_LT(r.evidence.reach, 0.5);
    bool said = false;
    for (const String& w : r.warnings)
        said |= w.find("the lines lie near the centre") != std::string::npos;
    EXPECT_TRUE(said);
}

TEST(Confidence, AClearSceneIsReliable)
{
    SyntheticSceneParams sp;
    sp.kind = SCENE_CHECKERBOARD;
    sp.p = 0.8;
    sp.seed = 4;
    sp.curvedDistractors = false;
    DivisionModel truth;
    const Mat img = renderDistortedScene(sp, truth);
    EstimationReport r;
    estimateDivisionModel(img, EstimationParams(), &r);
    EXPECT_NEAR(r.p, 0.8, 0.01);
    EXPECT_TRUE(r.reliable) << (r.warnings.empty() ? std::string() : std::string(r.warnings[0]));
    EXPECT_GT(r.evidence.reach, 0.5);
    EXPECT_LT(r.cornerStd, 1.0);
}

/* A strong pincushion near the fold p = -0.5 (skimage's rocket.jpg gave p = -0.417 +- 0.0078): one
standard deviation more of kappa leaves the farthest corner without a distorted position, so the
corner figure is infinite, and the verdict says what that means instead of "inf px". */
TEST(Confidence, AnUncertaintyReachingTheFoldIsSaidInWords)
{
    const Size size(640, 427);
    const Point2d c = imageCenter(size);
    const double R = maxRadius(size, c);
    cv::ld::detail::Stage3Outcome out;
    out.imageSize = size;
    out.rMax = R;
    out.chosen.model = DivisionModel::fromPWithCenter(-0.417, c, R);
    out.chosen.p = -0.417;
    out.pStd = 0.0078;
    EstimationReport r;
    r.imageSize = size;
    r.p0 = -0.4;
    cv::ld::detail::fillReport(r, out, EstimationParams());
    EXPECT_FALSE(std::isfinite(r.cornerStd));
    EXPECT_FALSE(r.reliable);
    const std::string expected = "unreliable: the model is uncertain: one standard deviation of p (0.0078) takes the "
                                 "model to one that folds the image before its corners; add photos with --joint";
    bool found = false;
    for (const String& w : r.warnings)
    {
        EXPECT_EQ(std::string(w).find("inf px"), std::string::npos) << w;
        found = found || std::string(w) == expected;
    }
    EXPECT_TRUE(found);
}

TEST(Confidence, AFisheyeBeyondTheDefaultRangeIsFound)
{
    // p = 4.5 lies past the default p_max = 3: the search extends its range instead of failing.
    SyntheticSceneParams sp;
    sp.kind = SCENE_CHECKERBOARD;
    sp.p = 4.5;
    sp.seed = 6;
    DivisionModel truth;
    const Mat img = renderDistortedScene(sp, truth);
    EstimationReport r;
    estimateDivisionModel(img, EstimationParams(), &r);
    EXPECT_GT(r.evidence.pSearchedMax, 3.0);
    EXPECT_NEAR(r.p, 4.5, 0.1);
    EXPECT_FALSE(r.evidence.atRangeEnd);
}

TEST(Confidence, ARefinementPastTheSearchedRangeSearchesOn)
{
    // A facade at p = 4.5 whose score curve has a flat top below p = 3: p0 = 2.9 is inside the
    // default range (so the range does not grow from the curve alone) and the refinement walks to
    // the lines' p, past p_max. That is no runaway (it failed with "no lines found" once). The lines
    // wanting a p the Hough stage never voted, the search goes on up to there and stage 3 starts
    // again from the grid's best of the longer curve (it stopped at p0 = 2.9 and was flagged as a
    // move far from p0, before): p0 and p now agree, and the estimate is reliable.
    SyntheticSceneParams sp;
    sp.kind = SCENE_FACADE;
    sp.p = 4.5;
    sp.seed = 2;
    sp.noiseSigma = 1;
    sp.size = Size(640, 640);
    DivisionModel truth;
    const Mat img = renderDistortedScene(sp, truth);
    EstimationParams params;
    params.fastSearch = false;
    // The one-parameter stage 3 is what this is about: by default this strong lens (kappa -0.82)
    // is also fitted with k2 and the centre, kept here since its held-out lines lean (by chance:
    // the render is an exact division model) towards them, and the one-parameter rules of the
    // verdict do not apply to that model.
    params.extendStrongLenses = false;
    EstimationReport r;
    estimateDivisionModel(img, params, &r);
    EXPECT_GT(r.evidence.pSearchedMax, 4.5); // searched past the default p_max = 3
    EXPECT_NEAR(r.p0, 4.5, 0.15);
    EXPECT_NEAR(r.p, 4.5, 0.1);
    for (const String& w : r.warnings)
        EXPECT_EQ(std::string(w).find("the refinement moved p"), std::string::npos) << w;
    EXPECT_TRUE(r.reliable) << (r.warnings.empty() ? std::string() : std::string(r.warnings[0]));
}

} // namespace
} // namespace opencv_test
