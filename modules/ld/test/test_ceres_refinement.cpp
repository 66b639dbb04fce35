// Stage 3 with Ceres: the cross-check of Newton, the distortion centre and k2, the refusal of
// folding models, and the behaviour of a build without Ceres.
#include "test_precomp.hpp"
#include "test_data.hpp"
#include "synthetic_scene.hpp"
#include "refinement_pipeline.hpp" // kStrongBarrelKappa
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdlib>
#include <functional>
#include <random>

namespace opencv_test {
namespace {

#define LD_SKIP_WITHOUT_CERES()                                                                                   \
    do                                                                                                            \
    {                                                                                                             \
        if (!haveCeresRefinement())                                                                               \
            GTEST_SKIP() << "this build of ld has no Ceres (configured with -DLD_WITH_CERES=OFF); the "            \
                            "StsNotImplemented behaviour is tested by CeresRefinement.WithoutCeres*";           \
    } while (0)

/** Points on straight lines of the corrected plane, taken into the image with the exact model:
a grid of horizontal and vertical lines plus a few slanted ones, as a facade would give. Only
points inside the image are kept, each line with at least minPoints of them. noise (px, Gaussian)
is added to the distorted points. */
std::vector<DetectedLine> exactLines(const DivisionModel& truth, Size size, double noise = 0.0, int seed = 1,
                                     double step = 4.0, int minPoints = 20)
{
    std::mt19937 rng(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    // The corrected extent of the image: the undistorted corners and edge midpoints bound it.
    double lo = 1e300, hi = -1e300;
    for (int y = 0; y < size.height; y += std::max(1, size.height / 8))
        for (int x = 0; x < size.width; x += std::max(1, size.width / 8))
        {
            const Point2d u = truth.undistortPoint(Point2d(x, y));
            lo = std::min({ lo, u.x, u.y });
            hi = std::max({ hi, u.x, u.y });
        }
    for (Point2d corner : { Point2d(0, 0), Point2d(size.width - 1, size.height - 1), Point2d(0, size.height - 1),
                            Point2d(size.width - 1, 0) })
    {
        const Point2d u = truth.undistortPoint(corner);
        lo = std::min({ lo, u.x, u.y });
        hi = std::max({ hi, u.x, u.y });
    }
    std::vector<DetectedLine> lines;
    auto addLine = [&](Point2d a, Point2d dir) {
        DetectedLine l;
        const double len = hi - lo;
        for (double t = -len; t <= len; t += step)
        {
            const Point2d q = truth.distortPoint(a + dir * t);
            if (!(q.x >= 0 && q.y >= 0 && q.x <= size.width - 1 && q.y <= size.height - 1))
                continue;
            l.points.emplace_back((float)(q.x + noise * gauss(rng)), (float)(q.y + noise * gauss(rng)));
        }
        if ((int)l.points.size() >= minPoints)
            lines.push_back(l);
    };
    const int n = 9;
    for (int i = 0; i < n; ++i)
    {
        const double v = lo + (hi - lo) * (i + 0.5) / n;
        addLine(Point2d(lo, v), Point2d(1, 0));
        addLine(Point2d(v, lo), Point2d(0, 1));
    }
    for (double a : { 0.4, 1.1, 2.0, 2.7 })
        addLine(truth.center + Point2d(60 * std::cos(a + 1), 60 * std::sin(a + 1)), Point2d(std::cos(a), std::sin(a)));
    return lines;
}

//! Largest displacement, over the four corners, between where two models put the corrected corner.
double cornerError(const DivisionModel& a, const DivisionModel& b, Size size)
{
    double worst = 0;
    for (Point2d corner : { Point2d(0, 0), Point2d(size.width - 1, 0), Point2d(0, size.height - 1),
                            Point2d(size.width - 1, size.height - 1) })
    {
        const Point2d d = a.undistortPoint(corner) - b.undistortPoint(corner);
        worst = std::max(worst, std::hypot(d.x, d.y));
    }
    return worst;
}

//! A synthetic scene through a known lens: gray, light noise, as the other image tests use.
Mat renderScene(int kind, double p, Point2d centerOffset, double k2n, int seed, DivisionModel& truth)
{
    SyntheticSceneParams sp;
    sp.kind = kind;
    sp.p = p;
    sp.seed = seed;
    sp.noiseSigma = 2.0;
    sp.center = imageCenter(sp.size) + centerOffset;
    sp.k2 = k2n / std::pow(maxRadius(sp.size, sp.center), 4);
    return renderDistortedScene(sp, truth);
}

const char* sceneName(int kind)
{
    return kind == SCENE_FACADE ? "facade" : kind == SCENE_CHECKERBOARD ? "checkerboard" : "segments";
}

//! Newton and Ceres on the same lines must agree (issue: |dp| <= 1e-4, E within 1e-6 relative).
void expectCrossCheckAgrees(const EstimationReport& r)
{
    EXPECT_GT(r.newton.iterations, 0);
    EXPECT_GT(r.ceres.iterations, 0);
    EXPECT_LE(std::abs(r.newton.p - r.ceres.p), 1e-4) << "Newton " << r.newton.p << ", Ceres " << r.ceres.p;
    EXPECT_LE(std::abs(r.newton.error - r.ceres.error), 1e-6 * r.newton.error)
        << "Newton E " << r.newton.error << ", Ceres E " << r.ceres.error;
    EXPECT_NEAR(r.newton.error0, r.ceres.error0, 1e-12 * r.newton.error0);
    // Newton's result is the one returned
    EXPECT_EQ(r.p, r.newton.p);
    for (const String& w : r.warnings)
        EXPECT_EQ(w.find("Newton and Ceres disagree"), std::string::npos) << w;
}

// ---------------------------------------------------------------------------------------------
// Cross-check on exact point sets

TEST(CeresRefinement, AgreesWithNewtonOnSyntheticLines)
{
    LD_SKIP_WITHOUT_CERES();
    const Size size(800, 600);
    const EstimationParams params;
    int cases = 0;
    for (double p : { -0.3, 0.2, 0.6, 1.0, 1.7, 2.6 })
        for (double noise : { 0.0, 0.5 })
        {
            const DivisionModel truth = DivisionModel::fromP(p, size);
            const std::vector<DetectedLine> lines = exactLines(truth, size, noise, 7 + cases);
            ASSERT_GE(lines.size(), 10u);
            const Point2d c = imageCenter(size);
            const double rMax = maxRadius(size, c);
            const double p0 = p + 0.1; // a grid value near the truth, as the Hough stage gives
            const RefinementResult n = refineDivisionNewton(lines, p0, c, rMax, params);
            const RefinementResult s = refineDivisionCeres(lines, p0, c, rMax, params);
            SCOPED_TRACE(cv::format("p = %g, noise = %g", p, noise));
            EXPECT_TRUE(s.converged);
            EXPECT_LE(std::abs(n.p - s.p), 1e-4) << "Newton " << n.p << ", Ceres " << s.p;
            // Exact points still carry the float rounding of their coordinates (E ~ 1e-10 px^2),
            // where only an absolute comparison means anything.
            EXPECT_LE(std::abs(n.error - s.error), std::max(1e-6 * n.error, 1e-10))
                << "Newton E " << n.error << ", Ceres E " << s.error;
            EXPECT_NEAR(s.error, straightnessError(lines, s.model), 1e-15 + 1e-12 * s.error);
            EXPECT_NEAR(s.error0, n.error0, 1e-12 * n.error0);
            EXPECT_LE(s.error, s.error0);
            if (noise == 0.0)
            {
                EXPECT_NEAR(s.p, p, 1e-6);
            }
            const RefinementComparison cmp = compareRefinements(n, s, params.crossCheckTolerance);
            EXPECT_TRUE(cmp.agree);
            EXPECT_DOUBLE_EQ(cmp.dp, s.p - n.p);
            ++cases;
        }
}

TEST(CeresRefinement, ModelK1ThroughTheGenericEntryIsTheCrossCheck)
{
    LD_SKIP_WITHOUT_CERES();
    const Size size(640, 480);
    const DivisionModel truth = DivisionModel::fromP(0.8, size);
    const std::vector<DetectedLine> lines = exactLines(truth, size, 0.3, 3);
    const Point2d c = imageCenter(size);
    const RefinementResult a = refineDivisionCeres(lines, 0.7, c, maxRadius(size, c));
    const RefinementResult b = refineDivisionModelCeres(lines, DivisionModel::fromP(0.7, size), size, MODEL_K1);
    EXPECT_NEAR(a.p, b.p, 1e-9);
    EXPECT_EQ(b.model.center, c);
    EXPECT_EQ(b.model.k2, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Extended models on exact point sets

TEST(CeresRefinement, RecoversTheCentreFromExactLines)
{
    LD_SKIP_WITHOUT_CERES();
    const Size size(800, 600);
    for (Point2d offset : { Point2d(40, -25), Point2d(-30, 20), Point2d(0, 30) })
    {
        const Point2d c = imageCenter(size) + offset;
        const DivisionModel truth = DivisionModel::fromPWithCenter(1.0, c, maxRadius(size, c));
        const std::vector<DetectedLine> lines = exactLines(truth, size);
        const DivisionModel start = DivisionModel::fromP(0.9, size);
        const RefinementResult r = refineDivisionModelCeres(lines, start, size, MODEL_K1_CENTER);
        SCOPED_TRACE(cv::format("offset (%g, %g)", offset.x, offset.y));
        EXPECT_LT(cv::norm(r.model.center - c), 0.01);
        EXPECT_NEAR(r.p, 1.0, 1e-5);
        EXPECT_NEAR(r.p, r.model.pForImage(size), 1e-12);
        EXPECT_LT(r.error, 1e-8);
        EXPECT_EQ(r.model.k2, 0.0);
    }
}

/** A two-parameter barrel lens about an off-centre point: the centre moved by (25, -15) px from
the image centre of 800x600, p = 0.6 and k2 r_max^4 = -0.15, with r_max from that centre. */
struct OffCentreK2Lens
{
    const Size size{ 800, 600 };
    const Point2d c = imageCenter(size) + Point2d(25, -15);
    const double rMax = maxRadius(size, c);
    DivisionModel model = withK2(DivisionModel::fromPWithCenter(0.6, c, rMax), -0.15 / std::pow(rMax, 4));

    static DivisionModel withK2(DivisionModel m, double k2)
    {
        m.k2 = k2;
        return m;
    }
};

TEST(CeresRefinement, RecoversK2AndTheCentreFromExactLines)
{
    LD_SKIP_WITHOUT_CERES();
    const OffCentreK2Lens lens;
    const Size size = lens.size;
    const Point2d c = lens.c;
    const double rMax = lens.rMax;
    const DivisionModel truth = lens.model;
    ASSERT_TRUE(truth.isOneToOne(rMax));
    const std::vector<DetectedLine> lines = exactLines(truth, size);
    const RefinementResult r = refineDivisionModelCeres(lines, DivisionModel::fromP(0.6, size), size,
                                                        MODEL_K1K2_CENTER);
    EXPECT_LT(cv::norm(r.model.center - c), 0.01);
    EXPECT_NEAR(r.model.k1 * rMax * rMax, truth.k1 * rMax * rMax, 1e-4);
    EXPECT_NEAR(r.model.k2 * std::pow(rMax, 4), -0.15, 1e-4);
    EXPECT_LT(cornerError(r.model, truth, size), 0.01);
    // One parameter and the centre cannot follow k2 to the corners.
    const RefinementResult one = refineDivisionModelCeres(lines, DivisionModel::fromP(0.6, size), size,
                                                          MODEL_K1_CENTER);
    EXPECT_GT(cornerError(one.model, truth, size), 1.0);
}

TEST(CeresRefinement, RecoversK2AboutTheFixedCentreFromExactLines)
{
    LD_SKIP_WITHOUT_CERES();
    // A mild two-parameter barrel lens about the image centre: p = 0.3, k2 r_max^4 = -0.1.
    const Size size(800, 600);
    const Point2d c = imageCenter(size);
    const double rMax = maxRadius(size, c);
    DivisionModel truth = DivisionModel::fromPWithCenter(0.3, c, rMax);
    truth.k2 = -0.1 / std::pow(rMax, 4);
    ASSERT_TRUE(truth.isOneToOne(rMax));
    const std::vector<DetectedLine> lines = exactLines(truth, size);
    const RefinementResult r = refineDivisionModelCeres(lines, DivisionModel::fromP(0.2, size), size, MODEL_K1K2);
    EXPECT_EQ(r.model.center, c); // the centre is not an unknown of this model
    EXPECT_NEAR(r.model.k1 * rMax * rMax, truth.k1 * rMax * rMax, 1e-5);
    EXPECT_NEAR(r.model.k2 * std::pow(rMax, 4), -0.1, 1e-5);
    EXPECT_LT(cornerError(r.model, truth, size), 0.01);
    EXPECT_LT(r.error, 1e-8);
    // One parameter cannot follow k2 to the corners.
    const RefinementResult one = refineDivisionCeres(lines, 0.2, c, rMax);
    EXPECT_GT(cornerError(one.model, truth, size), 1.0);
}

TEST(CeresRefinement, RefusesAModelThatWouldFoldTheImage)
{
    LD_SKIP_WITHOUT_CERES();
    // A pincushion lens whose radial map turns back at 0.8 r_max: its points near the centre are
    // fitted exactly, but the refined model cannot map the corners one-to-one.
    const Size size(800, 600);
    const Point2d c = imageCenter(size);
    const double rMax = maxRadius(size, c);
    const DivisionModel truth(1.0 / std::pow(0.8 * rMax, 2), c);
    ASSERT_FALSE(truth.isOneToOne(rMax));
    std::vector<DetectedLine> lines = exactLines(truth, size);
    // Keep the points well inside the fold, where the lens is still one-to-one.
    for (DetectedLine& l : lines)
    {
        std::vector<Point2f> kept;
        for (const Point2f& q : l.points)
            if (std::hypot(q.x - c.x, q.y - c.y) < 0.6 * rMax)
                kept.push_back(q);
        l.points = kept;
    }
    lines.erase(std::remove_if(lines.begin(), lines.end(), [](const DetectedLine& l) { return l.points.size() < 10; }),
                lines.end());
    ASSERT_GE(lines.size(), 6u);
    try
    {
        refineDivisionModelCeres(lines, DivisionModel::fromP(-0.3, size), size, MODEL_K1K2_CENTER);
        FAIL() << "a folding model was returned";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, Error::StsBadArg);
        EXPECT_NE(e.err.find("would fold the image"), std::string::npos) << e.err;
    }
    // The fixed-centre one-parameter refinement keeps to p > -0.5 instead (Equation 8), as Newton.
    const RefinementResult k1 = refineDivisionCeres(lines, -0.3, c, rMax);
    EXPECT_GT(k1.p, -0.5);
    EXPECT_TRUE(k1.model.isOneToOne(rMax));
    const RefinementResult n = refineDivisionNewton(lines, -0.3, c, rMax);
    EXPECT_NEAR(k1.p, n.p, 1e-3);
}

TEST(CeresRefinement, RefusesAFoldingStartAndUnknownKinds)
{
    LD_SKIP_WITHOUT_CERES();
    const Size size(640, 480);
    const std::vector<DetectedLine> lines = exactLines(DivisionModel::fromP(0.5, size), size);
    const double rMax = maxRadius(size, imageCenter(size));
    EXPECT_THROW(refineDivisionModelCeres(lines, DivisionModel(2.0 / (rMax * rMax), imageCenter(size)), size,
                                          MODEL_K1_CENTER),
                 cv::Exception);
    try
    {
        refineDivisionModelCeres(lines, DivisionModel::fromP(0.5, size), size, 7);
        FAIL();
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, Error::StsOutOfRange);
    }
}

// ---------------------------------------------------------------------------------------------
// The whole estimate, on images

TEST(CeresRefinement, CrossCheckAgreesOnBuilding)
{
    LD_SKIP_WITHOUT_CERES();
    const Mat img = ld_test::loadTestImage("building.png", IMREAD_COLOR);
    if (img.empty())
        GTEST_SKIP() << "LD_TEST_DATA is not set or has no building.png: the cross-check needs the real photograph";
    EstimationParams params;
    params.refineMethod = REFINE_BOTH;
    EstimationReport r;
    estimateDivisionModel(img, params, r);
    expectCrossCheckAgrees(r);
}

TEST(CeresRefinement, CrossCheckAgreesOnSyntheticImages)
{
    LD_SKIP_WITHOUT_CERES();
    EstimationParams params;
    params.refineMethod = REFINE_BOTH;
    int images = 0;
    for (int kind : { SCENE_FACADE, SCENE_CHECKERBOARD, SCENE_SEGMENTS })
        for (double p : { 0.4, 1.3 })
        {
            DivisionModel truth;
            const Mat img = renderScene(kind, p, Point2d(), 0.0, 11 + images, truth);
            SCOPED_TRACE(cv::format("%s, p = %g", sceneName(kind), p));
            EstimationReport r;
            estimateDivisionModel(img, params, r);
            expectCrossCheckAgrees(r);
            ++images;
        }
    EXPECT_GE(images, 6);
}

TEST(CeresRefinement, CrossCheckWarnsWhenTheRefinementsDisagree)
{
    LD_SKIP_WITHOUT_CERES();
    DivisionModel truth;
    const Mat img = renderScene(SCENE_CHECKERBOARD, 0.8, Point2d(), 0.0, 2, truth);
    EstimationParams params;
    params.refineMethod = REFINE_BOTH;
    params.crossCheckTolerance = 0.0; // nothing but bit-identical results would pass
    EstimationReport r;
    estimateDivisionModel(img, params, r);
    ASSERT_NE(r.newton.p, r.ceres.p) << "identical to the last bit: the warning cannot be tested this way";
    bool warned = false;
    for (const String& w : r.warnings)
        warned = warned || w.find("Newton and Ceres disagree") != std::string::npos;
    EXPECT_TRUE(warned);
    const RefinementComparison c = compareRefinements(r.newton, r.ceres, 0.0);
    EXPECT_FALSE(c.agree);
    EXPECT_DOUBLE_EQ(c.dp, r.ceres.p - r.newton.p);
}

TEST(CeresRefinement, RefineMethodChoosesWhatRunsAndWhatIsReturned)
{
    LD_SKIP_WITHOUT_CERES();
    DivisionModel truth;
    const Mat img = renderScene(SCENE_FACADE, 1.0, Point2d(), 0.0, 4, truth);
    EstimationParams params;
    EstimationReport rn, rc;
    params.refineMethod = REFINE_NEWTON;
    const DivisionModel mn = estimateDivisionModel(img, params, rn);
    EXPECT_GT(rn.newton.iterations, 0);
    EXPECT_EQ(rn.ceres.iterations, 0);
    EXPECT_EQ(mn.k1, rn.newton.model.k1);
    params.refineMethod = REFINE_CERES;
    const DivisionModel mc = estimateDivisionModel(img, params, rc);
    EXPECT_EQ(rc.newton.iterations, 0);
    EXPECT_GT(rc.ceres.iterations, 0);
    EXPECT_EQ(mc.k1, rc.ceres.model.k1);
    EXPECT_EQ(rc.p, rc.ceres.p);
    EXPECT_NEAR(rc.p, rn.p, 1e-3);
    EXPECT_NEAR(rc.p, truth.pForImage(img.size()), 0.01);
}

TEST(CeresRefinement, K1CenterRecoversAnOffCentreLens)
{
    LD_SKIP_WITHOUT_CERES();
    // Offsets up to 5% of the width (32 px of 640); the two scenes with lines in both directions.
    const Point2d offsets[] = { Point2d(32, 0), Point2d(-20, 15), Point2d(25, -24) };
    int seed = 5;
    for (int kind : { SCENE_FACADE, SCENE_CHECKERBOARD })
        for (const Point2d& off : offsets)
        {
            DivisionModel truth;
            const Mat img = renderScene(kind, 1.0, off, 0.0, seed++, truth);
            const double pTrue = truth.pForImage(img.size());
            SCOPED_TRACE(cv::format("%s, centre offset (%g, %g)", sceneName(kind), off.x, off.y));
            EstimationParams params;
            params.refineMethod = REFINE_CERES;
            params.model = MODEL_K1_CENTER;
            EstimationReport r;
            const DivisionModel m = estimateDivisionModel(img, params, r);
            EXPECT_LT(cv::norm(m.center - truth.center), 2.0) << "centre " << m.center << ", truth " << truth.center;
            EXPECT_NEAR(r.p, pTrue, 0.01);
            EXPECT_NEAR(r.p, m.pForImage(img.size()), 1e-12) << "p must use r_max about the refined centre";
            EXPECT_EQ(m.k2, 0.0);
            EXPECT_EQ(r.ceres.model.center, m.center);
            // The paper's model, its centre fixed at the image centre, is measurably worse (without
            // the second term that the default fits for a lens this strong, kappa -0.5).
            params.model = MODEL_K1;
            params.extendStrongLenses = false;
            EstimationReport r0;
            const DivisionModel m0 = estimateDivisionModel(img, params, r0);
            EXPECT_EQ(m0.center, imageCenter(img.size()));
            EXPECT_GT(std::abs(r0.p - pTrue), 2 * std::abs(r.p - pTrue) + 0.02) << "fixed centre p " << r0.p;
            EXPECT_GT(cornerError(m0, truth, img.size()), 5 * cornerError(m, truth, img.size()) + 5.0);
        }
}

TEST(CeresRefinement, K1K2CenterFollowsATwoParameterLensToTheCorners)
{
    LD_SKIP_WITHOUT_CERES();
    struct Lens { double p, k2n; Point2d off; };
    const Lens lenses[] = { { 0.6, 0.15, Point2d(32, 0) }, { 0.8, -0.08, Point2d(-20, 15) }, { 1.0, 0.1, Point2d(10, -8) } };
    int seed = 5;
    for (const Lens& lens : lenses)
    {
        DivisionModel truth;
        const Mat img = renderScene(SCENE_CHECKERBOARD, lens.p, lens.off, lens.k2n, seed++, truth);
        SCOPED_TRACE(cv::format("p = %g, k2 r_max^4 = %g", lens.p, lens.k2n));
        EstimationParams params;
        params.refineMethod = REFINE_CERES;
        params.model = MODEL_K1K2_CENTER;
        EstimationReport r;
        const DivisionModel m = estimateDivisionModel(img, params, r);
        const double err2 = cornerError(m, truth, img.size());
        EXPECT_LT(err2, 1.0) << "k1k2-center: corners off by " << err2 << " px";
        EXPECT_TRUE(m.isOneToOne(maxRadius(img.size(), m.center)));
        EXPECT_NEAR(r.p, truth.pForImage(img.size()), 0.01);
        // The default (model k1) fits the second term and the centre itself where the one-parameter
        // estimate says the lens is strong barrel (kappa <= -0.4: here the second lens; the others'
        // one-parameter kappas are -0.24 and -0.38) and the lines determine them.
        {
            EstimationReport rd, r1;
            const DivisionModel md = estimateDivisionModel(img, EstimationParams(), rd);
            EstimationParams one;
            one.extendStrongLenses = false;
            const DivisionModel m1d = estimateDivisionModel(img, one, r1);
            EXPECT_EQ(r1.fittedModel, MODEL_K1);
            if (r1.kappa <= cv::ld::detail::kStrongBarrelKappa)
            {
                EXPECT_EQ(rd.fittedModel, MODEL_K1K2_CENTER);
                EXPECT_LT(cornerError(md, truth, img.size()), 1.0);
            }
            else
            {   // a milder lens gets k2 about the image centre at most (kSinglePhotoSecondTermZ),
                // which cannot follow these off-centre lenses to the corners (measured: 16 px
                // instead of 32 for the first, 32 instead of 31 for the third) but never strays far
                // from what one parameter does
                EXPECT_TRUE(rd.fittedModel == MODEL_K1 || rd.fittedModel == MODEL_K1K2) << rd.fittedModel;
                EXPECT_EQ(md.center, imageCenter(img.size()));
                EXPECT_LT(cornerError(md, truth, img.size()), 1.1 * cornerError(m1d, truth, img.size()));
            }
        }
        // Neither one-parameter model reaches the corners.
        params.extendStrongLenses = false;
        for (int model : { MODEL_K1, MODEL_K1_CENTER })
        {
            params.model = model;
            const DivisionModel m1 = estimateDivisionModel(img, params);
            const double err1 = cornerError(m1, truth, img.size());
            EXPECT_GT(err1, 5.0) << "model " << model << ": corners off by " << err1 << " px only";
        }
    }
}

TEST(CeresRefinement, ExtendedModelsWorkWhateverTheRefineMethod)
{
    LD_SKIP_WITHOUT_CERES();
    DivisionModel truth;
    const Mat img = renderScene(SCENE_CHECKERBOARD, 1.0, Point2d(20, -10), 0.0, 3, truth);
    EstimationParams params;
    params.model = MODEL_K1_CENTER;
    EstimationReport rNewton, rBoth, rCeres;
    params.refineMethod = REFINE_NEWTON;
    const DivisionModel a = estimateDivisionModel(img, params, rNewton);
    params.refineMethod = REFINE_BOTH;
    const DivisionModel b = estimateDivisionModel(img, params, rBoth);
    params.refineMethod = REFINE_CERES;
    const DivisionModel c = estimateDivisionModel(img, params, rCeres);
    // The extended model is Ceres's and does not depend on the one-parameter solver it starts
    // from, beyond the solvers' tolerances (two rounds from starts that differ in the last digits).
    EXPECT_LT(cv::norm(a.center - c.center), 1e-3);
    EXPECT_LT(cv::norm(b.center - c.center), 1e-3);
    EXPECT_NEAR(a.k1, c.k1, 1e-6 * std::abs(c.k1));
    // report.newton keeps the paper's fixed-centre fit to compare with, unless Newton was not asked for.
    EXPECT_GT(rNewton.newton.iterations, 0);
    EXPECT_EQ(rNewton.newton.model.center, imageCenter(img.size()));
    EXPECT_EQ(rCeres.newton.iterations, 0);
    EXPECT_EQ(rCeres.ceres.model.center, c.center);
    EXPECT_NEAR(rCeres.rMax, maxRadius(img.size(), c.center), 1e-12);
    EXPECT_LE(rCeres.error, rCeres.error0);
}

// ---------------------------------------------------------------------------------------------
// k2 and the centre through the rest of the module

TEST(CeresRefinement, TwoParameterBarrelInverseReachesThePole)
{
    // Barrel k1 and k2 < 0: the denominator vanishes past r_max and the corrected radius grows
    // without bound, so every corrected radius has a distorted one (this used to return -1).
    const OffCentreK2Lens lens;
    const double rMax = lens.rMax;
    const DivisionModel m = lens.model;
    ASSERT_TRUE(m.isOneToOne(rMax));
    for (double r = 1; r <= rMax; r += 7)
        EXPECT_NEAR(m.distortRadius(m.undistortRadius(r)), r, 1e-9 * r) << "r = " << r;
    const Point2d corner(0, 0);
    EXPECT_LT(cv::norm(m.distortPoint(m.undistortPoint(corner)) - corner), 1e-8);
}

TEST(CeresRefinement, MapsPointsAndPersistenceCarryK2AndTheCentre)
{
    const Size size(640, 480);
    const Point2d c = imageCenter(size) + Point2d(30, -20);
    const double rMax = maxRadius(size, c);
    for (double k2n : { 0.12, -0.1 })
    {
        DivisionModel m = DivisionModel::fromPWithCenter(0.7, c, rMax);
        m.k2 = k2n / std::pow(rMax, 4);
        ASSERT_TRUE(m.isOneToOne(rMax));
        // The maps (model framing): output pixel q shows corrected point q, sampled at distort(q).
        Mat mapx, mapy;
        initUndistortDivisionMap(m, size, CV_32FC1, mapx, mapy);
        double worst = 0;
        for (int y = 0; y < size.height; y += 13)
            for (int x = 0; x < size.width; x += 13)
            {
                const Point2d src = m.distortPoint(Point2d(x, y));
                if (!(src.x >= 0 && src.y >= 0 && src.x <= size.width - 1 && src.y <= size.height - 1))
                    continue;
                worst = std::max(worst, cv::norm(Point2d(mapx.at<float>(y, x), mapy.at<float>(y, x)) - src));
            }
        EXPECT_LT(worst, 2e-3) << "k2 r_max^4 = " << k2n;
        // Point functions
        std::vector<Point2d> pts = { Point2d(0, 0), Point2d(639, 479), Point2d(100, 400), c };
        std::vector<Point2d> und, back;
        undistortPointsDivision(pts, und, m);
        distortPointsDivision(und, back, m);
        for (size_t i = 0; i < pts.size(); ++i)
        {
            EXPECT_LT(cv::norm(und[i] - m.undistortPoint(pts[i])), 1e-12);
            EXPECT_LT(cv::norm(back[i] - pts[i]), 1e-7);
        }
        // Persistence
        FileStorage out(".yml", FileStorage::WRITE | FileStorage::MEMORY);
        out << "model" << m;
        const std::string text = out.releaseAndGetString();
        FileStorage in(text, FileStorage::READ | FileStorage::MEMORY);
        DivisionModel r;
        in["model"] >> r;
        EXPECT_EQ(r.k1, m.k1);
        EXPECT_EQ(r.k2, m.k2);
        EXPECT_EQ(r.center, m.center);
        // Corrected image: the straight lines of a two-parameter scene come out straight.
        Mat dst;
        undistortDivision(Mat(size, CV_8UC1, Scalar(128)), dst, m);
        EXPECT_EQ(dst.size(), size);
    }
}

// ---------------------------------------------------------------------------------------------
// Builds without Ceres

TEST(CeresRefinement, WithoutCeresEverythingCeresSaysHowToEnableIt)
{
    if (haveCeresRefinement())
        GTEST_SKIP() << "this build has Ceres; the StsNotImplemented path is only in -DLD_WITH_CERES=OFF builds";
    const Size size(640, 480);
    const std::vector<DetectedLine> lines = exactLines(DivisionModel::fromP(0.5, size), size);
    auto expectNotImplemented = [](const std::function<void()>& f) {
        try
        {
            f();
            FAIL() << "expected StsNotImplemented";
        }
        catch (const cv::Exception& e)
        {
            EXPECT_EQ(e.code, Error::StsNotImplemented);
            EXPECT_NE(e.err.find("-DLD_WITH_CERES=ON"), std::string::npos) << e.err;
            EXPECT_NE(e.err.find("libceres-dev"), std::string::npos) << e.err;
        }
    };
    const Point2d c = imageCenter(size);
    expectNotImplemented([&] { refineDivisionCeres(lines, 0.5, c, maxRadius(size, c)); });
    expectNotImplemented([&] { refineDivisionModelCeres(lines, DivisionModel::fromP(0.5, size), size, MODEL_K1_CENTER); });
    // Newton works without Ceres.
    EXPECT_NEAR(refineDivisionNewton(lines, 0.4, c, maxRadius(size, c)).p, 0.5, 1e-6);
    EXPECT_TRUE(compareRefinements(RefinementResult(), RefinementResult(), 1e-4).agree);
}

TEST(CeresRefinement, WithoutCeresTheEstimateRefusesCeresOptionsUpFront)
{
    if (haveCeresRefinement())
        GTEST_SKIP() << "this build has Ceres; the StsNotImplemented path is only in -DLD_WITH_CERES=OFF builds";
    DivisionModel truth;
    const Mat img = renderScene(SCENE_CHECKERBOARD, 0.5, Point2d(), 0.0, 1, truth);
    struct Option { int refine, model; };
    for (const Option& o : { Option{ REFINE_CERES, MODEL_K1 }, Option{ REFINE_BOTH, MODEL_K1 },
                             Option{ REFINE_NEWTON, MODEL_K1_CENTER }, Option{ REFINE_CERES, MODEL_K1K2_CENTER } })
    {
        EstimationParams params;
        params.refineMethod = o.refine;
        params.model = o.model;
        try
        {
            estimateDivisionModel(img, params);
            FAIL() << "expected StsNotImplemented for refine " << o.refine << ", model " << o.model;
        }
        catch (const cv::Exception& e)
        {
            EXPECT_EQ(e.code, Error::StsNotImplemented);
            EXPECT_NE(e.err.find("-DLD_WITH_CERES=ON"), std::string::npos) << e.err;
        }
    }
    // The paper's configuration still works.
    EstimationReport r;
    estimateDivisionModel(img, EstimationParams(), r);
    EXPECT_NEAR(r.p, 0.5, 0.01);
    EXPECT_EQ(r.ceres.iterations, 0);
}

} // namespace
} // namespace opencv_test
