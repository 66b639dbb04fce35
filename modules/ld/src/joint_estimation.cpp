// One division model from several images of the same camera, built from the public stage
// functions (edges, Hough, association, refinement) with the images pooled.
#include "precomp.hpp"
#include "refinement_rounds.hpp"

namespace cv {
namespace ld {

namespace {

// The constants and the line-rejection rule are those of estimateDivisionModel
// (refinement_rounds.hpp), so that a joint estimate of one image is that image's estimate.

//! One image's share of the estimate.
struct ImageData
{
    std::vector<Point2f> points;
    std::vector<float> orientations;
    HoughResult hough;
    std::vector<DetectedLine> lines;
};

[[noreturn]] void noLinesFound(const char* why)
{
    CV_Error_(Error::StsObjectNotFound, ("no lines found: %s", why));
}

/** Drops, over the lines of all images together, those far less straight than the others at
@p model (see estimation.cpp: two edges on one Hough line, or a curved edge, would pull p). One
median for all images: a line is judged against every line of the camera, not just its image's. */
void dropInconsistentLines(std::vector<ImageData>& data, const DivisionModel& model)
{
    std::vector<double> all;
    std::vector<std::vector<double>> residual(data.size());
    for (size_t i = 0; i < data.size(); ++i)
        for (const DetectedLine& l : data[i].lines)
        {
            residual[i].push_back(straightnessError({ l }, model));
            all.push_back(residual[i].back());
        }
    if (all.size() < 3)
        return;
    std::nth_element(all.begin(), all.begin() + all.size() / 2, all.end());
    const double limit = std::max(detail::kOutlierFactor * all[all.size() / 2], detail::kStraightEnough);
    for (size_t i = 0; i < data.size(); ++i)
    {
        std::vector<DetectedLine> kept;
        for (size_t j = 0; j < data[i].lines.size(); ++j)
            if (residual[i][j] <= limit)
                kept.push_back(std::move(data[i].lines[j]));
        data[i].lines = std::move(kept);
    }
}

std::vector<DetectedLine> pooled(const std::vector<ImageData>& data)
{
    std::vector<DetectedLine> all;
    for (const ImageData& d : data)
        all.insert(all.end(), d.lines.begin(), d.lines.end());
    return all;
}

std::vector<Mat> readImages(InputArrayOfArrays images)
{
    const _InputArray::KindFlag kind = images.kind();
    if (kind != _InputArray::STD_VECTOR_MAT && kind != _InputArray::STD_ARRAY_MAT &&
        kind != _InputArray::STD_VECTOR_UMAT && kind != _InputArray::STD_VECTOR_CUDA_GPU_MAT)
        CV_Error(Error::StsBadArg, "images must be an array of images (e.g. std::vector<cv::Mat>)");
    const int n = (int)images.total();
    if (n == 0)
        CV_Error(Error::StsBadArg, "images is empty: a joint estimate needs at least one image");
    std::vector<Mat> out(n);
    for (int i = 0; i < n; ++i)
    {
        out[i] = images.getMat(i);
        if (out[i].empty())
            CV_Error_(Error::StsBadArg, ("image %d of the joint estimate is empty", i));
        if (out[i].size() != out[0].size())
            CV_Error_(Error::StsBadSize, ("all images of a joint estimate must have the same size: image 0 is %dx%d, "
                                          "image %d is %dx%d",
                                          out[0].cols, out[0].rows, i, out[i].cols, out[i].rows));
    }
    return out;
}

} // namespace

DivisionModel estimateDivisionModelJoint(InputArrayOfArrays imagesIn, const EstimationParams& paramsIn,
                                         JointEstimationReport* reportOut)
{
    const double tStart = detail::nowMs();
    paramsIn.validate();
    if (paramsIn.model != MODEL_K1)
        CV_Error(Error::StsNotImplemented, "the joint estimate fits the one-parameter model only (model = k1)");
    if (!haveCeresRefinement() && paramsIn.refineMethod != REFINE_NEWTON)
        CV_Error(Error::StsNotImplemented, "the Ceres refinement (refine = ceres or both) needs Ceres, and this build "
                                           "of ld has none: use refine = newton");
    EstimationParams params = paramsIn;
    params.fastSearch = false;

    const std::vector<Mat> images = readImages(imagesIn);
    const size_t n = images.size();
    JointEstimationReport localReport;
    JointEstimationReport& report = reportOut ? *reportOut : localReport;
    report = JointEstimationReport();
    EstimationReport& joint = report.joint;
    report.images.resize(n);

    const Size size = images[0].size();
    const Point2d center = imageCenter(size);
    const double rMax = maxRadius(size, center);
    joint.imageSize = size;
    joint.rMax = rMax;

    // Stage 1, and the Hough curve of each image.
    std::vector<ImageData> data(n);
    for (size_t i = 0; i < n; ++i)
    {
        EstimationReport& r = report.images[i];
        r.imageSize = size;
        r.rMax = rMax;
        double t = detail::nowMs();
        try
        {
            detectOrientedEdges(images[i], data[i].points, data[i].orientations, params.cannySigma, params.cannyLow,
                                params.cannyHigh, noArray(), params.subpixelEdges);
        }
        catch (const cv::Exception& e)
        {
            CV_Error_(e.code, ("image %d of the joint estimate: %s", (int)i, e.err.c_str()));
        }
        r.timings.edges = detail::nowMs() - t;
        r.numEdgePoints = (int)data[i].points.size();
        joint.numEdgePoints += r.numEdgePoints;
        joint.timings.edges += r.timings.edges;

        t = detail::nowMs();
        if (!data[i].points.empty())
        {
            data[i].hough = houghDivisionLines(data[i].points, data[i].orientations, size, params);
            r.p0 = data[i].hough.p0;
            r.pValues = data[i].hough.pValues;
            r.houghScores = data[i].hough.scores;
        }
        joint.timings.hough += detail::nowMs() - t;
    }
    if (joint.numEdgePoints == 0)
        noLinesFound("no image has edges (are they uniform?)");

    // Stage 2: p0 of the summed curve. Every image votes on the same grid (same parameters), so
    // the curves add up entry by entry.
    for (const ImageData& d : data)
        if (!d.hough.pValues.empty())
        {
            joint.pValues = d.hough.pValues;
            break;
        }
    joint.houghScores.assign(joint.pValues.size(), 0.0);
    for (const ImageData& d : data)
        for (size_t k = 0; k < d.hough.scores.size() && k < joint.houghScores.size(); ++k)
            joint.houghScores[k] += d.hough.scores[k];
    const size_t best =
        (size_t)(std::max_element(joint.houghScores.begin(), joint.houghScores.end()) - joint.houghScores.begin());
    const double p0 = joint.pValues[best];
    joint.p0 = p0;

    double t = detail::nowMs();
    const DivisionModel model0 = DivisionModel::fromPWithCenter(p0, center, rMax);
    std::vector<detail::AssociationInput> edges;
    edges.reserve(n);
    for (size_t i = 0; i < n; ++i)
        edges.emplace_back(data[i].points, data[i].orientations);
    for (size_t i = 0; i < n; ++i)
    {
        ImageData& d = data[i];
        if (d.points.empty())
            continue;
        std::vector<HoughLine> atP0 = d.hough.lines;
        if (std::abs(d.hough.p0 - p0) > 1e-12)
            houghScoreAtP(d.points, d.orientations, size, p0, params, atP0);
        d.lines = detail::associate(edges[i], model0, atP0, params);
    }
    joint.timings.association = detail::nowMs() - t;
    if (pooled(data).empty())
        noLinesFound("no image has a line with enough aligned edge points to stand out from chance");

    // Stage 3 on all lines together, alternated with re-association per image (estimation.cpp
    // says why: points associated at the grid value p0 pull p back towards it).
    t = detail::nowMs();
    const bool withCeres = params.refineMethod == REFINE_CERES;
    auto refine = [&](const std::vector<DetectedLine>& ls, double pStart) {
        return withCeres ? refineDivisionCeres(ls, pStart, center, rMax, params)
                         : refineDivisionNewton(ls, pStart, center, rMax, params);
    };
    double lastStart = p0;
    RefinementResult refined = refine(pooled(data), p0);
    int totalIterations = refined.iterations;
    for (int round = 0; round < detail::kMaxAssociationRounds; ++round)
    {
        std::vector<ImageData> again(n);
        for (size_t i = 0; i < n; ++i)
        {
            if (data[i].lines.empty())
                continue;
            again[i].lines = detail::associate(edges[i], refined.model, detail::refittedLines(data[i].lines, refined.model), params);
        }
        dropInconsistentLines(again, refined.model);
        const std::vector<DetectedLine> all = pooled(again);
        if (all.empty())
            break;
        const double pStart = refined.p;
        RefinementResult next = refine(all, pStart);
        totalIterations += next.iterations;
        const double change = std::abs(next.p - refined.p);
        for (size_t i = 0; i < n; ++i)
            data[i].lines = std::move(again[i].lines);
        refined = next;
        lastStart = pStart;
        if (change <= detail::kAssociationTolerance)
            break;
    }
    std::vector<DetectedLine> all = pooled(data);
    refined.error0 = straightnessError(all, model0);
    refined.iterations = totalIterations;
    refined.timeMs = detail::nowMs() - t;
    (withCeres ? joint.ceres : joint.newton) = refined;
    if (params.refineMethod == REFINE_BOTH)
    {
        joint.ceres = refineDivisionCeres(all, lastStart, center, rMax, params);
        joint.ceres.error0 = refined.error0;
        const RefinementComparison c = compareRefinements(joint.newton, joint.ceres, params.crossCheckTolerance);
        if (!c.agree)
            joint.warnings.push_back(format("Newton and Ceres disagree: p = %.9g (Newton) vs %.9g (Ceres), "
                                            "|difference| %.3g > cross-check tolerance %.3g",
                                            joint.newton.p, joint.ceres.p, std::abs(c.dp),
                                            params.crossCheckTolerance));
    }
    if (!refined.converged)
        joint.warnings.push_back(format("the %s refinement stopped at max-iterations (%d) before converging",
                                        withCeres ? "Ceres" : "Newton", params.maxIterations));
    joint.timings.refine = detail::nowMs() - t;

    const double maxShift = std::max(detail::kMaxRefineShift, 3.0 * params.pStep);
    joint.p = refined.p;
    if (refined.p < detail::kFoldMargin - 0.5 || refined.p > params.pMax + detail::kBeyondRange || std::abs(refined.p - p0) > maxShift)
        noLinesFound("the detected edges are not straight lines under one distortion (the refinement ran away from "
                     "the Hough estimate or to the edge of the valid range of p)");

    const DivisionModel& model = refined.model;
    joint.k1 = model.k1;
    joint.error0 = refined.error0;
    joint.error = refined.error;
    for (size_t i = 0; i < n; ++i)
    {
        EstimationReport& r = report.images[i];
        for (DetectedLine& l : data[i].lines)
        {
            const double votes = l.line.votes;
            l.line = detail::fitCorrectedLine(l.points, model);
            l.line.votes = votes;
            r.numPoints += (int)l.points.size();
        }
        r.p = refined.p;
        r.k1 = model.k1;
        r.numLines = (int)data[i].lines.size();
        r.linesFound = r.numLines > 0;
        r.error0 = r.linesFound ? straightnessError(data[i].lines, model0) : 0.0;
        r.error = r.linesFound ? straightnessError(data[i].lines, model) : 0.0;
        joint.numLines += r.numLines;
        joint.numPoints += r.numPoints;
        for (const DetectedLine& l : data[i].lines)
        {
            joint.lines.push_back(l);
            report.lineImage.push_back((int)i);
        }
        r.lines = std::move(data[i].lines);
    }
    joint.linesFound = true;
    joint.timings.total = detail::nowMs() - tStart;
    return model;
}

DivisionModel estimateDivisionModelJoint(InputArrayOfArrays images, const EstimationParams& params,
                                         JointEstimationReport& report)
{
    return estimateDivisionModelJoint(images, params, &report);
}

} // namespace ld
} // namespace cv
