// ld_eval_real: the accuracy benchmark on real lenses with a calibrated truth.
//
// Reads sets in the shared/data/realgt format (gt.json + photos), estimates each photo's model
// with ld (or one joint model per set) and prints the figures of the set's README: whole-image
// error, the floor (best one-parameter division model), no correction, pattern straightness.
// doc/accuracy.md holds its figures and the command that made them.
#include "calibrate_set.hpp"
#include "realgt_eval.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/ld.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef LD_VERSION
#define LD_VERSION "0.1.0"
#endif

namespace {

using namespace cv;
using namespace ld_realgt;

const char* kUsage =
    "usage: ld_eval_real DIR [DIR...] [--limit N | --sample N [--seed S]] [--joint]\n"
    "                    [--model k1|k1-center|k1k2-center|k1k2] [--one-parameter] [--scale S]\n"
    "                    [--truth-spread] [--within-corners]\n"
    "\n"
    "Each DIR is a set in the shared/data/realgt format: gt.json (a calibrated OpenCV camera model\n"
    "and the photos' chessboard corners) beside the photos. For each photo that gt.json marks as\n"
    "used, ld estimates the division model with its default parameters and the figures of the\n"
    "set's README are printed: whole-image error (px), pattern straightness before and after\n"
    "(RMS px), and per set the median and worst error, the floor (best one-parameter division\n"
    "model about the image centre) and the error with no correction. Two columns tell an estimate's\n"
    "error from the truth's and the board's: 'truth', the pattern's straightness after the truth's\n"
    "own correction (above 'raw': the truth is not exact in that photo), and 'board_p', the p that\n"
    "makes the photo's own pattern straightest (what the chessboard alone says where it lies).\n"
    "\n"
    "  --limit N   the first N used photos of each set (default: all)\n"
    "  --sample N  N of each set's used photos drawn at random without replacement, kept in the\n"
    "              set's order (all of them where it has no more); the same N photos for the\n"
    "              same --seed (default 1) on every machine\n"
    "  --seed S    the draw of --sample (a non-negative integer)\n"
    "  --joint     also one joint estimate (estimateDivisionModelJoint) over those photos\n"
    "  --model M   the model to fit (default k1, the paper's)\n"
    "  --one-parameter  with --model k1, no second term for any lens (ld_correct's --one-parameter)\n"
    "  --scale S   the same lens in photos resized by S (INTER_AREA to shrink, INTER_CUBIC to grow),\n"
    "              the truth's camera matrix and corners scaled with them; errors in the new pixels\n"
    "  --truth-spread  also how far each set's truth is determined by its own views: gt.json's\n"
    "              camera model calibrated again from its corners (OpenCV), once with every used\n"
    "              view and once without each; the leave-one-out differences (figure 1 between two\n"
    "              truths, within the corners' reach) and their jackknife standard error, in px:\n"
    "              an estimate's error below about twice that cannot be told from the truth's\n"
    "              own uncertainty\n"
    "  --within-corners  score only the grid points within the used corners' reach from the\n"
    "              principal point, where gt.json states a wider coverage (a calibrated truth is\n"
    "              extrapolated beyond its corners; a rendered or re-lensed one is not)\n"
    "\n"
    "Exit codes: 0 done, 1 a set could not be read, 2 bad command line.\n";

struct Options
{
    std::vector<std::string> dirs;
    int limit = 0;
    int sample = 0;           //!< --sample N: N used photos at random
    unsigned long seed = 1;   //!< --seed: which N
    bool seedGiven = false;
    bool joint = false;
    int model = ld::MODEL_K1;
    bool oneParameter = false;
    double scale = 1.0;
    bool truthSpread = false;
    bool withinCorners = false;
};

bool parse(int argc, char** argv, Options& o)
{
    for (int i = 1; i < argc; ++i)
    {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc)
                throw std::invalid_argument(a + " needs a value");
            return argv[++i];
        };
        if (a == "-h" || a == "--help")
        {
            std::fputs(kUsage, stdout);
            std::exit(0);
        }
        else if (a == "--version")
        {
            std::printf("ld_eval_real %s (ld, IPOL 2014 one-parameter division model)\n", LD_VERSION);
            std::exit(0);
        }
        else if (a == "--limit")
        {
            const std::string v = value();
            char* end = nullptr;
            const long n = std::strtol(v.c_str(), &end, 10);
            if (*end || n < 1)
                throw std::invalid_argument("--limit must be a positive integer, got '" + v + "'");
            o.limit = (int)std::min<long>(n, 1 << 30); // any count past the photos is all of them
        }
        else if (a == "--sample")
        {
            const std::string v = value();
            char* end = nullptr;
            const long n = std::strtol(v.c_str(), &end, 10);
            if (v.empty() || *end || n < 1)
                throw std::invalid_argument("--sample must be a positive integer, got '" + v + "'");
            o.sample = (int)std::min<long>(n, 1 << 30);
        }
        else if (a == "--seed")
        {
            const std::string v = value();
            char* end = nullptr;
            const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
            if (v.empty() || *end || v[0] == '-' || n > 0xffffffffULL)
                throw std::invalid_argument("--seed must be an integer in [0, 4294967295], got '" + v + "'");
            o.seed = (unsigned long)n;
            o.seedGiven = true;
        }
        else if (a == "--joint")
            o.joint = true;
        else if (a == "--scale")
        {
            const std::string v = value();
            char* end = nullptr;
            const double s = std::strtod(v.c_str(), &end);
            if (v.empty() || *end || !(s > 0) || !std::isfinite(s) || s > 8)
                throw std::invalid_argument("--scale must be a number in (0, 8], got '" + v + "'");
            o.scale = s;
        }
        else if (a == "--one-parameter")
            o.oneParameter = true;
        else if (a == "--truth-spread")
            o.truthSpread = true;
        else if (a == "--within-corners")
            o.withinCorners = true;
        else if (a == "--model")
        {
            const std::string v = value();
            if (v == "k1")
                o.model = ld::MODEL_K1;
            else if (v == "k1-center")
                o.model = ld::MODEL_K1_CENTER;
            else if (v == "k1k2-center")
                o.model = ld::MODEL_K1K2_CENTER;
            else if (v == "k1k2")
                o.model = ld::MODEL_K1K2;
            else
                throw std::invalid_argument("--model must be k1, k1-center, k1k2-center or k1k2, got '" + v + "'");
        }
        else if (!a.empty() && a[0] == '-')
            throw std::invalid_argument("unknown option " + a);
        else
            o.dirs.push_back(a);
    }
    if (o.dirs.empty())
        throw std::invalid_argument("no set given");
    if (o.limit && o.sample)
        throw std::invalid_argument("--limit and --sample choose the photos two ways: give one");
    if (o.seedGiven && !o.sample)
        throw std::invalid_argument("--seed draws the photos of --sample: give --sample N too");
    return true;
}

double kappaOf(const ld::DivisionModel& m, Size size)
{
    const double R = ld::maxRadius(size, m.center);
    return m.k1 * R * R;
}

int evaluateSet(const std::string& dir, const Options& o)
{
    TruthSet truth;
    try
    {
        truth = TruthSet::load(dir);
        if (o.scale != 1.0)
            truth = truth.scaled(o.scale);
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "ld_eval_real: %s\n", e.what());
        return 1;
    }
    // A calibrated truth is extrapolated beyond its corners (README): say where gt.json's stated
    // coverage goes further, and with --within-corners keep the figures inside them.
    const double stated = truth.coverageFraction, reach = cornerReachFraction(truth);
    const bool beyondCorners = reach > 0 && reach < stated - 0.01;
    if (o.withinCorners && beyondCorners)
        truth.coverageFraction = reach;
    const Floor floor = divisionFloor(truth);
    const ModelError none = wholeImageError(truth, ld::DivisionModel(0.0, ld::imageCenter(truth.imageSize)));
    std::printf("\n== %s (%dx%d): floor %.2f px (kappa %.3f, p %.3f), no correction %.2f px\n", truth.name.c_str(),
                truth.imageSize.width, truth.imageSize.height, floor.error.rmsPx, kappaOf(floor.model, truth.imageSize),
                floor.model.pForImage(truth.imageSize), none.rmsPx);
    if (beyondCorners)
        std::printf("note: gt.json's coverage_radius_fraction %.3f reaches beyond its used corners (%.3f of the farthest "
                    "corner)%s\n",
                    stated, reach, o.withinCorners ? ": the figures keep the points within the corners' reach" : "");
    if (o.truthSpread)
    {
        try
        {
            const TruthSpread s = truthSpread(truth);
            std::printf("truth %s: %s calibrated again from its corners, %.3f px from gt.json's; without one view of %d: "
                        "median %.3f px, worst %.3f px (%s); jackknife %.3f px\n",
                        truth.name.c_str(), s.model.c_str(), s.recalibrated, s.views, s.medianPx, s.worstPx,
                        s.worstView.c_str(), s.jackknifePx);
        }
        catch (const std::runtime_error& e)
        {
            std::printf("truth %s: its spread cannot be measured (%s)\n", truth.name.c_str(), e.what());
        }
    }
    std::printf("%-28s %5s %6s %7s %5s %6s %5s %15s %5s %7s %6s %6s %5s %5s %5s %s\n", "photo", "p0", "p", "kappa",
                "lines", "error", "valid", "straight raw>ld", "truth", "board_p", "p_std", "corner", "agree", "reach",
                "peak", "reliable");
    ld::EstimationParams params;
    params.model = o.model;
    params.extendStrongLenses = !o.oneParameter;
    std::vector<double> errors;
    std::vector<bool> flagged;
    std::vector<Mat> images;
    int failures = 0, scored = 0;
    int usedCount = 0;
    for (const Photo& photo : truth.photos)
        usedCount += photo.used;
    const std::vector<bool> drawn = drawPhotos(usedCount, o.sample ? o.sample : usedCount, o.seed);
    if (o.sample)
        std::printf("sample: %d of the %d used photos (seed %lu)\n", std::min(o.sample, usedCount), usedCount, o.seed);
    int usedIndex = -1;
    for (const Photo& photo : truth.photos)
    {
        if (!photo.used)
            continue;
        if (!drawn[++usedIndex])
            continue;
        if (o.limit && scored >= o.limit)
            break;
        ++scored;
        const Mat raw = imread(truth.folder + "/" + photo.file, IMREAD_UNCHANGED);
        if (raw.empty())
        {
            std::fprintf(stderr, "ld_eval_real: %s/%s cannot be read\n", truth.folder.c_str(), photo.file.c_str());
            return 1;
        }
        const Mat img = truth.scaledPhoto(raw);
        images.push_back(img);
        ld::EstimationReport report;
        try
        {
            const ld::DivisionModel model = ld::estimateDivisionModel(img, params, &report);
            const ModelError e = wholeImageError(truth, model);
            const Straightness s = patternStraightness(photo, model);
            const double truthStraight = patternStraightness(photo, truth).correctedRms;
            const double boardKappa = patternKappa(photo, img.size());
            errors.push_back(e.rmsPx);
            flagged.push_back(!report.reliable);
            std::string notes = report.reliable ? "yes" : "no:";
            if (!report.reliable)
                for (const String& w : report.warnings)
                    if (w.rfind("unreliable: ", 0) == 0)
                        notes += " " + w.substr(12, 20) + "...;";
            // a photo without corners in gt.json has no pattern figures: '-', not a straightness of 0
            const std::string board = photo.corners.empty()
                                          ? format("%6s > %6s %5s %7s", "-", "-", "-", "-")
                                          : format("%6.2f > %6.2f %5.2f %7.3f", s.rawRms, s.correctedRms, truthStraight,
                                                   -boardKappa / (1 + boardKappa));
            std::printf("%-28s %5.2f %6.3f %7.3f %5d %6.2f %4.0f%% %s %6.3f %6.2f %5.1f %5.2f %5.2f %s\n",
                        photo.file.substr(0, 28).c_str(), report.p0, report.p, kappaOf(model, img.size()),
                        report.numLines, e.rmsPx, 100 * e.validFraction, board.c_str(), report.pStd,
                        report.cornerStd, report.evidence.lineAgreement, report.evidence.reach,
                        report.evidence.peakProminence, notes.c_str());
        }
        catch (const cv::Exception& ex)
        {
            ++failures;
            std::printf("%-40s failed: %s\n", photo.file.c_str(), ex.err.c_str());
        }
    }
    double worst = 0;
    for (double e : errors)
        worst = std::max(worst, e);
    std::printf("set %s: %d photos, median %.2f px, worst %.2f px, floor %.2f, no correction %.2f, %d failed\n",
                truth.name.c_str(), scored, median(errors), worst, floor.error.rmsPx, none.rmsPx, failures);
    // The verdict against the truth (doc/confidence.md): every estimate beyond the bound should be
    // flagged unreliable, and few within it.
    const double bound = std::max(2 * floor.error.rmsPx, floor.error.rmsPx + 1.0);
    int beyond = 0, beyondFlagged = 0, within = 0, withinFlagged = 0;
    for (size_t i = 0; i < errors.size(); ++i)
        if (errors[i] > bound)
        {
            ++beyond;
            beyondFlagged += flagged[i];
        }
        else
        {
            ++within;
            withinFlagged += flagged[i];
        }
    std::printf("verdict %s: error beyond max(2 floor, floor + 1 px) = %.2f px on %d photos, %d of them flagged "
                "unreliable; within it on %d, %d flagged\n",
                truth.name.c_str(), bound, beyond, beyondFlagged, within, withinFlagged);
    if (o.joint && !images.empty())
    {
        ld::JointEstimationReport jr;
        try
        {
            const ld::DivisionModel model = ld::estimateDivisionModelJoint(images, params, &jr);
            const ModelError e = wholeImageError(truth, model);
            std::printf("joint %s over %d photos: p0 %.2f, p %.4f (std %.4f, corner %.2f px), kappa %.4f, %d lines, "
                        "error %.2f px (%.2fx floor), %s\n",
                        truth.name.c_str(), (int)images.size(), jr.joint.p0, jr.joint.p, jr.joint.pStd,
                        jr.joint.cornerStd, kappaOf(model, truth.imageSize), jr.joint.numLines, e.rmsPx,
                        e.rmsPx / floor.error.rmsPx, jr.joint.reliable ? "reliable" : "unreliable");
        }
        catch (const cv::Exception& ex)
        {
            std::printf("joint %s over %d photos failed: %s\n", truth.name.c_str(), (int)images.size(),
                        ex.err.c_str());
        }
    }
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    Options o;
    try
    {
        parse(argc, argv, o);
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "ld_eval_real: %s\n%s", e.what(), kUsage);
        return 2;
    }
    int rc = 0;
    for (const std::string& d : o.dirs)
        rc = std::max(rc, evaluateSet(d, o));
    return rc;
}
