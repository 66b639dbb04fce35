// Stage 3 of the estimate (§4), as one pipeline for one image and for several: see
// refinement_pipeline.hpp.
#include "refinement_pipeline.hpp"
#include "improved_hough.hpp"
#include "ceres_refinement_detail.hpp"
#include "straightness.hpp"

#include <optional>

namespace cv {
namespace ld {
namespace detail {

namespace {
//! A refined p farther than this from the Hough's p0 (or 3 grid steps if more), relative to the
//! corrected frame (see runawayShift), means the lines were not lines.
const double kMaxRefineShift = 0.5;
} // namespace

void checkRefinementStart(double p0, double rMax, const EstimationParams& params)
{
    params.validate();
    if (!std::isfinite(p0) || p0 <= -0.5)
        CV_Error_(Error::StsOutOfRange, ("p0 must be finite and > -0.5, got %g", p0));
    if (!std::isfinite(rMax) || rMax <= 0)
        CV_Error_(Error::StsOutOfRange, ("rMax must be finite and positive, got %g", rMax));
}

double runawayShift(double p0, const EstimationParams& params)
{
    return std::max(kMaxRefineShift, 3.0 * params.pStep) * (1.0 + std::max(0.0, p0));
}

std::vector<double> flatCurveStarts(const std::vector<double>& grid, const std::vector<double>& scores,
                                    const std::vector<double>& coarse, double p0, const EstimationParams& params)
{
    /* Why other starts: the maximum of a curve flat within kMinProminence is noise (the issue's
    night photo; the action camera's 3D_L0503, whose chessboard's short rows score the same at
    every p while the few long edges that do bend are outvoted), and the refinement only moves p
    locally (its runaway rule). So a few of the curve's other peaks are tried too, and the lines
    decide (mostConsistentRun), not the votes. */
    std::vector<double> starts;
    if (peakProminence(scores, coarse) >= kMinProminence)
        return starts;
    std::vector<int> maxima;
    const int n = (int)std::min(grid.size(), scores.size());
    for (int i = 0; i < n; ++i)
    {
        if (!std::isfinite(scores[i]))
            continue;
        int l = i - 1, r = i + 1;
        while (l >= 0 && !std::isfinite(scores[l]))
            --l;
        while (r < n && !std::isfinite(scores[r]))
            ++r;
        if ((l < 0 || scores[i] >= scores[l]) && (r >= n || scores[i] > scores[r]))
            maxima.push_back(i);
    }
    std::stable_sort(maxima.begin(), maxima.end(), [&](int a, int b) { return scores[a] > scores[b]; });
    // 3 steps apart: the refinement from a start reaches the lines' p within about a step of it
    // (the grid puts the best p within half a step of p0 when the peak is the lines'), so starts
    // closer than that end at the same p.
    const double minSeparation = 3.0 * params.pStep + 1e-9;
    std::vector<double> taken{ p0 };
    for (int i : maxima)
    {
        bool separate = true;
        for (double t : taken)
            separate = separate && std::abs(grid[i] - t) > minSeparation;
        if (!separate)
            continue;
        starts.push_back(grid[i]);
        taken.push_back(grid[i]);
        if ((int)starts.size() >= kMaxAlternativeStarts)
            break;
    }
    return starts;
}

size_t runFromFlatCurveStarts(std::vector<Stage3Outcome>& runs, std::vector<double>& ran,
                              const std::vector<double>& others,
                              const std::function<Stage3Outcome(double)>& runFrom)
{
    for (double start : others)
    {
        try
        {
            runs.push_back(runFrom(start));
            ran.push_back(start);
        }
        catch (const cv::Exception& e)
        {   // this start's lines are not lines: the others stand
            if (e.code != Error::StsObjectNotFound)
                throw;
        }
    }
    return mostConsistentRun(runs, ran);
}

size_t mostConsistentRun(std::vector<Stage3Outcome>& runs, const std::vector<double>& starts)
{
    /* The lines a start associates are those straight at its p; at a wrong p a long edge that
    bends is cut into pieces within max_d of some line, which one p cannot all straighten, so
    each piece wants its own p and they scatter far beyond their noise. The Birge ratio (each
    line's own p against the model's, in units of the line's own noise, reduced over the lines) is
    that scatter, independent of how many lines a start found. Measured on the real sets' three
    flat curves (doc/accuracy.md): 3D_L0503 8.1 at the peak p0 = 0.8, 3.2 from 1.5 (the truth's
    1.49); a null control's 0.33 at 7.2 against 5.4 at p = -0.02. */
    size_t best = 0;
    for (size_t i = 1; i < runs.size(); ++i)
        if (runs[i].lineP.size() >= (size_t)kMinLinesToCompare &&
            runs[i].agreement < runs[best].agreement)
            best = i;
    if (runs.size() > 1)
    {
        String tried;
        for (size_t i = 0; i < runs.size(); ++i)
            tried += format("%s%.2f -> %.3f (%.1f)", i ? ", " : "", starts[i], runs[i].chosen.p, runs[i].agreement);
        runs[best].warnings.push_back(format(
            "the Hough score curve is flat, so its highest value p = %.2f is no better a start than its other peaks: "
            "stage 3 started from %zu of them and kept the one whose lines agree best with one distortion (start -> "
            "p (the lines' scatter in units of their noise)): %s; p0 is that start",
            starts[0], runs.size(), tried.c_str()));
    }
    return best;
}

void throwNoLinesFound(const char* why)
{
    CV_Error_(Error::StsObjectNotFound, ("no lines found: %s", why));
}

namespace {

//! A refined p this close to the fold -0.5, or kBeyondSearchedP above the searched range, means the
//! lines were not lines (edges that no admissible model straightens: a circle, a fisheye frame's border).
const double kFoldMargin = 0.01;
//! A line whose residual is this many times the median one is inconsistent (dropInconsistentLines).
const double kOutlierFactor = 4.0;
//! Residual (px^2) below which no line is rejected: 0.14 px RMS, straight for any purpose.
const double kStraightEnough = 0.02;
/** The extended models' fits use every kFitPointStep-th point of each line. The points of an edge
are about 1 px apart, but their positions' noise is correlated over the smoothing's width (2 sigma
= 4 px at the default sigma, the `correlation` of the uncertainty below), so every second point
carries nearly all of the information, at half the cost of the solves. E and the uncertainty are
then computed over every point. */
const int kFitPointStep = 2;
/** The robust step, which only has to tell the lines that agree on a model from those that do not
(its model is the start of the E fit), takes every fourth point: 4 px apart, about the noise's
correlation length. Measured: the same estimates on every real set and render as every second
point (doc/accuracy.md); every eighth moved the action camera's 0495 back to its one-parameter
error. */
const int kRobustPointStep = 4;

/** Wilcoxon's signed-rank statistic of @p d (zeros left out) as a standard normal deviate: positive
when the positive values outrank the negative ones. Mean ranks for ties. */
double signedRankZ(const std::vector<double>& d)
{
    std::vector<double> v;
    for (double x : d)
        if (x != 0 && std::isfinite(x))
            v.push_back(x);
    const size_t n = v.size();
    if (n == 0)
        return 0.0;
    std::vector<size_t> order(n);
    for (size_t i = 0; i < n; ++i)
        order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return std::abs(v[a]) < std::abs(v[b]); });
    double wPlus = 0;
    for (size_t i = 0; i < n;)
    {
        size_t j = i;
        while (j + 1 < n && std::abs(v[order[j + 1]]) == std::abs(v[order[i]]))
            ++j;
        const double rank = 0.5 * (double)(i + j) + 1.0;
        for (size_t k = i; k <= j; ++k)
            if (v[order[k]] > 0)
                wPlus += rank;
        i = j + 1;
    }
    const double N = (double)n;
    const double mean = N * (N + 1) / 4, var = N * (N + 1) * (2 * N + 1) / 24;
    return (wPlus - mean) / std::sqrt(var);
}
/** A free centre farther than this fraction of r_max from the image centre is not accepted. The
optical axis of a camera's lens meets its sensor within a few percent of the frame of the centre
(calibrations of phones, action and machine-vision cameras: under 5 %); a fitted centre far beyond
that is one the lines do not pin down (lines through the centre say nothing about it, lines on one
side let it slide), and the model it comes with folds or tilts the corrected frame. */
const double kMaxCentreShift = 0.2;
std::vector<DetectedLine> pooled(const std::vector<ImageLines>& images)
{
    std::vector<DetectedLine> all;
    for (const ImageLines& im : images)
        all.insert(all.end(), im.lines.begin(), im.lines.end());
    return all;
}

size_t lineCount(const std::vector<ImageLines>& images)
{
    size_t n = 0;
    for (const ImageLines& im : images)
        n += im.lines.size();
    return n;
}

/** Drops the lines whose points are far less straight than the others' at @p model: two distinct
edges that happen to lie within max_d of one Hough line, or a curved edge, would otherwise pull p
with their large residuals (least squares has no defence against them). A line goes when its mean
squared residual exceeds kOutlierFactor times the median over the lines of every image (a line is
judged against every line of the camera) and kStraightEnough. */
void dropInconsistentLines(std::vector<ImageLines>& images, const DivisionModel& model)
{
    std::vector<double> all;
    std::vector<std::vector<double>> residual(images.size());
    for (size_t i = 0; i < images.size(); ++i)
        for (const DetectedLine& l : images[i].lines)
        {
            residual[i].push_back(lineStraightnessError(l, model));
            all.push_back(residual[i].back());
        }
    if (all.size() < 3)
        return;
    std::nth_element(all.begin(), all.begin() + all.size() / 2, all.end());
    const double limit = std::max(kOutlierFactor * all[all.size() / 2], kStraightEnough);
    for (size_t i = 0; i < images.size(); ++i)
    {
        std::vector<DetectedLine> kept;
        for (size_t j = 0; j < images[i].lines.size(); ++j)
            if (residual[i][j] <= limit)
                kept.push_back(std::move(images[i].lines[j]));
        images[i].lines = std::move(kept);
    }
}

/** Merges the lines that are one line at @p model. A long distorted line is voted as several
pieces at a wrong p (each piece is straight enough over its own length), and once the model
straightens it their refitted lines coincide and the points split between them at random. Two
lines are one when their orientations differ by at most max_angle and the points of each lie,
on average, within max_d of the other's line: the association's own tolerances. */
void mergeCollinear(std::vector<DetectedLine>& lines, const DivisionModel& model, const EstimationParams& params)
{
    const double maxAngle = params.maxAngle * CV_PI / 180.0;
    // Each line's points corrected once (the model does not change here), not once per pair of
    // lines: on building.png a pass went from 0.6 to 0.3 ms, in every round; inlined, with the
    // storage reserved, to 0.05-0.08 ms.
    std::vector<std::vector<Point2d>> corrected(lines.size());
    for (size_t j = 0; j < lines.size(); ++j)
    {
        corrected[j].reserve(lines[j].points.size());
        for (const Point2f& p : lines[j].points)
            corrected[j].push_back(undistortInline(model, p));
    }
    auto meanDistance = [&](size_t from, const HoughLine& to) {
        const double c = std::cos(to.angle), s = std::sin(to.angle);
        double sum = 0;
        for (const Point2d& q : corrected[from])
            sum += std::abs(c * q.x + s * q.y + to.distance);
        return corrected[from].empty() ? 0.0 : sum / corrected[from].size();
    };
    for (bool merged = true; merged;)
    {
        merged = false;
        for (size_t a = 0; a < lines.size() && !merged; ++a)
            for (size_t b = a + 1; b < lines.size() && !merged; ++b)
            {
                double da = std::abs(lines[a].line.angle - lines[b].line.angle);
                da = std::min(da, CV_PI - da);
                if (da > maxAngle || meanDistance(b, lines[a].line) > params.maxDistance ||
                    meanDistance(a, lines[b].line) > params.maxDistance)
                    continue;
                DetectedLine& keep = lines[a];
                keep.points.insert(keep.points.end(), lines[b].points.begin(), lines[b].points.end());
                corrected[a].insert(corrected[a].end(), corrected[b].begin(), corrected[b].end());
                const double votes = keep.line.votes + lines[b].line.votes;
                keep.line = fitCorrectedLine(keep.points, model);
                keep.line.votes = votes;
                lines.erase(lines.begin() + (long)b);
                corrected.erase(corrected.begin() + (long)b);
                merged = true;
            }
    }
}

//! The lines of @p lines refitted to their points at @p model, with their Hough votes: where the
//! next round's association looks for points.
std::vector<HoughLine> refittedLines(const std::vector<DetectedLine>& lines, const DivisionModel& model)
{
    std::vector<HoughLine> refitted;
    refitted.reserve(lines.size());
    for (const DetectedLine& l : lines)
    {
        HoughLine h = fitCorrectedLine(l.points, model);
        h.votes = l.line.votes;
        refitted.push_back(h);
    }
    return refitted;
}

//! Every image's points re-associated with the refitted lines at @p model, the lines that are one
//! line merged, and the inconsistent ones dropped.
std::vector<ImageLines> reassociate(const std::vector<ImageLines>& images, const DivisionModel& model,
                                    const EstimationParams& params)
{
    std::vector<ImageLines> again(images.size());
    for (size_t i = 0; i < images.size(); ++i)
    {
        again[i].edges = images[i].edges;
        if (images[i].lines.empty())
            continue;
        again[i].lines = associate(*images[i].edges, model, refittedLines(images[i].lines, model), params);
        mergeCollinear(again[i].lines, model, params);
    }
    dropInconsistentLines(again, model);
    return again;
}

//! Every @p step-th point of each line (a line of fewer than 2 such points keeps its own).
std::vector<DetectedLine> thinnedForFit(std::vector<DetectedLine> lines, int step = kFitPointStep)
{
    for (DetectedLine& l : lines)
    {
        if (l.points.size() < 2 * (size_t)step)
            continue;
        size_t kept = 0;
        for (size_t i = 0; i < l.points.size(); i += step)
            l.points[kept++] = l.points[i];
        l.points.resize(kept);
    }
    return lines;
}

//! Scale of the robust pre-solve (px^2 per point): twice the median line's mean squared distance
//! at @p model, so that the typical line counts in full, with a floor for near-perfect lines.
double robustScale(const std::vector<DetectedLine>& lines, const DivisionModel& model)
{
    std::vector<double> e;
    e.reserve(lines.size());
    for (const DetectedLine& l : lines)
        e.push_back(lineStraightnessError(l, model));
    if (e.empty())
        return 1e-3;
    std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
    return std::max(2.0 * e[e.size() / 2], 1e-3);
}

double median(std::vector<double> v)
{
    if (v.empty())
        return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

/** What each line alone says about the distortion, in kappa = k1 r_max^2 (finite for every
lens, unlike p, which grows without bound as kappa approaches -1).

S_j(kappa) is line j's sum of squared distances to its own best line. Its minimum kappa_j is the
distortion that straightens that line alone; its curvature gives kappa_j's standard deviation
s_j = sqrt(2 L sigma^2 / S_j''): the Gauss-Newton variance of one unknown, with sigma^2 the noise
variance of a point about its line and L the number of consecutive edge points one error spans
(stage 1's Gaussian of standard deviation sigma_canny smooths the image over about 2 sigma_canny
pixels, one edge point a pixel, so n points carry about n / L independent errors). A line too
short or too near the centre to constrain kappa has S_j'' near 0 and a huge s_j: it weighs nothing
in the tests below, as it should. */
struct LineEvidence
{
    double kappa = std::numeric_limits<double>::quiet_NaN();
    double sd = std::numeric_limits<double>::infinity();
};

struct PointsAboutCentre
{
    Point2d centre;
    double R;
    double k2 = 0; //!< held fixed (an extended model's)
    double S(const DetectedLine& l, double kappa) const
    {
        return lineStraightnessError(l, DivisionModel(kappa / (R * R), centre, k2)) * (double)l.points.size();
    }
};

/** Each line's own kappa and standard deviation, and the noise variance sigma^2 they use: the
median over the lines of S_j(kappa_j) / (n_j - 2) (a line's residual at its own best model, per
degree of freedom: robust to the few lines that are not lines). */
std::vector<LineEvidence> lineEvidence(const std::vector<DetectedLine>& lines, const PointsAboutCentre& at,
                                       double kappaNow, double correlation, double& sigma2)
{
    /* S_j is close to a parabola in kappa about the consensus (the corrected points move smoothly
    with kappa), so one Newton step from kappaNow gives each line's own minimum and curvature from
    three evaluations: kappa_j = kappa - S'/S'', S_j(kappa_j) = S - S'^2 / (2 S''). (A golden-
    section search per line gave the same figures to 3 digits at ten times the cost.) */
    std::vector<LineEvidence> ev(lines.size());
    std::vector<double> noise;
    const double h = 1e-3;
    // The lines' three values of S side by side, the rest in line order as before.
    std::vector<Vec3d> values(lines.size());
    parallel_for_(Range(0, (int)lines.size()), [&](const Range& r) {
        for (int j = r.start; j < r.end; ++j)
            if (lines[j].points.size() >= 5)
                values[j] = Vec3d(at.S(lines[j], kappaNow), at.S(lines[j], kappaNow + h), at.S(lines[j], kappaNow - h));
    });
    for (size_t j = 0; j < lines.size(); ++j)
    {
        const DetectedLine& l = lines[j];
        if (l.points.size() < 5)
            continue;
        const double f0 = values[j][0], fp = values[j][1], fm = values[j][2];
        const double d1 = (fp - fm) / (2 * h), d2 = (fp + fm - 2 * f0) / (h * h);
        if (!(d2 > 0))
        {
            noise.push_back(f0 / (double)(l.points.size() - 2));
            continue; // no minimum: the line alone hardly constrains kappa
        }
        ev[j].kappa = kappaNow - d1 / d2;
        ev[j].sd = d2; // S'', finished below with sigma^2
        noise.push_back(std::max(0.0, f0 - d1 * d1 / (2 * d2)) / (double)(l.points.size() - 2));
    }
    sigma2 = std::max(median(noise), 1e-6);
    for (LineEvidence& e : ev)
        if (std::isfinite(e.kappa))
            e.sd = std::sqrt(2.0 * correlation * sigma2 / e.sd);
    return ev;
}

//! Standardised disagreement of each line with @p kappa: (kappa_j - kappa) / s_j (NaN without one).
std::vector<double> zScores(const std::vector<LineEvidence>& ev, double kappa)
{
    std::vector<double> z(ev.size(), std::numeric_limits<double>::quiet_NaN());
    for (size_t j = 0; j < ev.size(); ++j)
        if (std::isfinite(ev[j].kappa) && std::isfinite(ev[j].sd) && ev[j].sd > 0)
            z[j] = (ev[j].kappa - kappa) / ev[j].sd;
    return z;
}

//! The lines' agreement: the square root of the reduced chi-square of @p z (1 with under two).
double agreementOf(const std::vector<double>& z)
{
    double chi2 = 0;
    int dof = 0;
    for (double zj : z)
        if (std::isfinite(zj))
        {
            chi2 += zj * zj;
            ++dof;
        }
    return dof > 1 ? std::sqrt(chi2 / (dof - 1)) : 1.0;
}

/** Uncertainty of kappa (then p): the Gauss-Newton variance 2 L sigma^2 / S'' of the sum S of
squared distances over all lines, at its minimum, scaled by the lines' reduced chi-square when they
disagree more than their noise explains (the Birge ratio: a lens the model fits imperfectly makes
each line prefer a slightly different kappa, and the spread of those is the honest error bar). */
struct OneParameterUncertainty
{
    double pStd = std::numeric_limits<double>::infinity();
    double agreement = 1;      //!< sqrt of the reduced chi-square of the lines' own kappa
    std::vector<double> lineP; //!< each line's own p (NaN where it has none)
};

OneParameterUncertainty oneParameterUncertainty(const std::vector<DetectedLine>& lines, const PointsAboutCentre& at,
                                                double kappa, double correlation)
{
    OneParameterUncertainty u;
    double sigma2 = 0;
    const std::vector<LineEvidence> ev = lineEvidence(lines, at, kappa, correlation, sigma2);
    for (const LineEvidence& e : ev)
        u.lineP.push_back(std::isfinite(e.kappa) ? -e.kappa / (1 + e.kappa) : std::numeric_limits<double>::quiet_NaN());
    u.agreement = agreementOf(zScores(ev, kappa));
    const double h = 1e-3;
    std::vector<double> term(lines.size());
    parallel_for_(Range(0, (int)lines.size()), [&](const Range& r) {
        for (int j = r.start; j < r.end; ++j)
            term[j] = at.S(lines[j], kappa + h) + at.S(lines[j], kappa - h) - 2 * at.S(lines[j], kappa);
    });
    double s = 0;
    for (double t : term) // in line order, as a serial sum
        s += t;
    const double curvature = s / (h * h);
    const double kappaStd = curvature > 0 ? std::sqrt(2.0 * correlation * sigma2 / curvature) * std::max(1.0, u.agreement)
                                          : std::numeric_limits<double>::infinity();
    u.pStd = kappaStd / ((1 + kappa) * (1 + kappa));
    return u;
}

/** What another model @p q does to the picture of model @p m: the photo position that each
corrected position (under m) of a grid over the frame shows moves by u = q.distort(m.undistort(g))
- g, and the best similarity (zoom, shift, a small turn: they bend no line, and any framing
absorbs them) is taken out of u over the grid (overFrame). What is left is read at the grid point
farthest from m's centre (farthest(): the uncertainty users feel) and as its RMS over the grid (the
unit of the whole-image error of doc/accuracy.md, which the truth's figures are in). The grid: 9x7
points over the frame; for a circular fisheye's disc (a searchRadius), whose frame beyond it has no
picture (and its corners no correction), rings over the disc, the farthest on its edge. */
class FrameDisplacement
{
public:
    FrameDisplacement(const DivisionModel& m, Size imageSize, double searchRadius)
    {
        if (searchRadius > 0)
        {
            const Point2d c0 = imageCenter(imageSize);
            grid.push_back(c0);
            for (int ring = 1; ring <= 4; ++ring)
                for (int k = 0; k < 16; ++k)
                    grid.push_back(c0 + searchRadius * ring / 4.0 *
                                            Point2d(std::cos(CV_PI * k / 8), std::sin(CV_PI * k / 8)));
        }
        else
            for (int gy = 0; gy <= 6; ++gy)
                for (int gx = 0; gx <= 8; ++gx)
                    grid.emplace_back(imageSize.width * gx / 8.0 - 0.5, imageSize.height * gy / 6.0 - 0.5);
        far = 0;
        for (size_t g = 0; g < grid.size(); ++g)
            if (norm(grid[g] - m.center) > norm(grid[far] - m.center))
                far = g;
        corrected.resize(grid.size());
        for (size_t g = 0; g < grid.size(); ++g)
            corrected[g] = m.undistortPoint(grid[g]);
        /* The similarity's design matrix A (zoom and turn about the centre, shift) depends on the
        grid alone, not on q: what is left is the fixed linear map (I - A A^+) of the
        displacements, made once. */
        const int rows = (int)grid.size() * 2;
        Mat A(rows, 4, CV_64F);
        for (size_t g = 0; g < grid.size(); ++g)
        {
            const Point2d c = grid[g] - m.center;
            const int r = (int)g * 2;
            A.at<double>(r, 0) = c.x, A.at<double>(r, 1) = -c.y, A.at<double>(r, 2) = 1, A.at<double>(r, 3) = 0;
            A.at<double>(r + 1, 0) = c.y, A.at<double>(r + 1, 1) = c.x, A.at<double>(r + 1, 2) = 0,
                                  A.at<double>(r + 1, 3) = 1;
        }
        Mat pseudoInverse;
        invert(A, pseudoInverse, DECOMP_SVD);
        leftOver = Mat::eye(rows, rows, CV_64F) - A * pseudoInverse;
    }

    //! the displacements left over the grid, (u_x, u_y) per point, px
    Mat overFrame(const DivisionModel& q) const
    {
        Mat b((int)grid.size() * 2, 1, CV_64F);
        for (size_t g = 0; g < grid.size(); ++g)
        {
            const Point2d src = q.distortPoint(corrected[g]);
            const Point2d u = std::isfinite(src.x) ? src - grid[g] : Point2d(0, 0);
            b.at<double>((int)g * 2) = u.x;
            b.at<double>((int)g * 2 + 1) = u.y;
        }
        return leftOver * b;
    }

    int points() const { return (int)grid.size(); }
    int farthest() const { return (int)far; }

private:
    std::vector<Point2d> grid, corrected;
    size_t far = 0;
    Mat leftOver;
};

/** The standard deviations of an extended model's unknowns: the Gauss-Newton covariance
@p scale H^-1 of the sum S of squared distances, with H its Hessian in the normalised unknowns
(kappa = k1 R^2, the centre / R, k2 R^4; R = r_max about the model's centre) by central
differences, and @p scale = 2 L sigma^2 times the Birge factor, as for the one-parameter model.
The marginal standard deviation of kappa includes what the centre's uncertainty adds to it. */
void extendedCovariance(Stage3Outcome& out, const std::vector<DetectedLine>& lines, double scale)
{
    const DivisionModel& m = out.chosen.model;
    const double R = out.rMax;
    // The unknowns the model frees, in the layout (kappa, centre x / R, centre y / R, k2 R^4).
    std::vector<int> freed{ 0, 1, 2 };
    if (out.modelKind == MODEL_K1K2_CENTER)
        freed.push_back(3);
    else if (out.modelKind == MODEL_K1K2)
        freed = { 0, 3 };
    const int n = (int)freed.size();
    const bool hasCentre = out.modelKind != MODEL_K1K2, hasK2 = out.modelKind != MODEL_K1_CENTER;
    size_t points = 0;
    for (const DetectedLine& l : lines)
        points += l.points.size();
    auto modelAt = [&](const double* dx) {
        return DivisionModel(m.k1 + dx[0] / (R * R), Point2d(m.center.x + dx[1] * R, m.center.y + dx[2] * R),
                             m.k2 + dx[3] / (R * R * R * R));
    };
    /* The central differences' values of S, evaluated side by side (each one a pass over every
    point: 33 of them for four unknowns) and combined in the serial order, so that the Hessian is
    the same bit for bit. */
    const double h = 1e-4;
    std::vector<Vec4d> steps{ Vec4d::all(0) }; // the changes of the unknowns S is evaluated at
    auto offset = [&](int i, double hi, int j, double hj) {
        Vec4d dx = Vec4d::all(0);
        dx[i] = hi;
        dx[j] += hj;
        steps.push_back(dx);
        return (int)steps.size() - 1;
    };
    // per pair a <= b: the indices of its values in `steps` (each index names the step its own
    // offset() pushed, whatever the order in which a call's arguments are evaluated)
    std::vector<Vec4i> terms;
    for (int a = 0; a < n; ++a)
        for (int b = a; b < n; ++b)
        {
            const int i = freed[a], j = freed[b];
            if (i == j)
                terms.emplace_back(offset(i, h, i, 0), offset(i, -h, i, 0), -1, -1);
            else
                terms.emplace_back(offset(i, h, j, h), offset(i, h, j, -h), offset(i, -h, j, h), offset(i, -h, j, -h));
        }
    std::vector<double> value(steps.size());
    parallel_for_(Range(0, (int)steps.size()), [&](const Range& r) {
        for (int k = r.start; k < r.end; ++k)
            value[k] = straightnessError(lines, modelAt(steps[k].val)) * (double)points;
    });
    Mat Hn(n, n, CV_64F, Scalar(0));
    const double s0 = value[0];
    size_t t = 0;
    for (int a = 0; a < n; ++a)
        for (int b = a; b < n; ++b, ++t)
        {
            const Vec4i& v = terms[t];
            if (a == b)
                Hn.at<double>(a, a) = (value[v[0]] - 2 * s0 + value[v[1]]) / (h * h);
            else
                Hn.at<double>(a, b) = Hn.at<double>(b, a) =
                    (value[v[0]] - value[v[1]] - value[v[2]] + value[v[3]]) / (4 * h * h);
        }
    Mat cov;
    const double inf = std::numeric_limits<double>::infinity();
    if (invert(Hn, cov, DECOMP_SVD) == 0 || cov.at<double>(0, 0) <= 0)
    {
        out.pStd = inf;
        out.centerStd = hasCentre ? Point2d(inf, inf) : Point2d(0, 0);
        out.k2Std = hasK2 ? inf : 0.0;
        out.cornerStd = out.imageStd = inf;
        return;
    }
    cov *= scale;
    // the standard deviation of unknown i of the layout (0 when the model holds it fixed)
    auto sd = [&](int i) {
        const auto at = std::find(freed.begin(), freed.end(), i);
        if (at == freed.end())
            return 0.0;
        const int a = (int)(at - freed.begin());
        return cov.at<double>(a, a) > 0 ? std::sqrt(cov.at<double>(a, a)) : inf;
    };
    const double kappa = m.k1 * R * R;
    out.pStd = sd(0) / ((1 + kappa) * (1 + kappa));
    out.centerStd = Point2d(sd(1) * R, sd(2) * R);
    out.k2Std = sd(3) / (R * R * R * R);

    /* What the model's uncertainty does to the picture, with the correlations of its unknowns
    (k1 and k2, or k1 and the centre, trade for each other along the lines): the displacements
    left over the frame under a change x of the unknowns (FrameDisplacement), by linear
    propagation of the covariance, at the farthest corner and as the RMS over the frame. */
    const FrameDisplacement frame(m, out.imageSize, out.searchRadius);
    Mat J(frame.points() * 2, n, CV_64F);
    const double e = 1e-4;
    for (int a = 0; a < n; ++a)
    {
        double plus[4] = { 0, 0, 0, 0 }, minus[4] = { 0, 0, 0, 0 };
        plus[freed[a]] = e;
        minus[freed[a]] = -e;
        const Mat d = (frame.overFrame(modelAt(plus)) - frame.overFrame(modelAt(minus))) * (1.0 / (2 * e));
        d.copyTo(J.col(a));
    }
    const Mat V = J * cov * J.t();
    const int f = frame.farthest() * 2;
    out.cornerStd = std::sqrt(std::max(0.0, V.at<double>(f, f) + V.at<double>(f + 1, f + 1)));
    out.imageStd = std::sqrt(std::max(0.0, trace(V)[0] / frame.points()));
}

/** The extended model's own noise, agreement and covariance (extendedCovariance): the lines
judged about its centre and with its k2 (about the image centre, an off-centre lens makes every
line disagree, which is what the extended model removes). */
void extendedUncertainty(Stage3Outcome& out, const std::vector<DetectedLine>& lines, double correlation)
{
    const DivisionModel& m = out.chosen.model;
    const PointsAboutCentre atExt{ m.center, out.rMax, m.k2 };
    const double kappaExt = m.k1 * out.rMax * out.rMax;
    double sigma2Ext = 0;
    const std::vector<LineEvidence> evExt = lineEvidence(lines, atExt, kappaExt, correlation, sigma2Ext);
    out.agreement = agreementOf(zScores(evExt, kappaExt));
    extendedCovariance(out, lines, 2.0 * correlation * sigma2Ext * std::max(1.0, out.agreement * out.agreement));
}

//! @p lines refitted at @p model, with their Hough votes.
void refitAt(std::vector<DetectedLine>& lines, const DivisionModel& model)
{
    for (DetectedLine& l : lines)
    {
        const double votes = l.line.votes;
        l.line = fitCorrectedLine(l.points, model);
        l.line.votes = votes;
    }
}

} // namespace

void refuseWithoutCeres(const EstimationParams& params)
{
    if (!haveCeresRefinement() && (params.model != MODEL_K1 || params.refineMethod != REFINE_NEWTON))
        CV_Error(Error::StsNotImplemented,
                 "the Ceres refinement (refine = ceres or both) and the models k1-center, k1k2-center and k1k2 need "
                 "Ceres, and this build of ld has none: rebuild ld with -DLD_WITH_CERES=ON and libceres-dev installed, "
                 "or use refine = newton with model = k1");
}

double restartAfterRunaway(const Stage3Outcome& out, const std::vector<double>& grid, const std::vector<double>& scores,
                           double p0, String& note)
{
    double start = std::numeric_limits<double>::quiet_NaN();
    const size_t n = std::min(grid.size(), scores.size());
    for (size_t i = 0; i < n; ++i)
        if (std::isfinite(scores[i]) &&
            (!std::isfinite(start) || std::abs(grid[i] - out.ranAwayTo) < std::abs(start - out.ranAwayTo)))
            start = grid[i];
    if (!std::isfinite(start) || std::abs(start - p0) <= 1e-9)
        CV_Error(Error::StsObjectNotFound, out.runawayMessage);
    note = format("the lines of the Hough peak p0 = %.2f wanted p = %.3f, farther from it than a peak's own lines move, "
                  "so the peak is not theirs: stage 3 started again from p0 = %.2f, the scored value nearest to it, "
                  "and its lines stayed there",
                  p0, out.ranAwayTo, start);
    return start;
}

Stage3Outcome refineStage3(std::vector<ImageLines>& images, double p0, Size size, Vec2d pSearched,
                           const EstimationParams& params, double searchRadius, bool searchFurther,
                           bool restartOnRunaway)
{
    Stage3Outcome out;
    out.imageSize = size;
    out.searchRadius = searchRadius;
    const Point2d center = imageCenter(size);
    const double rMax = searchRadius > 0 ? searchRadius : maxRadius(size, center);
    // r_max about another centre (the extended models'): in a disc, the disc's radius stays the
    // radius of p, since the picture ends there, not at the frame's corners.
    auto radiusAbout = [&](Point2d c) { return searchRadius > 0 ? searchRadius : maxRadius(size, c); };
    const DivisionModel model0 = DivisionModel::fromPWithCenter(p0, center, rMax);
    const bool k1WithCeres = params.refineMethod == REFINE_CERES;
    auto refineK1 = [&](const std::vector<DetectedLine>& ls, double pStart) {
        return k1WithCeres ? refineDivisionCeres(ls, pStart, center, rMax, params)
                           : refineDivisionNewton(ls, pStart, center, rMax, params);
    };

    for (ImageLines& im : images)
        mergeCollinear(im.lines, model0, params);
    /* The extended models start from the one-parameter model below, but with these lines: every
    rule that drops a line about the image centre (its residual, its own p) drops first the lines
    that pin down an off-centre lens's centre, since those are the ones a fixed centre leaves
    least straight. They judge the lines at their own model instead (refinement loop below). */
    const bool mayExtend = params.model == MODEL_K1 && params.extendStrongLenses && haveCeresRefinement();
    const std::vector<ImageLines> associatedAtP0 =
        params.model != MODEL_K1 || mayExtend ? images : std::vector<ImageLines>();

    /* The one-parameter model, alternated with stage 2b. Points associated at the grid value p0
    are those that are straight *at p0*, which pulls the refined p back towards p0 (measured: up
    to 0.05 on synthetic images with p off the grid). So the lines are refitted at the refined
    model, the points re-associated and E minimised again, until p settles; the paper does one
    round. The association is discrete: a point at the edge of the max_d band can join at one
    round's model and leave at the next, and p then alternates between two values for ever
    (measured: 0.1023 / 0.1030, -0.0215 / -0.0229, 2 to 4 % of their uncertainty). A p that comes
    back to an earlier round's is such a cycle: any value of it is a fixed point within the
    association's resolution, and the rounds end there instead of running to their bound. */
    double lastStart = p0; // start of the solve that gave `refined` on the current lines
    int totalIterations = 0;
    auto rounds = [&](double pStart) {
        RefinementResult refined = refineK1(pooled(images), pStart);
        lastStart = pStart;
        totalIterations += refined.iterations;
        AssociationRounds settle(refined.p);
        for (;;)
        {
            std::vector<ImageLines> again = reassociate(images, refined.model, params);
            if (lineCount(again) == 0)
                break;
            const double start = refined.p;
            RefinementResult next = refineK1(pooled(again), start);
            totalIterations += next.iterations;
            images = std::move(again);
            refined = next;
            lastStart = start;
            if (settle.endAt(refined.p))
                break;
        }
        return refined;
    };
    RefinementResult refined = rounds(p0);

    /* Each line's own p (lineEvidence below) measures how much the lines agree, and widens the
    error bar when they disagree; it does not drop lines. Dropping the lines beyond a family-wise
    normal limit (Bonferroni at 1 %) was tried: it moved p on real sets by under 0.01 but cost the
    synthetic facade at p = 2.44 its 0.01 accuracy (test_synthetic_recovery), so the residual rule
    of dropInconsistentLines stays the only one that removes lines. */
    const double correlation = std::max(1.0, 2.0 * params.cannySigma);
    const PointsAboutCentre at{ center, rMax };

    // E(p0) over the final lines, so that E(p0) and E(p) compare the same points (Table 4).
    const std::vector<DetectedLine> finalLines = pooled(images);
    refined.error0 = straightnessError(finalLines, model0);
    refined.iterations = totalIterations;
    (k1WithCeres ? out.ceres : out.newton) = refined;
    out.producedBy = k1WithCeres ? REFINE_CERES : REFINE_NEWTON;
    out.chosen = refined;
    out.modelKind = MODEL_K1;
    out.rMax = rMax;

    if (params.model == MODEL_K1 && params.refineMethod == REFINE_BOTH)
    {
        // Ceres refines Newton's final lines from the same start: only the solver differs.
        out.ceres = refineDivisionCeres(finalLines, lastStart, center, rMax, params);
        out.ceres.error0 = refined.error0;
        const RefinementComparison c = compareRefinements(out.newton, out.ceres, params.crossCheckTolerance);
        if (!c.agree)
            out.warnings.push_back(format("Newton and Ceres disagree: p = %.9g (Newton) vs %.9g (Ceres), |difference| "
                                          "%.3g > cross-check tolerance %.3g; E = %.9g vs %.9g px^2",
                                          out.newton.p, out.ceres.p, std::abs(c.dp), params.crossCheckTolerance,
                                          out.newton.error, out.ceres.error));
    }
    if (!out.newton.converged && params.refineMethod != REFINE_CERES && out.newton.iterations > 0)
        out.warnings.push_back(format("the Newton refinement stopped at max-iterations (%d) before converging",
                                      params.maxIterations));

    // Runaway rule (runawayShift), on the one-parameter result (an extended model starts from it).
    const double maxShift = runawayShift(p0, params);
    // A refinement may go past the searched range (the grid's best lies within a step of the
    // lines' p only when the curve has a sharp peak; a fisheye's flat top can sit a whole p lower):
    // the range's own end is the bound only once it reached the largest p searched at all.
    const bool ranAway = refined.p < kFoldMargin - 0.5 ||
                         refined.p > std::max(pSearched[1], kMaxSearchedP) + kBeyondSearchedP ||
                         std::abs(refined.p - p0) > maxShift;
    /* Past the end of a range that could still grow: the lines want a stronger lens than the Hough
    stage looked at, as when its best p lies at the range's end (nextSearchChunk). The caller may
    search that far and start again (a full-frame fisheye of 180 degrees: p0 5.9 in [0, 6], the
    lines' p 12; searched to 13, p0 8.7 and p 9.8). So too when the refinement stays within the
    runaway limit but ends past the range: a fisheye's curve flattens for large p, and its best
    grid value can lie just inside the range while the curve beyond, never voted, is higher
    (fisheye640: p0 2.9 of [0, 3], the lines' p 3.95; searched on, p0 4.3 and p 3.97; a rendered
    190 degree lens: 29.6 px at its worst photo before, 3.0 after).
    The Hough curve then has its say beyond the range, as it has inside it. Only the lines'
    evidence starts it, not the curve's shape: the curve of an image of noise rises with p (the
    skimage text photo's, the unit tests' random images'), and chasing its top would search to
    kMaxSearchedP and find "lines" there. */
    if (searchFurther && refined.p > pSearched[1] && pSearched[1] < kMaxSearchedP - 1e-9)
    {   // (beyond kMaxSearchedP too: the search goes to its top, and a full-frame fisheye beyond the
        // reach of p is then estimated in the frame's inscribed disc, estimation.cpp)
        out.searchFurtherTo = refined.p;
        return out;
    }
    if (ranAway)
    {   // which of the three bounds it crossed, so that the user is told the right one
        const size_t lines = lineCount(images);
        const double top = std::max(pSearched[1], kMaxSearchedP) + kBeyondSearchedP;
        const String where = refined.p < kFoldMargin - 0.5
                                 ? String("at the fold p = -0.5, where the model would fold the image")
                             : refined.p > top
                                 ? format("past p = %.0f, beyond any lens ld searches for", top)
                                 : format("%.3f away, farther than the %.2f it moves when the Hough peak is the lines' own",
                                          std::abs(refined.p - p0), maxShift);
        const String message = format(
            "no lines found: the %zu line%s found do%s not agree with the Hough peak (the refinement went from the "
            "Hough estimate p0 = %.2f to p = %.3f, %s): they are not straight lines under one distortion, or too few "
            "to tell",
            lines, lines == 1 ? "" : "s", lines == 1 ? "es" : "", p0, refined.p, where.c_str());
        /* Inside the searched range the lines may be right and the peak wrong: a small image's score
        curve is flatter than its lines (half of building.png, 536x356: peak 1.1, its lines 2.45, the
        whole photo 2.65). The caller starts once more from the scored value nearest to where they
        went, with that value's own lines; if those run away too, they are not lines. */
        if (restartOnRunaway && refined.p >= pSearched[0] && refined.p <= pSearched[1])
        {
            out.ranAwayTo = refined.p;
            out.runawayMessage = message;
            return out;
        }
        CV_Error(Error::StsObjectNotFound, message);
    }

    /* The second term, where the caller allows it: for a strong barrel lens (kStrongBarrelKappa)
    with the centre, in one photo or several; for any other lens with the centre fixed, kept in a
    joint estimate (kSecondTermPhotos) on the same terms, in one photo only when its held-out lines
    prefer it significantly (kSinglePhotoSecondTermZ). */
    const double kappaK1 = refined.model.k1 * rMax * rMax;
    int photosWithLines = 0;
    for (const ImageLines& im : images)
        photosWithLines += !im.lines.empty();
    const bool strongBarrel = kappaK1 <= kStrongBarrelKappa;
    const int extendedKind = !mayExtend ? params.model : strongBarrel ? MODEL_K1K2_CENTER : MODEL_K1K2;
    const double minGainZ = strongBarrel || photosWithLines >= kSecondTermPhotos ? 0.0 : kSinglePhotoSecondTermZ;
    out.automaticModel = mayExtend;
    /* An extended model of @p kind fitted from @p startModel to the lines @p ext (those associated
    at p0, see associatedAtP0), which it leaves as its final lines; @p iterations counts the solves'.

    Its lines were associated about the image centre: once the centre moves, points near the
    border move by pixels, so each round refits the lines at the current model and re-associates.
    The centre is weakly determined and a single non-straight edge can move it by pixels, since
    with three or four unknowns some model straightens that edge too (measured on synthetic
    segment scenes: centre errors up to 7 px with plain E and outlier rejection at the current
    model, about 1 px with the robust step below). So each round first finds the model most
    lines agree on (a Cauchy loss per line, see detail::refineDivisionModelCeres), drops the
    lines that disagree with it, and only then minimises E itself on the lines that are left.

    Two rounds. The first: the robust solve, the lines that disagree with it dropped, E
    minimised on the rest. The second: the points re-associated at that model (near the
    borders it moves them by pixels from where the one-parameter model had them) and E
    minimised again. More rounds were run until the model stopped moving, up to 9: each one
    drops the lines that disagree with the round's model, and a dropped line never comes back,
    so the rounds mostly thinned the evidence (the joint fisheye640 estimate went from 238 lines
    to 64) while the model moved by less than its uncertainty. Measured against the truth, the
    two rounds are better for the default and joint estimates of the real sets, and mixed for
    a single photo's explicit k1-center and k1k2-center and for rendered fisheyes
    (doc/accuracy.md), at a fifth of the cost. */
    // A model that runs off (its centre beyond kMaxCentreShift) or folds the image ends the
    // rounds: the fallback takes over, and a later round would start from nonsense.
    auto runsOff = [&](const DivisionModel& m) {
        return !std::isfinite(m.k1) || cv::norm(m.center - center) / rMax > kMaxCentreShift ||
               !m.isOneToOne(radiusAbout(m.center));
    };
    auto fitExtended = [&](int kind, const DivisionModel& startModel, std::vector<ImageLines>& ext, int& iterations) {
        const std::vector<DetectedLine> start = pooled(ext);
        const RefinementResult robust = refineDivisionModelCeres(thinnedForFit(start, kRobustPointStep), startModel,
                                                                 size, kind, params, robustScale(start, startModel),
                                                                 false, searchRadius);
        iterations += robust.iterations;
        RefinementResult res = robust;
        if (!runsOff(robust.model))
        {
            dropInconsistentLines(ext, robust.model);
            res = refineDivisionModelCeres(thinnedForFit(pooled(ext)), robust.model, size, kind, params, 0.0, false,
                                           searchRadius);
            iterations += res.iterations;
            std::vector<ImageLines> again =
                runsOff(res.model) ? std::vector<ImageLines>() : reassociate(ext, res.model, params);
            if (lineCount(again) > 0)
            {
                res = refineDivisionModelCeres(thinnedForFit(pooled(again)), res.model, size, kind, params, 0.0, false,
                                               searchRadius);
                iterations += res.iterations;
                ext = std::move(again);
            }
        }
        return res;
    };
    /* Two-fold cross-validation of a model of @p kind, fitted from @p startModel, against a simpler
    one that @p baseline fits to a half: each held-out line's gain is its sum of squared distances
    under the simpler model minus under @p kind, both fitted on the other half, and the gains'
    signed-rank statistic is returned (signedRankZ). @p fitted is false when a fold's fit of @p kind
    ran off. The two folds are independent fits, run side by side; their gains are combined in fold
    order.

    The halves: in one photo, alternate lines (a photo's lines are ranked by votes, so
    both halves span the frame alike); over several, alternate photos. The lens is what
    the photos share: a term that straightens one scene's own curved things (a bent
    sheet, a curved facade the significance test let through) predicts the other
    photos' lines no better, where alternate lines would carry the same bend into both
    halves. On the real sets and the renders, whose extensions are strong lenses', the
    two splits give the same estimates; on re-lensed action-camera photos of mild lenses
    (doc/accuracy.md) the photos' split is the one that follows the lens. */
    auto heldOutGainZ = [&](const std::vector<ImageLines>& ext, const std::vector<DetectedLine>& lines, int kind,
                            const DivisionModel& startModel, const auto& baseline, bool& fitted) {
        std::vector<DetectedLine> half[2];
        int extPhotos = 0;
        for (const ImageLines& im : ext)
            extPhotos += !im.lines.empty();
        size_t j = 0;
        int photo = 0;
        for (const ImageLines& im : ext)
        {
            for (size_t k = 0; k < im.lines.size(); ++k, ++j)
                half[extPhotos >= 2 ? photo % 2 : j % 2].push_back(lines[j]);
            photo += !im.lines.empty();
        }
        std::vector<double> foldGain[2];
        bool foldRanOff[2] = { false, false };
        parallel_for_(Range(0, 2), [&](const Range& folds) {
            for (int f = folds.start; f < folds.end; ++f)
            {
                const RefinementResult a = baseline(half[f]);
                const RefinementResult b = refineDivisionModelCeres(thinnedForFit(half[f]), startModel, size, kind,
                                                                    params, 0.0, false, searchRadius);
                foldRanOff[f] = runsOff(b.model);
                for (const DetectedLine& l : half[1 - f])
                    if (l.points.size() >= 2)
                        foldGain[f].push_back((lineStraightnessError(l, a.model) - lineStraightnessError(l, b.model)) *
                                              (double)l.points.size());
            }
        });
        std::vector<double> gain = foldGain[0];
        gain.insert(gain.end(), foldGain[1].begin(), foldGain[1].end());
        fitted = !foldRanOff[0] && !foldRanOff[1];
        return signedRankZ(gain);
    };
    // An extended model of @p kind, fitted to the lines @p ext, becomes the outcome.
    auto adopt = [&](const RefinementResult& res, int kind, double extRMax, std::vector<ImageLines>& ext) {
        if (!res.converged)
            out.warnings.push_back(format("the Ceres refinement stopped at max-iterations (%d) before converging",
                                          params.maxIterations));
        images = std::move(ext);
        out.ceres = res;
        out.chosen = res;
        out.modelKind = kind;
        out.producedBy = REFINE_CERES;
        out.rMax = extRMax;
    };
    // the uncertainty of the extended model the rule chose, measured for the choice (below)
    std::optional<Stage3Outcome> extendedMeasured;
    if (extendedKind != MODEL_K1)
    {
        // The extended models start from the one-parameter rounds' model and lines (fitExtended).
        const String name = distortionModelName(extendedKind);
        std::vector<ImageLines> ext = associatedAtP0;
        int iterations = 0;
        RefinementResult res = fitExtended(extendedKind, refined.model, ext, iterations);
        std::vector<DetectedLine> lines = pooled(ext); // the extended model's final lines
        res.error = straightnessError(lines, res.model);
        res.iterations = iterations;
        res.error0 = straightnessError(lines, model0);
        if (!mayExtend) // asked for: its run is reported, kept or not; the rule's only when kept
            out.ceres = res;
        const double shift = cv::norm(res.model.center - center) / rMax;
        const double extRMax = radiusAbout(res.model.center);
        const bool ranOff = !std::isfinite(res.p) || runsOff(res.model);
        bool keep = true;
        Stage3Outcome trial = out;
        if (mayExtend && !ranOff)
        {   // kept only where the lines determine it (kMaxExtendedCornerStd)
            refitAt(lines, res.model);
            trial.chosen = res;
            trial.modelKind = extendedKind;
            trial.rMax = extRMax;
            extendedUncertainty(trial, lines, correlation);
            const bool determined = trial.cornerStd <= kMaxExtendedCornerStd;
            keep = false;
            if (determined || !strongBarrel) // (an undetermined term of a mild lens: below)
            {   /* and only where it predicts lines it was not fitted to better than one parameter
                does: two-fold cross-validation (the halves: below), each held-out line's gain its
                sum of squared distances under one parameter minus under the extended model, both
                fitted on the other half. The extension is kept when the
                gains lean positive by Wilcoxon's signed-rank statistic (z > minGainZ: 0 here, higher for
                one photo of a milder lens, kSinglePhotoSecondTermZ says why): a choice between two
                models by their predictive error, not a test that protects the paper's model, since
                the two mistakes do not cost alike. A needless extension (a lens the division model
                fits exactly, a stereographic one or a render, whose held-out lines gain only by
                chance) costs the picture the extended model's own noise, which is determined here
                within the verdict's corner bound; a refused one costs the one-parameter model's
                bias, pixels at a fisheye's corners (renders of a 180-degree lens: 6.6 px with
                one-sided 0.5 %, z > 2.576, against 3.8 px with z > 0, floor 2.2).

                Ranks and not the mean gain: a few long lines near the corners carry most of the
                squared distance, so the mean's standard error is as large as the mean on exactly
                the lenses that need the term (measured: 3D_L0497, 18 of 18 held-out lines
                straighter, t = 1.2); and not the bare count of lines that gain (a sign test): a
                joint estimate's many short central lines gain next to nothing either way and drown
                the long ones (8 photos of the action camera: 114 of 202). */
                /* For a lens that is not strong barrel the cross-validation runs when the corners
                refuse the term too, and the term is kept if the held-out lines want it beyond
                chance there (z > kSinglePhotoSecondTermZ, the bar at which one photo keeps it at
                all). Such a lens's division model fits its optics to within the edge points' noise
                (kStrongBarrelKappa), so lines that tell the two models apart show that one
                parameter misses something they see (a polynomial or two-term lens, a bent sheet),
                and the one-parameter model's corners, whose noise is small, are off by that bias.
                So the choice is by predictive error here too, and the corners' uncertainty is the
                verdict's to report: it flags every such model (its corner bound). Measured against
                the truth on the 17 evaluation sets (doc/accuracy.md): 26 photos of 8 mild lenses
                keep the term this way, 23 of them closer to the truth (a two-term lens's median
                5.79 -> 2.75 px) and 3 farther (by 0.05 to 0.68 px); before, the one-parameter
                model was claimed reliable on 21 of them. A
                strong lens's lines want the term as a rule, since one parameter cannot follow it
                (its floor), so there the corner bound still decides and a refused term is not
                cross-validated: keeping it on the same terms flagged 7 of fisheye640's 11 photos
                within their bound and 3 of gopro_hero3's 13, past the verdict's 1 in 5. */
                bool foldsFitted = false;
                const double z = heldOutGainZ(ext, lines, extendedKind, res.model,
                                              [&](const std::vector<DetectedLine>& half) { return refineK1(half, refined.p); },
                                              foldsFitted);
                keep = foldsFitted && (determined ? z > minGainZ : z > kSinglePhotoSecondTermZ);
            }
        }
        if (mayExtend && (ranOff || !keep))
            ; // the one-parameter model stays, as asked for; fittedModel says which was returned
        else if (ranOff)
        {
            out.warnings.push_back(format(
                "the %s model could not be fitted to these lines (its centre went %.0f %% of r_max from the image "
                "centre%s): "
                "the model is the one-parameter model about the image centre; add photos with --joint, or use "
                "--model k1",
                // a share of r_max, not pixels: the same at the working size and the photo's (working_scale.cpp)
                name.c_str(), 100 * shift, res.model.isOneToOne(extRMax) ? "" : " and it would fold the image"));
        }
        else
        {
            if (mayExtend)
                extendedMeasured = trial;
            adopt(res, extendedKind, extRMax, ext);
        }
    }
    else if (!out.ceres.converged && out.ceres.iterations > 0)
        out.warnings.push_back(format("the Ceres refinement stopped at max-iterations (%d) before converging",
                                      params.maxIterations));

    /* The centre of a lens that is not strong barrel, in a joint estimate (kJointCentreZ): the model
    the rule kept so far (k1, or k1 and k2 about the image centre) against k1k2-center, fitted from it
    to the lines associated at p0. Kept where it is determined, predicts the held-out photos' lines
    better than the model it extends, significantly, and does not run off. */
    if (mayExtend && !strongBarrel && photosWithLines >= kSecondTermPhotos)
    {
        const int baseKind = out.modelKind;
        const DivisionModel base = out.chosen.model;
        std::vector<ImageLines> ext = associatedAtP0;
        int iterations = 0;
        RefinementResult res = fitExtended(MODEL_K1K2_CENTER, base, ext, iterations);
        std::vector<DetectedLine> lines = pooled(ext);
        const double extRMax = radiusAbout(res.model.center);
        if (std::isfinite(res.p) && !runsOff(res.model) && !lines.empty())
        {
            res.error = straightnessError(lines, res.model);
            res.iterations = iterations;
            res.error0 = straightnessError(lines, model0);
            refitAt(lines, res.model);
            Stage3Outcome trial = out;
            trial.chosen = res;
            trial.modelKind = MODEL_K1K2_CENTER;
            trial.rMax = extRMax;
            extendedUncertainty(trial, lines, correlation);
            bool foldsFitted = false;
            const double z =
                trial.cornerStd > kMaxExtendedCornerStd
                    ? 0.0
                    : heldOutGainZ(ext, lines, MODEL_K1K2_CENTER, res.model,
                                   [&](const std::vector<DetectedLine>& half) {
                                       return baseKind == MODEL_K1
                                                  ? refineK1(half, refined.p)
                                                  : refineDivisionModelCeres(thinnedForFit(half), base, size, baseKind,
                                                                             params, 0.0, false, searchRadius);
                                   },
                                   foldsFitted);
            if (foldsFitted && z > kJointCentreZ)
            {
                extendedMeasured = trial;
                adopt(res, MODEL_K1K2_CENTER, extRMax, ext);
            }
        }
    }

    // The final lines, fitted at the model, with their Hough votes.
    for (ImageLines& im : images)
        refitAt(im.lines, out.chosen.model);

    /* The one-parameter model's uncertainty (oneParameterUncertainty), about the image centre; an
    extended model's unknowns get theirs from its own solver. An extended model the rule chose was
    measured on these same lines for the choice (the final lines are its lines, refitted at it),
    so that measurement is the one reported. */
    {
        const std::vector<DetectedLine> all = pooled(images);
        OneParameterUncertainty u = oneParameterUncertainty(all, at, refined.model.k1 * rMax * rMax, correlation);
        out.lineP = std::move(u.lineP);
        out.agreement = u.agreement;
        out.pStd = u.pStd;
        if (out.modelKind != MODEL_K1 && extendedMeasured)
        {
            out.agreement = extendedMeasured->agreement;
            out.pStd = extendedMeasured->pStd;
            out.centerStd = extendedMeasured->centerStd;
            out.k2Std = extendedMeasured->k2Std;
            out.cornerStd = extendedMeasured->cornerStd;
            out.imageStd = extendedMeasured->imageStd;
        }
        else if (out.modelKind != MODEL_K1)
            extendedUncertainty(out, all, correlation);
        else
        {   // what one standard deviation of kappa, either way, does over the frame
            const DivisionModel& m = out.chosen.model;
            const double kappa = m.k1 * rMax * rMax;
            const double kappaStd = out.pStd * (1 + kappa) * (1 + kappa);
            const FrameDisplacement frame(m, size, searchRadius);
            double worst = 0;
            for (double sign : { -1.0, 1.0 })
            {
                DivisionModel q = m;
                q.k1 += sign * kappaStd / (rMax * rMax);
                const Mat left = frame.overFrame(q);
                worst = std::max(worst, std::sqrt(left.dot(left) / frame.points()));
            }
            out.imageStd = std::isfinite(kappaStd) ? worst : std::numeric_limits<double>::infinity();
        }
    }
    return out;
}

} // namespace detail
} // namespace ld
} // namespace cv
