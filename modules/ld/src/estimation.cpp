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
    detectOrientedEdges(image, points, orientations, params.cannySigma, params.cannyLow, params.cannyHigh);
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

    // Stage 3
    t = detail::nowMs();
    report.newton = refineDivisionNewton(lines, hough.p0, center, report.rMax, params);
    const RefinementResult& chosen = report.newton;
    report.timings.refine = detail::nowMs() - t;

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
