// The whole estimate (stages 1-3 of Table 1): image -> division model, with its report.
#include "precomp.hpp"
#include "ld_config.hpp"

namespace cv {
namespace ld {

namespace detail {
HoughLine fitCorrectedLine(const std::vector<Point2f>& points, const DivisionModel& model);
}

EstimationReport::EstimationReport()
    : linesFound(false), rMax(0), p0(0), p(0), k1(0), error0(0), error(0), numEdgePoints(0), numLines(0), numPoints(0)
{
}

namespace {

//! Rounds of re-association and refinement after the first refinement (see stage 3 below).
const int kMaxAssociationRounds = 8;
//! They stop when p moves less than this between two rounds.
const double kAssociationTolerance = 1e-6;
//! A line whose residual is this many times the median one is inconsistent (see below).
const double kOutlierFactor = 4.0;

/** Drops the lines whose points are far less straight than the others' at @p model: two distinct
edges that happen to lie within max_d of one Hough line, or a curved edge, would otherwise pull p
with their large residuals (least squares has no defence against them). A line goes when its mean
squared residual exceeds kOutlierFactor times the median over all lines and 0.25 px^2 (below that
every line is straight to a fraction of a pixel). */
void dropInconsistentLines(std::vector<DetectedLine>& lines, const DivisionModel& model)
{
    if (lines.size() < 3)
        return;
    std::vector<double> residual(lines.size());
    for (size_t j = 0; j < lines.size(); ++j)
        residual[j] = straightnessError({ lines[j] }, model);
    std::vector<double> sorted = residual;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double limit = std::max(kOutlierFactor * sorted[sorted.size() / 2], 0.25);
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

} // namespace

DivisionModel estimateDivisionModel(InputArray image, const EstimationParams& params, EstimationReport* reportOut)
{
    const double tStart = detail::nowMs();
    params.validate();
    if (params.model != MODEL_K1 || params.refineMethod != REFINE_NEWTON)
        CV_Error(Error::StsNotImplemented, "only the one-parameter model with Newton refinement is available in "
                                           "this build (model = MODEL_K1, refineMethod = REFINE_NEWTON)");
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
    const HoughResult hough = houghDivisionLines(points, orientations, size, params);
    report.p0 = hough.p0;
    report.pValues = hough.pValues;
    report.houghScores = hough.scores;
    report.timings.hough = detail::nowMs() - t;

    t = detail::nowMs();
    const DivisionModel model0 = DivisionModel::fromPWithCenter(hough.p0, center, report.rMax);
    std::vector<DetectedLine> lines = associateEdgePoints(points, orientations, model0, hough.lines, params);
    report.timings.association = detail::nowMs() - t;
    if (lines.empty())
        noLinesFound(report, "no line has enough edge points (min-length)");

    // Stage 3, alternated with stage 2b. Points associated at the grid value p0 are those that
    // are straight *at p0*, which pulls the refined p back towards p0 (measured: up to 0.05 on
    // synthetic images with p off the grid). So the lines are refitted at the refined model, the
    // points re-associated and E minimised again, until p settles; the paper does one round.
    t = detail::nowMs();
    RefinementResult refined = refineDivisionNewton(lines, hough.p0, center, report.rMax, params);
    int totalIterations = refined.iterations;
    for (int round = 0; round < kMaxAssociationRounds; ++round)
    {
        std::vector<HoughLine> refitted;
        refitted.reserve(lines.size());
        for (const DetectedLine& l : lines)
        {
            HoughLine h = detail::fitCorrectedLine(l.points, refined.model);
            h.votes = l.line.votes;
            refitted.push_back(h);
        }
        std::vector<DetectedLine> again = associateEdgePoints(points, orientations, refined.model, refitted, params);
        dropInconsistentLines(again, refined.model);
        if (again.empty())
            break;
        RefinementResult next = refineDivisionNewton(again, refined.p, center, report.rMax, params);
        totalIterations += next.iterations;
        const double change = std::abs(next.p - refined.p);
        lines = std::move(again);
        refined = next;
        if (change <= kAssociationTolerance)
            break;
    }
    // E(p0) over the final lines, so that E(p0) and E(p) compare the same points (Table 4).
    refined.error0 = straightnessError(lines, model0);
    refined.iterations = totalIterations;
    refined.timeMs = detail::nowMs() - t;
    report.newton = refined;
    const RefinementResult& chosen = report.newton;
    report.timings.refine = refined.timeMs;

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
