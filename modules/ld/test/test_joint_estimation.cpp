// Joint estimation over several images of one camera: lines from all of them, one model.
#include "test_precomp.hpp"
#include "synthetic_scene.hpp"
#include "refinement_pipeline.hpp" // kMinProminence

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace opencv_test {
namespace {

/** A facade seen through a lens of parameter @p p, of which only the rectangle @p keep is
visible: the rest is a flat sky of the scene's median grey. Rendered without noise, so the sky
has no edge at all and the picture really holds only the few lines of its corner. */
Mat fewLineFacade(double p, int seed, Rect keep, Size size = Size(640, 480))
{
    DivisionModel truth;
    const Mat full = renderDistortedScene(SyntheticSceneParams(SCENE_FACADE, size, p, 0.0, seed), truth);
    Mat sorted;
    cv::sort(full.reshape(1, 1), sorted, SORT_ASCENDING);
    Mat out(full.size(), full.type(), Scalar::all(sorted.at<uchar>(0, sorted.cols / 2)));
    full(keep).copyTo(out(keep));
    return out;
}

//! |p - truth| of the single-image estimate, infinity when it finds no lines.
double singleError(const Mat& image, double truth)
{
    try
    {
        EstimationReport r;
        estimateDivisionModel(image, EstimationParams(), &r);
        return std::abs(r.p - truth);
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, Error::StsObjectNotFound) << e.what();
        return std::numeric_limits<double>::infinity();
    }
}

struct FewLineCase
{
    double p;
    int seed;
};

class JointFewLines : public ::testing::TestWithParam<FewLineCase>
{
};

// Three corners of three different facades, one lens. Each corner alone holds 10-20 short lines
// (or too few to estimate at all); the three together pin p down.
TEST_P(JointFewLines, BeatsTheWorstSingleImage)
{
    const FewLineCase c = GetParam();
    const int w = 640, h = 480;
    const Rect corners[3] = { Rect(0, 0, w / 3, h / 3), Rect(2 * w / 3, 0, w / 3, h / 3),
                              Rect(0, 2 * h / 3, w / 3, h / 3) };
    std::vector<Mat> images;
    double worst = 0;
    for (int i = 0; i < 3; ++i)
    {
        images.push_back(fewLineFacade(c.p, c.seed + i, corners[i]));
        worst = std::max(worst, singleError(images.back(), c.p));
    }
    JointEstimationReport report;
    const DivisionModel model = estimateDivisionModelJoint(images, EstimationParams(), &report);
    const double jointError = std::abs(report.joint.p - c.p);
    EXPECT_LT(jointError, worst) << "p = " << c.p;
    EXPECT_LT(jointError, 0.03) << "p = " << c.p;
    EXPECT_NEAR(model.pForImage(Size(w, h)), report.joint.p, 1e-12);
    EXPECT_EQ(model.center, imageCenter(Size(w, h)));

    ASSERT_EQ(report.images.size(), 3u);
    ASSERT_EQ(report.lineImage.size(), report.joint.lines.size());
    int lines = 0, points = 0;
    for (int i = 0; i < 3; ++i)
    {
        const EstimationReport& r = report.images[i];
        EXPECT_TRUE(r.linesFound) << "image " << i;
        // really few-line images: a full facade gives the 30 lines N allows
        EXPECT_LE(r.numLines, 20) << "image " << i;
        EXPECT_EQ(r.p, report.joint.p);
        EXPECT_EQ((int)std::count(report.lineImage.begin(), report.lineImage.end(), i), r.numLines);
        EXPECT_EQ(r.houghScores.size(), report.joint.houghScores.size());
        // every line of an image lies in its visible corner
        for (const DetectedLine& l : r.lines)
            for (const Point2f& q : l.points)
                ASSERT_TRUE(Rect2f(Point2f(corners[i].tl()) - Point2f(2, 2), Size2f(corners[i].size()) + Size2f(4, 4))
                                .contains(q));
        lines += r.numLines;
        points += r.numPoints;
    }
    EXPECT_EQ(report.joint.numLines, lines);
    EXPECT_EQ(report.joint.numPoints, points);
    EXPECT_LE(report.joint.error, report.joint.error0 + 1e-12);
    // the joint curve is the sum of the images' curves
    for (size_t k = 0; k < report.joint.houghScores.size(); ++k)
        EXPECT_NEAR(report.joint.houghScores[k],
                    report.images[0].houghScores[k] + report.images[1].houghScores[k] +
                        report.images[2].houghScores[k],
                    1e-9 * std::max(1.0, report.joint.houghScores[k]));
    // p0 is the joint curve's best value, unless the curve is flat: then stage 3 started from its
    // other peaks too, and p0 is the peak the lines chose (detail::flatCurveStarts), named in a note
    const std::vector<double>& s = report.joint.houghScores;
    const size_t best = std::max_element(s.begin(), s.end()) - s.begin();
    const bool flat = std::any_of(report.joint.warnings.begin(), report.joint.warnings.end(), [](const String& note) {
        return note.find("the Hough score curve is flat") != String::npos;
    });
    if (!flat)
        EXPECT_EQ(report.joint.p0, report.joint.pValues[best]);
    else
    {
        const size_t k = std::find(report.joint.pValues.begin(), report.joint.pValues.end(), report.joint.p0) -
                         report.joint.pValues.begin();
        ASSERT_LT(k, s.size());
        EXPECT_TRUE((k == 0 || s[k] >= s[k - 1]) && (k + 1 == s.size() || s[k] > s[k + 1])) << "p0 " << report.joint.p0;
        EXPECT_GE(s[k], (1 - cv::ld::detail::kMinProminence) * s[best]);
    }
}

INSTANTIATE_TEST_SUITE_P(Lenses, JointFewLines,
                         ::testing::Values(FewLineCase{ 0.37, 11 }, FewLineCase{ 0.83, 11 }, FewLineCase{ 1.45, 11 }));

TEST(JointEstimation, OneImageIsTheSingleEstimate)
{
    SyntheticSceneParams sp;
    sp.p = 0.67;
    sp.noiseSigma = 2.0;
    DivisionModel truth;
    const Mat image = renderDistortedScene(sp, truth);
    EstimationReport single;
    const DivisionModel a = estimateDivisionModel(image, EstimationParams(), &single);
    JointEstimationReport joint;
    const DivisionModel b = estimateDivisionModelJoint(std::vector<Mat>{ image }, EstimationParams(), &joint);
    EXPECT_EQ(joint.joint.p0, single.p0);
    EXPECT_NEAR(b.k1, a.k1, 1e-6 * std::abs(a.k1));
    EXPECT_EQ(joint.joint.numLines, single.numLines);
    EXPECT_EQ(joint.images[0].p0, single.p0);
}

TEST(JointEstimation, SameImageTwiceGivesTheSameModel)
{
    // A lens below kStrongBarrelKappa (p 0.55: kappa -0.35), where two images are fitted with the
    // paper's one parameter as one image is (a strong barrel lens gets k2 and the centre from two
    // images, and doubled lines halve the variance that decides whether they are kept).
    SyntheticSceneParams sp;
    sp.kind = SCENE_CHECKERBOARD;
    sp.p = 0.55;
    DivisionModel truth;
    const Mat image = renderDistortedScene(sp, truth);
    const DivisionModel once = estimateDivisionModelJoint(std::vector<Mat>{ image });
    JointEstimationReport report;
    const DivisionModel twice = estimateDivisionModelJoint(std::vector<Mat>{ image, image }, EstimationParams(), &report);
    // E is a mean over points, so doubling every line leaves it, and its minimum, unchanged
    EXPECT_NEAR(twice.k1, once.k1, 1e-6 * std::abs(once.k1));
    EXPECT_EQ(report.images[0].numLines, report.images[1].numLines);
}

TEST(JointEstimation, ColourAndGreyImagesMix)
{
    std::vector<Mat> images;
    for (int i = 0; i < 2; ++i)
    {
        SyntheticSceneParams sp;
        sp.p = 0.52;
        sp.seed = 3 + i;
        sp.color = i == 1;
        DivisionModel truth;
        images.push_back(renderDistortedScene(sp, truth));
    }
    JointEstimationReport report;
    estimateDivisionModelJoint(images, EstimationParams(), &report);
    EXPECT_NEAR(report.joint.p, 0.52, 0.01);
}

TEST(JointEstimation, RefusesImagesOfDifferentSizes)
{
    std::vector<Mat> images = { Mat(480, 640, CV_8UC1, Scalar(0)), Mat(480, 640, CV_8UC1, Scalar(0)),
                                Mat(600, 800, CV_8UC1, Scalar(0)) };
    try
    {
        estimateDivisionModelJoint(images);
        FAIL() << "no exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_EQ(e.code, Error::StsBadSize);
        EXPECT_NE(e.err.find("same size"), std::string::npos) << e.err;
        EXPECT_NE(e.err.find("image 2 is 800x600"), std::string::npos) << e.err;
    }
}

TEST(JointEstimation, RefusesBadInput)
{
    auto codeOf = [](const std::function<void()>& f) {
        try
        {
            f();
        }
        catch (const cv::Exception& e)
        {
            return e.code;
        }
        return 0;
    };
    EXPECT_EQ(codeOf([] { estimateDivisionModelJoint(std::vector<Mat>()); }), Error::StsBadArg);
    EXPECT_EQ(codeOf([] { estimateDivisionModelJoint(Mat(100, 100, CV_8UC1, Scalar(3))); }), Error::StsBadArg);
    EXPECT_EQ(codeOf([] { estimateDivisionModelJoint(std::vector<Mat>{ Mat(100, 100, CV_8UC1), Mat() }); }),
              Error::StsBadArg);
    // uniform images: no edges, hence no lines
    EXPECT_EQ(codeOf([] {
                  estimateDivisionModelJoint(std::vector<Mat>(3, Mat(120, 160, CV_8UC1, Scalar(128))));
              }),
              Error::StsObjectNotFound);
    EstimationParams bad;
    bad.cannySigma = -1;
    EXPECT_EQ(codeOf([&] { estimateDivisionModelJoint(std::vector<Mat>(1, Mat(120, 160, CV_8UC1)), bad); }),
              Error::StsOutOfRange);
    // the extended models need Ceres; with it, they are fitted (here: no lines on a uniform image)
    EstimationParams centre;
    centre.model = MODEL_K1_CENTER;
    EXPECT_EQ(codeOf([&] {
                  estimateDivisionModelJoint(std::vector<Mat>(2, Mat(120, 160, CV_8UC1, Scalar(9))), centre);
              }),
              haveCeresRefinement() ? Error::StsObjectNotFound : Error::StsNotImplemented);
    // a bad image is named
    try
    {
        estimateDivisionModelJoint(std::vector<Mat>{ Mat(120, 160, CV_8UC1, Scalar(1)), Mat(120, 160, CV_64FC1) });
        ADD_FAILURE() << "no exception";
    }
    catch (const cv::Exception& e)
    {
        EXPECT_NE(e.err.find("image 1"), std::string::npos) << e.err;
    }
}

TEST(JointEstimation, UniformImagesAmongGoodOnesAreHarmless)
{
    SyntheticSceneParams sp;
    sp.p = 0.91;
    DivisionModel truth;
    const Mat good = renderDistortedScene(sp, truth);
    JointEstimationReport report;
    estimateDivisionModelJoint(std::vector<Mat>{ Mat(good.size(), CV_8UC1, Scalar(90)), good }, EstimationParams(),
                               &report);
    EXPECT_NEAR(report.joint.p, 0.91, 0.01);
    EXPECT_FALSE(report.images[0].linesFound);
    EXPECT_EQ(report.images[0].numEdgePoints, 0);
    EXPECT_TRUE(report.images[1].linesFound);
}

//! Largest displacement, over the four corners, between where two models put the corrected corner.
double cornerDistance(const DivisionModel& a, const DivisionModel& b, Size size)
{
    double worst = 0;
    for (Point2d corner : { Point2d(0, 0), Point2d(size.width - 1, 0), Point2d(0, size.height - 1),
                            Point2d(size.width - 1, size.height - 1) })
        worst = std::max(worst, cv::norm(a.undistortPoint(corner) - b.undistortPoint(corner)));
    return worst;
}

//! Four scenes through one lens of parameter @p p and second coefficient k2 r_max^4 = @p k2n about
//! the image centre, or about the image centre moved by @p shift, with light noise.
std::vector<Mat> fourScenes(double p, double k2n, DivisionModel& truth, Point2d shift = Point2d())
{
    std::vector<Mat> images;
    int seed = 21;
    for (int kind : { SCENE_FACADE, SCENE_CHECKERBOARD, SCENE_SEGMENTS, SCENE_FACADE })
    {
        SyntheticSceneParams sp(kind, Size(640, 480), p, 2.0, seed++);
        sp.center = imageCenter(sp.size) + shift;
        sp.k2 = k2n / std::pow(maxRadius(sp.size, imageCenter(sp.size)), 4);
        images.push_back(renderDistortedScene(sp, truth));
    }
    return images;
}

// A mild lens that one parameter cannot follow (here a two-parameter division model; a real
// rectilinear lens's polynomial is another, doc/accuracy.md): over several photos the default
// estimate fits k2 about the image centre and keeps it, because it predicts the held-out photos'
// lines better; with the rule off, the paper's one parameter misses the corners by pixels.
TEST(JointEstimation, AMildLensGetsItsSecondTermAcrossPhotos)
{
    if (!haveCeresRefinement())
        GTEST_SKIP() << "this build of ld has no Ceres: the second term needs it";
    DivisionModel truth;
    const std::vector<Mat> images = fourScenes(0.4, -0.15, truth);
    const double rMax = maxRadius(images[0].size(), truth.center);
    ASSERT_TRUE(truth.isOneToOne(rMax));
    ASSERT_GT(truth.k1 * rMax * rMax, cv::ld::detail::kStrongBarrelKappa); // not the strong-lens rule
    JointEstimationReport report;
    const DivisionModel m = estimateDivisionModelJoint(images, EstimationParams(), &report);
    EXPECT_EQ(report.joint.fittedModel, MODEL_K1K2);
    EXPECT_EQ(m.center, truth.center);
    EXPECT_LT(cornerDistance(m, truth, images[0].size()), 1.0);
    EstimationParams one;
    one.extendStrongLenses = false;
    JointEstimationReport r1;
    const DivisionModel m1 = estimateDivisionModelJoint(images, one, &r1);
    EXPECT_EQ(r1.joint.fittedModel, MODEL_K1);
    EXPECT_GT(cornerDistance(m1, truth, images[0].size()), 3.0);
}

// A mild lens whose optical axis misses the image centre by 6 % of r_max (the left camera of
// OpenCV's stereo samples: 23 px in 640x480, doc/accuracy.md): over several photos the default
// frees the centre (kJointCentreZ) and finds it, and the corners follow the truth, which the model
// about the image centre misses. Over the same scenes through a lens centred exactly, the centre
// stays the image's.
TEST(JointEstimation, AnOffCentreMildLensGetsItsCentreAcrossPhotos)
{
    if (!haveCeresRefinement())
        GTEST_SKIP() << "this build of ld has no Ceres: the free centre needs it";
    DivisionModel truth;
    const std::vector<Mat> images = fourScenes(0.25, 0.0, truth, Point2d(20, -12));
    ASSERT_GT(truth.k1 * std::pow(maxRadius(images[0].size(), truth.center), 2), cv::ld::detail::kStrongBarrelKappa);
    JointEstimationReport report;
    const DivisionModel m = estimateDivisionModelJoint(images, EstimationParams(), &report);
    EXPECT_EQ(report.joint.fittedModel, MODEL_K1K2_CENTER);
    EXPECT_LT(cv::norm(m.center - truth.center), 4.0) << m.center << " for " << truth.center;
    EXPECT_LT(cornerDistance(m, truth, images[0].size()), 1.0);
    EstimationParams fixedCentre;
    fixedCentre.model = MODEL_K1K2;
    const DivisionModel mFixed = estimateDivisionModelJoint(images, fixedCentre);
    EXPECT_GT(cornerDistance(mFixed, truth, images[0].size()), 2.0 * cornerDistance(m, truth, images[0].size()));

    const std::vector<Mat> centred = fourScenes(0.25, 0.0, truth);
    JointEstimationReport r;
    const DivisionModel c = estimateDivisionModelJoint(centred, EstimationParams(), &r);
    EXPECT_EQ(c.center, truth.center) << "fitted " << r.joint.fittedModel;
    EXPECT_NEAR(r.joint.p, 0.25, 0.01);
}

// A lens that is the paper's model exactly gains nothing from the term: whichever model the
// cross-validation keeps, the corners stay where the truth puts them.
TEST(JointEstimation, AOneParameterLensLosesNothingToTheRule)
{
    DivisionModel truth;
    const std::vector<Mat> images = fourScenes(0.4, 0.0, truth);
    JointEstimationReport report;
    const DivisionModel m = estimateDivisionModelJoint(images, EstimationParams(), &report);
    EXPECT_LT(cornerDistance(m, truth, images[0].size()), 1.0) << "fitted " << report.joint.fittedModel;
    EXPECT_NEAR(report.joint.p, 0.4, 0.01);
}

// One photo of a mild lens that one parameter cannot follow: the default fits k2 about the image
// centre and keeps it, since the photo's held-out lines prefer it well beyond chance
// (kSinglePhotoSecondTermZ); one parameter misses the corners by 8 to 24 px. A lens that is the
// paper's model exactly keeps its one parameter in every photo: its held-out lines gain from the
// term only by chance, which that bar turns away.
TEST(JointEstimation, OnePhotoOfAMildLensGetsItsSecondTermWhereItsLinesWantIt)
{
    if (!haveCeresRefinement())
        GTEST_SKIP() << "this build of ld has no Ceres: the second term needs it";
    DivisionModel truth;
    const std::vector<Mat> images = fourScenes(0.4, 0.1, truth);
    int close = 0;
    for (size_t i = 0; i < images.size(); ++i)
    {
        SCOPED_TRACE(cv::format("scene %d", (int)i));
        EstimationReport r, r1;
        const DivisionModel m = estimateDivisionModel(images[i], EstimationParams(), r);
        EstimationParams one;
        one.extendStrongLenses = false;
        const DivisionModel m1 = estimateDivisionModel(images[i], one, r1);
        ASSERT_GT(r1.kappa, cv::ld::detail::kStrongBarrelKappa); // not the strong-lens rule
        EXPECT_EQ(r.fittedModel, MODEL_K1K2);
        EXPECT_EQ(m.center, imageCenter(images[i].size()));
        const double err = cornerDistance(m, truth, images[i].size()), err1 = cornerDistance(m1, truth, images[i].size());
        EXPECT_GT(err1, 5.0);
        EXPECT_LT(err, 0.6 * err1);
        close += err < 1.0;
    }
    EXPECT_GE(close, 3);

    const std::vector<Mat> exact = fourScenes(0.4, 0.0, truth);
    for (size_t i = 0; i < exact.size(); ++i)
    {
        EstimationReport r;
        const DivisionModel m = estimateDivisionModel(exact[i], EstimationParams(), r);
        EXPECT_EQ(r.fittedModel, MODEL_K1) << "scene " << i;
        EXPECT_NEAR(r.p, 0.4, 0.01) << "scene " << i;
        EXPECT_LT(cornerDistance(m, truth, exact[i].size()), 2.0) << "scene " << i;
    }
}

} // namespace
} // namespace opencv_test
