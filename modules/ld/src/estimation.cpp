// The whole estimate (stages 1-3 of Table 1): image -> division model, with its report.
#include "precomp.hpp"
#include "improved_hough.hpp"
#include "refinement_rounds.hpp"
#include "ld_config.hpp"
#include "ceres_refinement_detail.hpp"

namespace cv {
namespace ld {

EstimationReport::EstimationReport()
    : linesFound(false), rMax(0), p0(0), p(0), k1(0), error0(0), error(0), numEdgePoints(0), numLines(0), numPoints(0)
{
}

namespace {


/** Drops the lines whose points are far less straight than the others' at @p model: two distinct
edges that happen to lie within max_d of one Hough line, or a curved edge, would otherwise pull p
with their large residuals (least squares has no defence against them). A line goes when its mean
squared residual exceeds kOutlierFactor times the median over all lines and kStraightEnough (refinement_rounds.hpp). */
void dropInconsistentLines(std::vector<DetectedLine>& lines, const DivisionModel& model)
{
    if (lines.size() < 3)
        return;
    std::vector<double> residual(lines.size());
    for (size_t j = 0; j < lines.size(); ++j)
        residual[j] = straightnessError({ lines[j] }, model);
    std::vector<double> sorted = residual;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit = std::max(detail::kOutlierFactor * sorted[sorted.size() / 2], detail::kStraightEnough);
    std::vector<DetectedLine> kept;
    for (size_t j = 0; j < lines.size(); ++j)
        if (residual[j] <= limit)
            kept.push_back(std::move(lines[j]));
    lines = std::move(kept);
}

[[noreturn]] void noLinesFound(EstimationReport& report, const char* why)
{
    report.linesFound = false;
    CV_Error_(Error::StsObjectNotFound, ("no lines found: %s", why));
}

//! The extended models' rounds stop when no unknown moves more than this, in the normalised units
//! of refineDivisionModelCeres (k1 R^2, k2 R^4, centre / R: 1e-5 is 0.005 px of centre at R = 500).
const double kExtendedTolerance = 1e-5;

//! The lines of @p base refitted at @p model, their points re-associated with @p model, and the
//! inconsistent lines dropped.
std::vector<DetectedLine> reassociate(const detail::AssociationInput& edges, const std::vector<DetectedLine>& base,
                                      const DivisionModel& model, const EstimationParams& params)
{
    std::vector<DetectedLine> again = detail::associate(edges, model, detail::refittedLines(base, model), params);
    dropInconsistentLines(again, model);
    return again;
}

//! Largest change of an unknown between two models, in normalised units (see kExtendedTolerance).
double modelChange(const DivisionModel& a, const DivisionModel& b, double R)
{
    const double R2 = R * R;
    return std::max({ std::abs(a.k1 - b.k1) * R2, std::abs(a.k2 - b.k2) * R2 * R2, cv::norm(a.center - b.center) / R });
}

//! Scale of the robust pre-solve (px^2 per point): twice the median line's mean squared distance
//! at @p model, so that the typical line counts in full, with a floor for near-perfect lines.
double robustScale(const std::vector<DetectedLine>& lines, const DivisionModel& model)
{
    std::vector<double> e;
    e.reserve(lines.size());
    for (const DetectedLine& l : lines)
        e.push_back(straightnessError({ l }, model));
    if (e.empty())
        return 1e-3;
    std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
    return std::max(2.0 * e[e.size() / 2], 1e-3);
}

/** Stage 3 for MODEL_K1_CENTER and MODEL_K1K2_CENTER, alternated with stage 2b.

The lines were associated about the image centre: once the centre moves, points near the border
move by pixels, so points within max_d of the true lines were missed and others taken. Each round
therefore refits the lines at the current model and re-associates the points, until the model
settles.

The centre is weakly determined and a single non-straight edge (an arc, two edges on one Hough
line) can move it by pixels, since with three or four unknowns some model straightens that edge
too (measured on synthetic segment scenes: centre errors up to 7 px with plain E and outlier
rejection at the current model, about 1 px with the robust step below). So each round first
finds the model most lines agree on (a Cauchy loss per line, see
detail::refineDivisionModelCeres), drops the lines that disagree with it, and only then minimises
E (Equation 11) itself on the lines that are left: the model returned is E's minimum on them.

Starts from @p model0 (p0 about the image centre) with the lines of @p base (associated at p0,
before any was dropped); @p lines receives the final ones. */
RefinementResult refineExtendedModel(const detail::AssociationInput& edges,
                                     const std::vector<DetectedLine>& base, const DivisionModel& model0, Size size,
                                     const EstimationParams& params, std::vector<DetectedLine>& lines,
                                     std::vector<String>& warnings)
{
    const double t0 = detail::nowMs();
    const double R = maxRadius(size, imageCenter(size));
    std::vector<DetectedLine> current = base;
    DivisionModel model = model0;
    RefinementResult res;
    int iterations = 0;
    bool settled = false;
    for (int round = 0; round <= detail::kMaxAssociationRounds; ++round)
    {
        const RefinementResult robust =
            detail::refineDivisionModelCeres(current, model, size, params.model, params, robustScale(current, model));
        dropInconsistentLines(current, robust.model);
        res = refineDivisionModelCeres(current, robust.model, size, params.model, params);
        iterations += robust.iterations + res.iterations;
        const double change = modelChange(model, res.model, R);
        model = res.model;
        if (round > 0 && change <= kExtendedTolerance)
        {
            settled = true;
            break;
        }
        if (round == detail::kMaxAssociationRounds)
            break;
        std::vector<DetectedLine> again = reassociate(edges, current, model, params);
        if (again.empty())
        {
            settled = true; // nothing better to associate: current and res still belong together
            break;
        }
        current = std::move(again);
    }
    if (!settled)
        warnings.push_back(format("the %s model and the association of points to lines did not settle in %d rounds; "
                                  "the model is the last round's",
                                  params.model == MODEL_K1_CENTER ? "k1-center" : "k1k2-center",
                                  detail::kMaxAssociationRounds + 1));
    // E(p0) over the final lines, as for the one-parameter refinement.
    res.error0 = straightnessError(current, model0);
    res.iterations = iterations;
    res.timeMs = detail::nowMs() - t0;
    lines = std::move(current);
    return res;
}

//! The cross-check of REFINE_BOTH: a warning when Newton and Ceres disagree on p.
void crossCheck(const RefinementResult& newton, const RefinementResult& ceres, const EstimationParams& params,
                std::vector<String>& warnings)
{
    const RefinementComparison c = compareRefinements(newton, ceres, params.crossCheckTolerance);
    if (!c.agree)
        warnings.push_back(format("Newton and Ceres disagree: p = %.9g (Newton) vs %.9g (Ceres), |difference| %.3g > "
                                  "cross-check tolerance %.3g; E = %.9g vs %.9g px^2",
                                  newton.p, ceres.p, std::abs(c.dp), params.crossCheckTolerance, newton.error,
                                  ceres.error));
}

} // namespace

DivisionModel estimateDivisionModel(InputArray image, const EstimationParams& params, EstimationReport* reportOut)
{
    const double tStart = detail::nowMs();
    params.validate();
    // Refused before any work, so that a build without Ceres fails fast and says what to do.
    if (!haveCeresRefinement() && (params.model != MODEL_K1 || params.refineMethod != REFINE_NEWTON))
        CV_Error(Error::StsNotImplemented,
                 "the Ceres refinement (refine = ceres or both) and the models k1-center and k1k2-center need Ceres, "
                 "and this build of ld has none: rebuild ld with -DLD_WITH_CERES=ON and libceres-dev installed, or use "
                 "refine = newton with model = k1");
    EstimationReport localReport;
    EstimationReport& report = reportOut ? *reportOut : localReport;
    report = EstimationReport();

    // Stage 1
    std::vector<Point2f> points;
    std::vector<float> orientations;
    double t = detail::nowMs();
    detectOrientedEdges(image, points, orientations, params.cannySigma, params.cannyLow, params.cannyHigh, noArray(),
                        params.subpixelEdges);
    const Size size = image.size();
    report.imageSize = size;
    const Point2d center = imageCenter(size);
    report.rMax = maxRadius(size, center);
    report.numEdgePoints = (int)points.size();
    report.timings.edges = detail::nowMs() - t;
    if (points.empty())
        noLinesFound(report, "the image has no edges (is it uniform?)");

    // Stage 2
    t = detail::nowMs();
    const detail::HoughInput houghInput(points, orientations, size);
    const HoughResult hough = detail::houghDivisionLines(houghInput, params);
    report.p0 = hough.p0;
    report.pValues = hough.pValues;
    report.houghScores = hough.scores;
    report.timings.hough = detail::nowMs() - t;

    t = detail::nowMs();
    const DivisionModel model0 = DivisionModel::fromPWithCenter(hough.p0, center, report.rMax);
    // The cosines and sines of the orientations are the Hough input's centred normals: computed
    // once (38000 points: 1.1 ms of trigonometry serially).
    const detail::AssociationInput edges(houghInput.pts, houghInput.centered.nx, houghInput.centered.ny);
    std::vector<DetectedLine> lines = detail::associate(edges, model0, hough.lines, params);
    report.timings.association = detail::nowMs() - t;
    if (lines.empty())
        noLinesFound(report, "no line has enough aligned edge points to stand out from chance (min-length, "
                             "significance and extent tests)");

    // Stage 3, alternated with stage 2b. Points associated at the grid value p0 are those that
    // are straight *at p0*, which pulls the refined p back towards p0 (measured: up to 0.05 on
    // synthetic images with p off the grid). So the lines are refitted at the refined model, the
    // points re-associated and E minimised again, until p settles; the paper does one round.
    //
    // Which solver: the one-parameter model is refined by Ceres for REFINE_CERES, by Newton
    // otherwise. REFINE_BOTH then has Ceres refine Newton's final lines from the same start (only
    // the solver differs) and checks Newton's result against it. The extended models are Ceres's
    // alone, whatever refineMethod says (Newton refines p only): they start again from p0 and the
    // lines as associated at p0 (see refineExtendedModel), go to report.ceres and are returned;
    // with REFINE_NEWTON or REFINE_BOTH, report.newton keeps the paper's one-parameter fit to
    // compare them with.
    t = detail::nowMs();
    const bool k1WithCeres = params.refineMethod == REFINE_CERES;
    auto refineK1 = [&](const std::vector<DetectedLine>& ls, double pStart) {
        return k1WithCeres ? refineDivisionCeres(ls, pStart, center, report.rMax, params)
                           : refineDivisionNewton(ls, pStart, center, report.rMax, params);
    };
    const std::vector<DetectedLine> associatedAtP0 = lines;
    double lastStart = hough.p0; // start of the solve that gave `refined` on `lines`
    RefinementResult refined = refineK1(lines, hough.p0);
    int totalIterations = refined.iterations;
    for (int round = 0; round < detail::kMaxAssociationRounds; ++round)
    {
        std::vector<DetectedLine> again = reassociate(edges, lines, refined.model, params);
        if (again.empty())
            break;
        const double pStart = refined.p;
        RefinementResult next = refineK1(again, pStart);
        totalIterations += next.iterations;
        const double change = std::abs(next.p - refined.p);
        lines = std::move(again);
        refined = next;
        lastStart = pStart;
        if (change <= detail::kAssociationTolerance)
            break;
    }
    // E(p0) over the final lines, so that E(p0) and E(p) compare the same points (Table 4).
    refined.error0 = straightnessError(lines, model0);
    refined.iterations = totalIterations;
    refined.timeMs = detail::nowMs() - t;
    (k1WithCeres ? report.ceres : report.newton) = refined;
    RefinementResult chosen = refined;
    if (params.model == MODEL_K1 && params.refineMethod == REFINE_BOTH)
    {
        report.ceres = refineDivisionCeres(lines, lastStart, center, report.rMax, params);
        report.ceres.error0 = refined.error0;
        crossCheck(report.newton, report.ceres, params, report.warnings);
    }
    else if (params.model != MODEL_K1)
    {
        report.ceres = refineExtendedModel(edges, associatedAtP0, model0, size, params, lines,
                                           report.warnings);
        chosen = report.ceres;
        // p and k1 of the report refer to r_max about the refined centre (Equation 5).
        report.rMax = maxRadius(size, chosen.model.center);
    }
    if (!report.newton.converged && params.refineMethod != REFINE_CERES)
        report.warnings.push_back(format("the Newton refinement stopped at max-iterations (%d) before converging",
                                         params.maxIterations));
    if (!report.ceres.converged && (params.refineMethod != REFINE_NEWTON || params.model != MODEL_K1))
        report.warnings.push_back(format("the Ceres refinement stopped at max-iterations (%d) before converging",
                                         params.maxIterations));
    report.timings.refine = detail::nowMs() - t;
    // Edges that no admissible model straightens (a circle, a fisheye frame's border) drive the
    // refinement to the fold p = -0.5 (Equation 8) or far past the searched range.
    // The Hough grid puts p0 within half a step of the best p when the lines are lines; a
    // refinement that travels several steps away found something else to straighten.
    const double maxShift = std::max(detail::kMaxRefineShift, 3.0 * params.pStep);
    if (chosen.p < detail::kFoldMargin - 0.5 || chosen.p > params.pMax + detail::kBeyondRange ||
        (params.model == MODEL_K1 && std::abs(chosen.p - hough.p0) > maxShift))
    {
        report.p = chosen.p;
        noLinesFound(report, "the detected edges are not straight lines under one distortion (the refinement ran "
                             "away from the Hough estimate or to the edge of the valid range of p)");
    }

    report.p = chosen.p;
    report.k1 = chosen.model.k1;
    report.error0 = chosen.error0;
    report.error = chosen.error;
    report.numLines = (int)lines.size();
    report.numPoints = 0;
    for (DetectedLine& l : lines)
    {
        report.numPoints += (int)l.points.size();
        const double votes = l.line.votes;
        l.line = detail::fitCorrectedLine(l.points, chosen.model);
        l.line.votes = votes;
    }
    report.lines = std::move(lines);
    report.linesFound = true;
    report.timings.total = detail::nowMs() - tStart;
    return chosen.model;
}

DivisionModel estimateDivisionModel(InputArray image, const EstimationParams& params, EstimationReport& report)
{
    return estimateDivisionModel(image, params, &report);
}

} // namespace ld
} // namespace cv
