// Accuracy on real lenses against their calibrated truth ($LD_TEST_DATA/realgt, its README's
// figures, computed by the same code as ld_eval_real). Thresholds come from the truth: the floor
// is the best one-parameter division model, so a target is a multiple of it, never an earlier
// output of ld. Skipped, saying so, without LD_TEST_DATA.
#include <gtest/gtest.h>

#include "fisheye_room.hpp"
#include "realgt_eval.hpp"
#include "realgt_test_data.hpp"
#include "relens.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace {

using namespace cv;
using namespace ld_realgt;

std::string setFolder(const std::string& name)
{
    return realgtSetFolder(name);
}

struct SetRun
{
    TruthSet truth;
    double floor = 0, none = 0;
    std::vector<double> errors, ps;
    std::vector<bool> reliable;
    std::vector<int> fittedModel;
    std::vector<double> cornerStd;
    std::vector<size_t> photo; //!< truth.photos index of each estimate (errors ... cornerStd)
    std::vector<Mat> images;
    int failures = 0;
};

SetRun runSetUncached(const std::string& folder, int limit)
{
    SetRun s;
    s.truth = TruthSet::load(folder);
    s.floor = divisionFloor(s.truth).error.rmsPx;
    s.none = wholeImageError(s.truth, ld::DivisionModel(0, ld::imageCenter(s.truth.imageSize))).rmsPx;
    for (size_t i = 0; i < s.truth.photos.size(); ++i)
    {
        const Photo& p = s.truth.photos[i];
        if (!p.used)
            continue;
        if (limit && (int)s.images.size() >= limit)
            break;
        const Mat img = imread(folder + "/" + p.file, IMREAD_UNCHANGED);
        EXPECT_FALSE(img.empty()) << p.file;
        s.images.push_back(img);
        ld::EstimationReport r;
        try
        {
            const ld::DivisionModel m = ld::estimateDivisionModel(img, ld::EstimationParams(), &r);
            s.errors.push_back(wholeImageError(s.truth, m).rmsPx);
            s.ps.push_back(r.p);
            s.reliable.push_back(r.reliable);
            s.fittedModel.push_back(r.fittedModel);
            s.cornerStd.push_back(r.cornerStd);
            s.photo.push_back(i);
        }
        catch (const cv::Exception& e)
        {
            ++s.failures;
            ADD_FAILURE() << p.file << ": " << e.err;
        }
    }
    return s;
}

//! Each set is estimated once per test program (the tests read the same runs).
const SetRun& runSet(const std::string& folder, int limit = 0)
{
    static std::map<std::pair<std::string, int>, SetRun> runs;
    auto it = runs.find({ folder, limit });
    if (it == runs.end())
        it = runs.emplace(std::make_pair(folder, limit), runSetUncached(folder, limit)).first;
    return it->second;
}

//! The joint estimate (default parameters) over a run's photos: its whole-image error, px.
double jointError(const SetRun& s, ld::JointEstimationReport& report)
{
    const ld::DivisionModel m = ld::estimateDivisionModelJoint(s.images, ld::EstimationParams(), &report);
    return wholeImageError(s.truth, m).rmsPx;
}

#define LD_REALGT_SET(var, name)                                                                    \
    const std::string var = setFolder(name);                                                        \
    if (var.empty())                                                                                \
    {                                                                                               \
        GTEST_SKIP() << "LD_TEST_DATA is not set or has no realgt/" name ": real-lens accuracy skipped"; \
    }

/** Per set with visible distortion: median <= max(2 floor, floor + 0.5 px) and no photo of a
chessboard without lines; where @p allBeyondFlagged, every photo beyond max(2 floor, floor + 1 px)
flagged unreliable (the false alarms are counted over all sets: VerdictAgainstTruth). */
void expectDistortedSet(const SetRun& s, bool checkWorst, bool allBeyondFlagged)
{
    EXPECT_EQ(s.failures, 0);
    const double med = median(s.errors);
    std::printf("%s: %zu photos, median %.2f px, floor %.2f, no correction %.2f\n", s.truth.name.c_str(),
                s.errors.size(), med, s.floor, s.none);
    EXPECT_LE(med, std::max(2 * s.floor, s.floor + 0.5));
    const double bound = std::max(2 * s.floor, s.floor + 1.0);
    double worst = 0;
    int within = 0, withinFlagged = 0, beyond = 0, beyondFlagged = 0;
    for (size_t i = 0; i < s.errors.size(); ++i)
    {
        worst = std::max(worst, s.errors[i]);
        if (s.errors[i] > bound)
        {
            ++beyond;
            beyondFlagged += !s.reliable[i];
            if (allBeyondFlagged)
            {
                EXPECT_FALSE(s.reliable[i]) << "photo " << i << ": error " << s.errors[i] << " px not flagged";
            }
        }
        else
        {
            ++within;
            withinFlagged += !s.reliable[i];
        }
    }
    std::printf("%s: beyond %.2f px: %d photos, %d flagged; within: %d, %d flagged\n", s.truth.name.c_str(), bound,
                beyond, beyondFlagged, within, withinFlagged);
    if (checkWorst)
    {
        EXPECT_LE(worst, 3 * s.floor + 1.0);
    }
}

// ld_eval_real --sample: a seed names the same photos on every machine. The expected draws were
// computed by an independent implementation (Python) of the Mersenne twister's init_genrand and
// tempering, which the standard fixes for std::mt19937 (its 10000th output from the default seed
// is 4123659995), and of the partial Fisher-Yates shuffle documented in realgt_eval.hpp.
TEST(RealgtSample, ASeedNamesTheSamePhotosOnEveryMachine)
{
    auto indices = [](const std::vector<bool>& kept) {
        std::vector<int> i;
        for (size_t k = 0; k < kept.size(); ++k)
            if (kept[k])
                i.push_back((int)k);
        return i;
    };
    EXPECT_EQ(indices(drawPhotos(21, 8, 1)), (std::vector<int>{ 2, 3, 7, 12, 14, 17, 18, 20 }));
    EXPECT_EQ(indices(drawPhotos(21, 8, 5)), (std::vector<int>{ 6, 8, 10, 11, 13, 14, 15, 18 }));
    EXPECT_EQ(indices(drawPhotos(16, 3, 1)), (std::vector<int>{ 5, 6, 15 }));
    // a sample as large as the set, or larger, is the set
    EXPECT_EQ(indices(drawPhotos(4, 4, 9)), (std::vector<int>{ 0, 1, 2, 3 }));
    EXPECT_EQ(indices(drawPhotos(4, 10, 9)), (std::vector<int>{ 0, 1, 2, 3 }));
    EXPECT_TRUE(indices(drawPhotos(0, 3, 1)).empty());
}

TEST(RealLenses, FullFrameFisheye)
{
    LD_REALGT_SET(dir, "fisheye640");
    // Not every photo beyond the bound is flagged yet (1 of 2; see the action camera below).
    expectDistortedSet(runSet(dir), true, false);
}

TEST(RealLenses, ActionCamera)
{
    LD_REALGT_SET(dir, "gopro_hero3");
    // The worst photo within 3 floor + 1 px: where the chessboard covers part of the frame, the
    // one-parameter model that straightens its lines is not the one that fits the whole lens best,
    // and the second term that stage 3 fits for strong lenses follows the lens there (0495, 0497,
    // 0498: 4.83, 4.43, 3.94 px with one parameter). Not every photo beyond 2 floors is flagged yet
    // (doc/accuracy.md and doc/confidence.md give the figures). A build without Ceres has no second
    // term, and its worst photo is 0495's 4.83 px: only the median is its target.
    expectDistortedSet(runSet(dir), ld::haveCeresRefinement(), false);
}

/* 3D_L0503: a dark photo whose chessboard's short rows score alike at every p, so that the Hough
curve is flat within 14 % and its maximum, p = 0.8, is noise (the lens's best p over the frame is
1.49). From there the lines settled at p = 0.88, 9.9 px from the truth; the curve's other peaks
are starts too now, and the lines chose (detail::mostConsistentRun). */
//! One photo of a set estimated with the default parameters, with the set's truth and floor.
struct OnePhoto
{
    TruthSet truth;
    double floor = 0;
    ld::EstimationReport r;
    ld::DivisionModel m;
};

OnePhoto estimateOnePhoto(const std::string& dir, const std::string& file)
{
    OnePhoto o;
    o.truth = TruthSet::load(dir);
    o.floor = divisionFloor(o.truth).error.rmsPx;
    const Mat img = imread(dir + "/" + file, IMREAD_UNCHANGED);
    if (img.empty())
        throw std::runtime_error("cannot read " + dir + "/" + file);
    o.m = ld::estimateDivisionModel(img, ld::EstimationParams(), &o.r);
    return o;
}

TEST(RealLenses, AFlatScoreCurveIsDecidedByTheLines)
{
    LD_REALGT_SET(dir, "gopro_hero3");
    const OnePhoto o = estimateOnePhoto(dir, "3D_L0503.JPG");
    const ld::EstimationReport& r = o.r;
    EXPECT_LT(r.evidence.peakProminence, 0.15);
    const double best = r.pValues[std::max_element(r.houghScores.begin(), r.houghScores.end()) - r.houghScores.begin()];
    EXPECT_NE(r.p0, best); // another peak won
    EXPECT_TRUE(std::any_of(r.warnings.begin(), r.warnings.end(), [](const String& w) {
        return w.rfind("the Hough score curve is flat, so its highest value p = 0.80 is no better a start", 0) == 0;
    }));
    EXPECT_FALSE(r.reliable); // the curve is still flat: the estimate says so
    EXPECT_LE(wholeImageError(o.truth, o.m).rmsPx, 2 * o.floor);
}

/* 11-11-47 of the full-frame fisheye: its score curve flattens into a plateau from p = 2.4 to the
default range's top (4053 at 2.7, 4044 at 3.0), so the best value lay inside the range and the
search stopped there; its lines settled at p = 2.70, 1.61 px from the truth (floor 0.76). A
plateau that reaches the top is searched one stretch further (detail::plateauChunkAbove). */
TEST(RealLenses, AScorePlateauThatReachesTheRangesTopIsSearchedFurther)
{
    LD_REALGT_SET(dir, "fisheye640");
    const OnePhoto o = estimateOnePhoto(dir, "04E6768321D0_07-27-2015_11-11-47.jpg");
    EXPECT_GT(o.r.pValues.back(), 3.05); // the range grew past the default top
    EXPECT_LE(wholeImageError(o.truth, o.m).rmsPx, std::max(2 * o.floor, o.floor + 0.5));
}

TEST(RealLenses, NullControlIsNotMadeWorse)
{
    LD_REALGT_SET(dir, "webcam960");
    const SetRun s = runSet(dir);
    EXPECT_EQ(s.failures, 0);
    // A lens with almost no distortion: the correction must not add any (median within 0.3 px of
    // leaving the photo alone, and no photo corrected as if it had a real lens).
    EXPECT_LE(median(s.errors), s.none + 0.3);
    for (double p : s.ps)
        EXPECT_LT(std::abs(p), 0.15);
}

TEST(RealLenses, NullControlReadsItsChessboards)
{
    /* The issue asks |p| <= 0.05 of every photo of the null control. Where an estimate goes beyond
    it, the photo's own chessboard is straightest at nearly that p (patternKappa, against the
    calibration's detected corners, not ld's lines): the sheet or the lens bends there, and the
    estimate reads it. Over the set the boards alone want p from -0.18 to +0.15, so an estimate
    made of noise would not land next to its board: nearer to the board's p than to no distortion
    by a factor of two at least (measured: within 0.003, 0.012, 0.000 and 0.023 on the four). */
    LD_REALGT_SET(dir, "webcam960");
    const SetRun& s = runSet(dir);
    int beyond = 0;
    for (size_t i = 0; i < s.ps.size(); ++i)
    {
        if (std::abs(s.ps[i]) <= 0.05)
            continue;
        ++beyond;
        const double kappa = patternKappa(s.truth.photos[s.photo[i]], s.truth.imageSize);
        const double boardP = -kappa / (1 + kappa);
        EXPECT_LT(std::abs(s.ps[i] - boardP), 0.5 * std::abs(s.ps[i]))
            << s.truth.photos[s.photo[i]].file << ": p = " << s.ps[i] << ", its chessboard's p = " << boardP;
    }
    // and such photos stay the exception
    EXPECT_LE(4 * beyond, (int)s.ps.size());
}

// The webcam's gt.json states a coverage (0.665 of the farthest corner) beyond where its used
// corners reach (0.512), where its k3 = 15 is extrapolated. Scored within the corners, as the
// README defines coverage (ld_eval_real --within-corners), its truth gives the README's own floor and
// no-correction figures (0.28 and 0.50 px), and the null control meets the null target:
// median within 0.3 px of the floor.
TEST(RealLenses, NullControlWithinItsCornersMeetsTheNullTarget)
{
    LD_REALGT_SET(dir, "webcam960");
    const SetRun& s = runSet(dir);
    TruthSet within = s.truth;
    const double reach = cornerReachFraction(within);
    ASSERT_LT(reach, within.coverageFraction - 0.1);
    within.coverageFraction = reach;
    const double floor = divisionFloor(within).error.rmsPx;
    EXPECT_NEAR(floor, 0.28, 0.03);
    EXPECT_NEAR(wholeImageError(within, ld::DivisionModel(0, ld::imageCenter(within.imageSize))).rmsPx, 0.50, 0.03);
    std::vector<double> errors;
    for (size_t i = 0; i < s.images.size(); ++i)
        errors.push_back(wholeImageError(within, ld::estimateDivisionModel(s.images[i])).rmsPx);
    EXPECT_LE(median(errors), floor + 0.3);
}

TEST(RealLenses, PatternKappaRecoversAKnownLens)
{
    // The evaluator's board figure on a pattern whose distortion is known: a flat 9 x 6 board in
    // one corner of a 960 x 720 frame, distorted by division models from pincushion to a fisheye.
    const Size size(960, 720);
    const Point2d c = ld::imageCenter(size);
    const double R = ld::maxRadius(size, c);
    for (double kappa : { 0.08, -0.05, -0.6, -0.8 })
    {
        const ld::DivisionModel m(kappa / (R * R), c);
        Photo photo;
        photo.cols = 9;
        for (int r = 0; r < 6; ++r)
            for (int k = 0; k < 9; ++k)
                photo.corners.push_back(m.distortPoint(Point2d(560 + 30 * k, 420 + 30 * r)));
        EXPECT_NEAR(patternKappa(photo, size), kappa, 1e-3) << kappa;
    }
}

TEST(RealLenses, JointEstimateReachesTheFloor)
{
    for (const char* name : { "fisheye640", "gopro_hero3" })
    {
        const std::string dir = setFolder(name);
        if (dir.empty())
            GTEST_SKIP() << "LD_TEST_DATA is not set: real-lens accuracy skipped";
        const SetRun& s = runSet(dir, 8);
        ld::JointEstimationReport jr;
        const double e = jointError(s, jr);
        std::printf("%s joint over %zu photos: %.2f px, floor %.2f (%.2fx)\n", name, s.images.size(), e, s.floor,
                    e / s.floor);
        // The target. Both lenses are strong barrel (kappa -0.6 and -0.8): stage 3 fits
        // k2 and the centre too and keeps them where the lines determine them (refineStage3):
        // the action camera's joint estimate keeps them, 0.87x (1.25x with one parameter); the
        // fisheye's does not (one standard deviation moves its corners by 1.1 px), 1.04x.
        EXPECT_LE(e, 1.25 * s.floor) << name;
        if (std::string(name) == "gopro_hero3" && ld::haveCeresRefinement())
        {
            EXPECT_EQ(jr.joint.fittedModel, (int)ld::MODEL_K1K2_CENTER) << name;
        }
        EXPECT_GT(jr.joint.pStd, 0.0);
    }
}

//! The photos of a set resized by a factor, the truth scaled with them (TruthSet::scaled), each
//! estimated with the default parameters: their whole-image errors and the scaled set's floor.
struct ScaledRun
{
    std::vector<double> errors;
    double floor = 0;
};

ScaledRun runScaled(const std::string& dir, const char* name, double scale)
{
    ScaledRun run;
    const TruthSet t = TruthSet::load(dir).scaled(scale);
    run.floor = divisionFloor(t).error.rmsPx;
    for (const Photo& p : t.photos)
    {
        if (!p.used)
            continue;
        const Mat img = imread(dir + "/" + p.file, IMREAD_UNCHANGED);
        EXPECT_FALSE(img.empty()) << p.file;
        if (img.empty())
            continue;
        ld::EstimationReport r;
        try
        {
            run.errors.push_back(
                wholeImageError(t, ld::estimateDivisionModel(t.scaledPhoto(img), ld::EstimationParams(), &r)).rmsPx);
            EXPECT_EQ(r.imageSize, t.imageSize) << "the report is in the resized photo's pixels";
        }
        catch (const cv::Exception& e)
        {
            ADD_FAILURE() << name << " " << p.file << " resized by " << scale << ": " << e.err;
        }
    }
    if (!run.errors.empty())
        std::printf("%s resized by %g: %zu photos, median %.2f px, worst %.2f px, floor %.2f\n", name, scale,
                    run.errors.size(), median(run.errors), *std::max_element(run.errors.begin(), run.errors.end()),
                    run.floor);
    return run;
}

/* The same lenses in small photos: every photo at half size (INTER_AREA), the truth's camera matrix
scaled with it (TruthSet::scaled: pixel centres at integers, c' = (c + 0.5) / 2 - 0.5). A small image's score curve
is flatter than its lines, and its peak can lie far from where they are straightest (fisheye640's
11-00-57 at 320x320: peak 2.0, its lines 3.9); stage 3 then starts again from there
(detail::restartAfterRunaway) instead of saying "no lines found" on a photo of a chessboard. */
TEST(RealLenses, HalfSizePhotosHaveLines)
{
    for (const char* name : { "fisheye640", "gopro_hero3" })
    {
        const std::string dir = setFolder(name);
        if (dir.empty())
        {
            GTEST_SKIP() << "LD_TEST_DATA is not set or has no realgt/" << name << ": real-lens accuracy skipped";
        }
        const ScaledRun half = runScaled(dir, name, 0.5);
        ASSERT_FALSE(half.errors.empty());
        // the fisheye's worst photo within the 3 floors + 1 px, as at full size (the action
        // camera's 3D_L0499 and 3D_L0503 are not, at 5.3 and 6.7 px: doc/accuracy.md)
        if (std::string(name) == "fisheye640")
        {
            EXPECT_LE(*std::max_element(half.errors.begin(), half.errors.end()), 3 * half.floor + 1.0);
        }
    }
}

/* The same lenses in photos twice the size (cubic, the truth scaled with them): estimated at the
method's size (working_scale.cpp), they meet the median target in pixels of the larger
frame, which the estimate at full size did not (the action camera 3.62 px for a target of 2.90:
doc/accuracy.md). */
TEST(RealLenses, TwiceTheSizeMeetsTheMedianTarget)
{
    for (const char* name : { "gopro_hero3", "fisheye640" })
    {
        const std::string dir = setFolder(name);
        if (dir.empty())
        {
            GTEST_SKIP() << "LD_TEST_DATA is not set or has no realgt/" << name << ": real-lens accuracy skipped";
        }
        const ScaledRun big = runScaled(dir, name, 2.0);
        ASSERT_FALSE(big.errors.empty());
        EXPECT_LE(median(big.errors), std::max(2 * big.floor, big.floor + 0.5)) << name;
    }
}

TEST(RealLenses, VerdictAgainstTruth)
{
    // The target for the verdict, over every photo of the sets with visible distortion: no
    // more than 1 in 5 of the estimates within max(2 floor, floor + 1 px) flagged unreliable.
    int within = 0, flagged = 0;
    for (const char* name : { "gopro_hero3", "fisheye640" })
    {
        const std::string dir = setFolder(name);
        if (dir.empty())
            GTEST_SKIP() << "LD_TEST_DATA is not set: real-lens accuracy skipped";
        const SetRun& s = runSet(dir);
        const double bound = std::max(2 * s.floor, s.floor + 1.0);
        for (size_t i = 0; i < s.errors.size(); ++i)
            if (s.errors[i] <= bound)
            {
                ++within;
                flagged += !s.reliable[i];
            }
    }
    std::printf("good estimates flagged unreliable: %d of %d\n", flagged, within);
    ASSERT_GT(within, 10);
    EXPECT_LE(5 * flagged, within);
}

TEST(RealLenses, TruthFiguresAreTheReadmes)
{
    // The evaluator itself, on the truth alone: the floor and the no-correction figure of the
    // README's table for the two sets it states them for with a fisheye and a wide lens.
    LD_REALGT_SET(dir, "gopro_hero3");
    const TruthSet t = TruthSet::load(dir);
    EXPECT_NEAR(divisionFloor(t).error.rmsPx, 0.71, 0.05);
    EXPECT_NEAR(wholeImageError(t, ld::DivisionModel(0, ld::imageCenter(t.imageSize))).rmsPx, 35.5, 1.0);
}

TEST(RealLenses, AScaledTruthIsTheSameLensInLargerPixels)
{
    /* ld_eval_real --scale: the same camera in photos twice the size. Figures measured in pixels
    double (the no-correction error, a raw row's curvature); the floor is a fit over kappa, which
    does not depend on the size, so it doubles too; the lens's kappa is the same. */
    LD_REALGT_SET(dir, "gopro_hero3");
    const TruthSet t = TruthSet::load(dir), big = t.scaled(2.0);
    EXPECT_EQ(big.imageSize, Size(2000, 1500));
    EXPECT_NEAR(big.K(0, 2), 2 * t.K(0, 2) + 0.5, 1e-9);
    EXPECT_NEAR(big.K(1, 1), 2 * t.K(1, 1), 1e-9);
    const auto none = [](const TruthSet& s) {
        return wholeImageError(s, ld::DivisionModel(0, ld::imageCenter(s.imageSize))).rmsPx;
    };
    EXPECT_NEAR(none(big), 2 * none(t), 0.01 * none(t));
    const Floor f1 = divisionFloor(t), f2 = divisionFloor(big);
    EXPECT_NEAR(f2.error.rmsPx, 2 * f1.error.rmsPx, 0.03 * f1.error.rmsPx);
    const auto kappa = [](const Floor& f, Size s) { return f.model.k1 * std::pow(ld::maxRadius(s, f.model.center), 2); };
    EXPECT_NEAR(kappa(f2, big.imageSize), kappa(f1, t.imageSize), 0.005);
    const Photo& p = t.photos.front();
    const double rawRow = patternStraightness(p, ld::DivisionModel()).rawRms;
    ASSERT_GT(rawRow, 1.0);
    EXPECT_NEAR(patternStraightness(big.photos.front(), ld::DivisionModel()).rawRms, 2 * rawRow, 1e-6 * rawRow);
    // and the photos go with it
    const Mat photo = imread(dir + "/" + p.file, IMREAD_UNCHANGED);
    ASSERT_FALSE(photo.empty());
    EXPECT_EQ(big.scaledPhoto(photo).size(), big.imageSize);
    EXPECT_EQ(t.scaled(0.5).scaledPhoto(photo).size(), Size(500, 375));
    EXPECT_THROW(t.scaled(0), std::invalid_argument);
}

} // namespace

namespace {

/** A circular fisheye in the realgt format, rendered: 8 photos of a room with a chessboard through
an equidistant lens of 190 degrees (r = f theta, no division model), its image circle at 0.72 of
the half diagonal, cut by the frame's top and bottom; its best one-parameter division model has
its singular circle inside the frame (kappa = -2.08), so no p expresses it. Written once per run. */
//! A folder named after @p tag (and this process) in the temporary directory, removed when the
//! tests end.
std::string temporarySetFolder(const std::string& tag)
{
    static std::vector<std::filesystem::path> written;
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("ld_" + tag + "_" + std::to_string((long)getpid()));
    std::filesystem::create_directories(d);
    if (written.empty())
        std::atexit([] {
            std::error_code ec;
            for (const std::filesystem::path& w : written)
                std::filesystem::remove_all(w, ec);
        });
    written.push_back(d);
    return d.string();
}

//! Renders @p count photos of @p params into a temporarySetFolder.
std::string writeRenderedSet(const std::string& tag, const ld::FisheyeRoomParams& params, int count)
{
    const std::string d = temporarySetFolder(tag);
    ld::writeFisheyeRoomSet(d, params, count);
    return d;
}

const std::string& fisheyeRoomSet()
{
    static const std::string dir = writeRenderedSet("fisheye_room", ld::FisheyeRoomParams(), 8);
    return dir;
}

} // namespace

TEST(RealLenses, CircularFisheyeAgainstItsProjection)
{
    // The target: a median within 2 floors inside the valid circle (the coverage of 80
    // degrees), where the division model of the frame has no p. The estimate fits k2 and the
    // centre for a circular fisheye (estimation.cpp): one parameter measures 1.7 to 2.7 floors on
    // such renders, since no division model is this projection (doc/accuracy.md).
    const SetRun& s = runSet(fisheyeRoomSet());
    EXPECT_EQ(s.failures, 0);
    EXPECT_LT(divisionFloor(s.truth).model.k1 * std::pow(ld::maxRadius(s.truth.imageSize,
                                                                       ld::imageCenter(s.truth.imageSize)), 2),
              -1.0);
    for (double p : s.ps)
        EXPECT_TRUE(std::isnan(p));
    const double med = median(s.errors);
    std::printf("fisheye room: median %.2f px, floor %.2f (%.2fx), no correction %.2f\n", med, s.floor, med / s.floor,
                s.none);
    if (ld::haveCeresRefinement())
    {
        EXPECT_LE(med, 2 * s.floor);
    }
    else
    {   // without Ceres, one parameter: its bias on this projection (measured 2.04 floors here)
        EXPECT_LE(med, 3 * s.floor);
    }
    // Joint over the 8 photos: within 1.25 floors, the target for joint estimation.
    ld::JointEstimationReport jr;
    const double e = jointError(s, jr);
    std::printf("fisheye room joint: %.2f px (%.2fx floor)\n", e, e / s.floor);
    EXPECT_LE(e, 1.25 * s.floor);
    EXPECT_GT(jr.joint.imageCircleRadius, 0.0);
    EXPECT_LT(jr.joint.kappa, -1.0);
}

namespace {

/** A full-frame fisheye in the realgt format, rendered: 6 photos of the room through an
equidistant lens whose image circle (180 degrees across) lies beyond the frame (1.25 of the half
diagonal, so 144 degrees across the diagonal and no black surround). Written once per run. */
const std::string& fullFrameFisheyeSet()
{
    static const std::string dir = [] {
        ld::FisheyeRoomParams params;
        params.halfFovDeg = 90;
        params.circleFraction = 1.25;
        return writeRenderedSet("full_frame_fisheye", params, 6);
    }();
    return dir;
}

} // namespace

TEST(RealLenses, JointFullFrameFisheyeFitsTheSecondTerm)
{
    // One parameter cannot follow an equidistant projection to the corners (kappa about -0.57
    // here: kStrongBarrelKappa): the one-parameter joint estimate measured 2.28 floors on this
    // set, and the joint estimate with k2 and the centre 0.51.
    if (!ld::haveCeresRefinement())
        GTEST_SKIP() << "the second term needs Ceres, and this build of ld has none";
    const SetRun& s = runSet(fullFrameFisheyeSet());
    EXPECT_EQ(s.failures, 0);
    ld::JointEstimationReport jr;
    const double e = jointError(s, jr);
    std::printf("full-frame fisheye joint: %.2f px (%.2fx floor %.2f)\n", e, e / s.floor, s.floor);
    EXPECT_EQ(jr.joint.fittedModel, (int)ld::MODEL_K1K2_CENTER);
    EXPECT_LE(e, s.floor);
    EXPECT_TRUE(jr.joint.reliable);
    // The one-parameter model, asked for explicitly, is still the paper's.
    ld::EstimationParams k1;
    k1.model = ld::MODEL_K1_CENTER;
    ld::JointEstimationReport jrCentre;
    ld::estimateDivisionModelJoint(s.images, k1, &jrCentre);
    EXPECT_NE(jrCentre.joint.fittedModel, (int)ld::MODEL_K1K2_CENTER);
}

namespace {

/** The action camera's set seen through a pinhole lens of radial coefficients @p k1, @p k2 over 100
degrees across the diagonal (relens.hpp), written once per test program; "" without the set. */
std::string relensedSet(double k1, double k2)
{
    static std::map<std::pair<double, double>, std::string> sets;
    auto it = sets.find({ k1, k2 });
    if (it != sets.end())
        return it->second;
    const std::string source = setFolder("gopro_hero3");
    std::string dir;
    if (!source.empty())
    {
        const TruthSet truth = TruthSet::load(source);
        TargetLens lens;
        lens.k1 = k1;
        lens.k2 = k2;
        lens.diagonalFovDeg = 100;
        Relensing r = relens(truth, lens);
        dir = temporarySetFolder(format("relensed_%g_%g", k1, k2));
        for (Photo& p : r.truth.photos)
        {
            const Mat photo = imread(source + "/" + p.file, IMREAD_UNCHANGED);
            EXPECT_FALSE(photo.empty()) << p.file;
            p.file = std::filesystem::path(p.file).stem().string() + ".png";
            EXPECT_TRUE(imwrite(dir + "/" + p.file, relensPhoto(r, photo)));
        }
        writeTruth(r.truth, dir + "/gt.json", "test");
    }
    return sets[{ k1, k2 }] = dir;
}

} // namespace

TEST(RealLenses, ReLensingMapsThroughBothTruths)
{
    // The new set's corners and pixels, checked against OpenCV's own undistortion of the new
    // lens (cv::undistortPoints), not against relens's radial inversion.
    LD_REALGT_SET(source, "gopro_hero3");
    const TruthSet truth = TruthSet::load(source);
    TargetLens lens;
    lens.k1 = -0.1;
    lens.diagonalFovDeg = 100;
    const Relensing r = relens(truth, lens);
    EXPECT_NEAR(r.diagonalFovDeg, 100.0, 1e-6);
    EXPECT_EQ(r.truth.imageSize, truth.imageSize);
    EXPECT_EQ(r.truth.dist, (std::vector<double>{ -0.1, 0, 0, 0, 0 }));
    auto rays = [](const TruthSet& t, const std::vector<Point2d>& px) {
        std::vector<Point2d> out;
        for (const Point2d& u : t.undistort(px))
            out.emplace_back((u.x - t.K(0, 2)) / t.K(0, 0), (u.y - t.K(1, 2)) / t.K(1, 1));
        return out;
    };
    int photosWithCorners = 0;
    for (size_t i = 0; i < truth.photos.size(); ++i)
    {
        const Photo& a = truth.photos[i];
        const Photo& b = r.truth.photos[i];
        if (b.corners.empty())
            continue;
        ++photosWithCorners;
        ASSERT_EQ(a.corners.size(), b.corners.size());
        const std::vector<Point2d> ra = rays(truth, a.corners), rb = rays(r.truth, b.corners);
        for (size_t k = 0; k < ra.size(); ++k)
            EXPECT_LT(norm(ra[k] - rb[k]), 1e-6) << a.file << " corner " << k;
    }
    EXPECT_GT(photosWithCorners, 0);
    // Pixels of the new frame, through the new lens's undistortion and the source's projection,
    // land where the maps say.
    std::vector<Point2d> px;
    for (int y = 0; y < truth.imageSize.height; y += 37)
        for (int x = 0; x < truth.imageSize.width; x += 41)
            px.emplace_back(x, y);
    const std::vector<Point2d> src = truth.project(rays(r.truth, px));
    for (size_t k = 0; k < px.size(); ++k)
    {
        const Point2f m(r.mapX.at<float>((int)px[k].y, (int)px[k].x), r.mapY.at<float>((int)px[k].y, (int)px[k].x));
        EXPECT_LT(norm(Point2d(m) - src[k]), 1e-3) << "pixel " << px[k];
    }
    // A lens that folds inside the frame, and more field than the source shows, are refused.
    lens.k1 = -0.5;
    EXPECT_THROW(relens(truth, lens), std::invalid_argument);
    lens.k1 = 0;
    lens.diagonalFovDeg = 170;
    EXPECT_THROW(relens(truth, lens), std::invalid_argument);
}

TEST(RealLenses, ReLensedNullLensReadsAsNull)
{
    // The null control's target on a lens without distortion: |p| <= 0.05 on every photo
    // (measured: at most 0.028), and the joint estimate of 8 photos within 0.3 px of the truth.
    const std::string dir = relensedSet(0, 0);
    if (dir.empty())
        GTEST_SKIP() << "LD_TEST_DATA is not set: real-lens accuracy skipped";
    const SetRun& s = runSet(dir);
    EXPECT_EQ(s.failures, 0);
    for (size_t i = 0; i < s.ps.size(); ++i)
        EXPECT_LE(std::abs(s.ps[i]), 0.05) << s.truth.photos[s.photo[i]].file;
    const SetRun& eight = runSet(dir, 8);
    const ld::DivisionModel m = ld::estimateDivisionModelJoint(eight.images);
    EXPECT_LE(wholeImageError(eight.truth, m).rmsPx, 0.3);
}

TEST(RealLenses, ReLensedMildLensesJointReachTheFloor)
{
    /* Rectilinear lenses whose distortion is OpenCV's polynomial, which no one-parameter division
    model is: the joint estimate over 8 photos within 1.25 floors. With one parameter it measured
    1.54x (barrel, k1 = -0.1) and 1.11x (pincushion, k1 = 0.05); with k2 about the image centre,
    which the joint estimate fits and keeps for such lenses (kSecondTermPhotos), 0.23x and 0.66x. */
    for (double k1 : { -0.1, 0.05 })
    {
        const std::string dir = relensedSet(k1, 0);
        if (dir.empty())
            GTEST_SKIP() << "LD_TEST_DATA is not set: real-lens accuracy skipped";
        const SetRun& s = runSet(dir, 8);
        ld::JointEstimationReport jr;
        const double e = jointError(s, jr);
        std::printf("k1 = %g: joint over %zu photos %.2f px, floor %.2f (%.2fx), model %s\n", k1, s.images.size(), e,
                    s.floor, e / s.floor, ld::distortionModelName(jr.joint.fittedModel).c_str());
        if (!ld::haveCeresRefinement())
            continue; // the second term needs Ceres: the one-parameter figures above are the paper's
        EXPECT_LE(e, 1.25 * s.floor) << "k1 = " << k1;
        EXPECT_EQ(jr.joint.fittedModel, (int)ld::MODEL_K1K2) << "k1 = " << k1;
    }
}

TEST(RealLenses, AMildLensKeepsTheSecondTermItsLinesWantWhereverItsCornersAre)
{
    /* A lens that is not strong barrel, whose one-parameter model should fit it to the edge points'
    noise, while the lines held out of the fit are straighter with the second term beyond chance:
    the term is kept even where the photo does not determine its corners, and the verdict flags
    it. Against the truth, over the mild barrel and the pincushion (floors 0.22 and 0.18 px): those
    photos' mean error is below the one-parameter model's on the same photos (measured: 3 of each
    set, 1.50 against 1.90 px), and before, the one-parameter model was claimed reliable there. */
    if (!ld::haveCeresRefinement())
        GTEST_SKIP() << "this build of ld has no Ceres: the second term needs it";
    double withTerm = 0, oneParameter = 0;
    int kept = 0;
    for (double k1 : { -0.05, 0.05 })
    {
        const std::string dir = relensedSet(k1, 0);
        if (dir.empty())
            GTEST_SKIP() << "LD_TEST_DATA is not set: real-lens accuracy skipped";
        const SetRun& s = runSet(dir);
        for (size_t i = 0; i < s.errors.size(); ++i)
        {
            // the term kept where its corners are not determined: beyond the verdict's 1 px corner bound
            if (s.fittedModel[i] != (int)ld::MODEL_K1K2 || !(s.cornerStd[i] > 1.0))
                continue;
            const std::string file = s.truth.photos[s.photo[i]].file;
            ++kept;
            EXPECT_FALSE(s.reliable[i]) << file << ", k1 = " << k1;
            ld::EstimationParams one;
            one.extendStrongLenses = false;
            const ld::DivisionModel m = ld::estimateDivisionModel(s.images[i], one);
            withTerm += s.errors[i];
            oneParameter += wholeImageError(s.truth, m).rmsPx;
        }
    }
    std::printf("%d photos keep an undetermined second term: mean error %.2f px, with one parameter %.2f px\n", kept,
                kept ? withTerm / kept : 0.0, kept ? oneParameter / kept : 0.0);
    ASSERT_GE(kept, 2);
    EXPECT_LT(withTerm, oneParameter);
}

TEST(RealLenses, ReLensedMildBarrelMeetsTheTargetsPhotoByPhoto)
{
    /* One photo at a time, the targets for a set with visible distortion: median within
    max(2 floors, floor + 0.5 px), worst within 3 floors + 1 px. The barrel k1 = -0.1 lens (floor
    0.98 px) is the car camera's case: each photo's lines want the p of the radii they lie at, 0.11
    to 0.23 around the whole lens's 0.16, and with one parameter the median was 2.47 px (worst
    4.18). With k2 about the image centre where a photo's held-out lines want it significantly
    (kSinglePhotoSecondTermZ): 1.22 px (worst 3.12). */
    const std::string dir = relensedSet(-0.1, 0);
    if (dir.empty())
        GTEST_SKIP() << "LD_TEST_DATA is not set: real-lens accuracy skipped";
    if (!ld::haveCeresRefinement())
        GTEST_SKIP() << "this build of ld has no Ceres: the second term needs it";
    expectDistortedSet(runSet(dir), true, false);
}
