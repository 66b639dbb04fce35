// One division model from several images of the same camera, built from the public stage
// functions (edges, Hough, association, refinement) with the images pooled.
#include "precomp.hpp"
#include "improved_hough.hpp"
#include "refinement_pipeline.hpp"
#include "working_scale.hpp"

#include <memory>

namespace cv {
namespace ld {

namespace {

//! One image's share of the estimate.
struct ImageData
{
    std::vector<Point2f> points;
    std::vector<float> orientations;
    //! The Hough stage's prepared input (centred points, their normals' cosines and sines), shared
    //! with the association as one image's estimate shares it.
    std::unique_ptr<detail::HoughInput> input;
    HoughResult hough;
    //! The N best lines of every p of hough.pValues (the vote is exhaustive): the lines at the
    //! joint p0 come from here, not from voting that p again.
    std::vector<std::vector<HoughLine>> linesAtP;
    double imageCircle = 0; //!< a circular fisheye's image circle in this photo (0: none)
};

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
    detail::refuseWithoutCeres(paramsIn);
    EstimationParams params = paramsIn;
    params.fastSearch = false;

    const std::vector<Mat> images = readImages(imagesIn);
    const size_t n = images.size();
    JointEstimationReport localReport;
    JointEstimationReport& report = reportOut ? *reportOut : localReport;
    report = JointEstimationReport();
    EstimationReport& joint = report.joint;
    report.images.resize(n);

    // Large photos are estimated halved (working_scale.cpp), as one photo is: everything up to
    // the report is in the pixels of that working size.
    const detail::WorkingScale scale(images[0].size(), params.reduceLargeImages);
    const Size size = scale.workingSize();
    const Point2d center = imageCenter(size);
    const double rMax = maxRadius(size, center);
    const Size frame = scale.frameSize();
    const double frameRMax = maxRadius(frame, imageCenter(frame));
    joint.imageSize = frame;
    joint.workingSize = size;
    joint.rMax = frameRMax;

    // Stage 1, and the Hough curve of each image.
    std::vector<ImageData> data(n);
    for (size_t i = 0; i < n; ++i)
    {
        EstimationReport& r = report.images[i];
        r.imageSize = frame;
        r.workingSize = size;
        r.rMax = frameRMax;
        double t = detail::nowMs();
        // An 8- or 16-bit picture stored as float is read as that picture (estimation.cpp).
        const Mat picture = scale.reduce(detail::pictureLevels(images[i]));
        try
        {
            detectOrientedEdges(picture, data[i].points, data[i].orientations, params.cannySigma, params.cannyLow,
                                params.cannyHigh, noArray(), params.subpixelEdges);
            detail::dropFrameEdges(picture, data[i].points, data[i].orientations, params.cannySigma,
                                   params.maxAngle);
        }
        catch (const cv::Exception& e)
        {
            CV_Error_(e.code, ("image %d of the joint estimate: %s", (int)i, e.err.c_str()));
        }
        data[i].imageCircle = detail::imageCircleRadius(picture, params.cannySigma);
        r.timings.edges = detail::nowMs() - t;
    }
    /* A circular fisheye (estimation.cpp): the photos of one camera share its image circle, so the
    disc is one for all, from the median of the circles found; it applies when at least half the
    photos show the circle (the others may be dark where the surround meets the picture). */
    std::vector<double> circles;
    for (const ImageData& d : data)
        if (d.imageCircle > 0)
            circles.push_back(d.imageCircle);
    double circle = 0;
    if (!circles.empty() && 2 * circles.size() >= n)
    {
        std::nth_element(circles.begin(), circles.begin() + circles.size() / 2, circles.end());
        circle = circles[circles.size() / 2];
    }
    // Stages 2 and 3 on the edge points of the disc of @p searchRadius (0: the whole frame).
    // stage 1's points, kept whole for a second attempt in another disc
    std::vector<std::vector<Point2f>> stage1Points(n);
    std::vector<std::vector<float>> stage1Orientations(n);
    for (size_t i = 0; i < n; ++i)
    {
        stage1Points[i] = data[i].points;
        stage1Orientations[i] = data[i].orientations;
    }
    double p0 = 0;
    double prominence = 0; // of the summed curve, its gaps filled (coarseSum below)
    std::vector<detail::AssociationInput> edges;
    std::vector<detail::ImageLines> lines;
    bool searchedToTheTop = false; // the last attempt searched up to kMaxSearchedP
    EstimationParams stage3Params = params;
    auto attempt = [&](double searchRadius) {
        joint.numEdgePoints = 0;
        joint.timings.edges = 0;
        for (size_t i = 0; i < n; ++i)
        {
            EstimationReport& r = report.images[i];
            data[i].points = stage1Points[i];
            data[i].orientations = stage1Orientations[i];
            data[i].input.reset();
            data[i].hough = HoughResult();
            data[i].linesAtP.clear();
            if (searchRadius > 0)
                detail::keepDisc(data[i].points, data[i].orientations, center, searchRadius);
            r.imageCircleRadius = data[i].imageCircle;
            r.searchRadius = searchRadius > 0 ? searchRadius : rMax;
            r.numEdgePoints = (int)data[i].points.size();
            joint.numEdgePoints += r.numEdgePoints;
            joint.timings.edges += r.timings.edges;

            double t = detail::nowMs();
            if (!data[i].points.empty())
            {
                data[i].input.reset(new detail::HoughInput(data[i].points, data[i].orientations, size, searchRadius));
                data[i].hough = detail::houghDivisionLines(*data[i].input, params, &data[i].linesAtP);
                r.p0 = data[i].hough.p0;
                r.pValues = data[i].hough.pValues;
                r.houghScores = data[i].hough.scores;
            }
            joint.timings.hough += detail::nowMs() - t;
        }
        if (joint.numEdgePoints == 0)
            detail::throwNoLinesFound("no image has edges (are they uniform?)");

        // Stage 2: p0 of the summed curve. Every image votes on the same grid (same parameters), so
        // the curves add up entry by entry; the grid grows while the sum's best is at one of its ends,
        // as one image's does (detail::nextSearchChunk).
        p0 = 0;
        auto sumCurves = [&]() {
            joint.pValues.clear();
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
            const size_t best = (size_t)(std::max_element(joint.houghScores.begin(), joint.houghScores.end()) -
                                         joint.houghScores.begin());
            p0 = joint.pValues[best];
        };
        sumCurves();
        /* The summed curve's gaps (values an image's coarse-to-fine search left unscored) filled as
        one image's are (peakProminence): each image's full score where it has one, else its coarse
        pass's estimate; NaN where an image has neither. */
        auto coarseSum = [&]() {
            std::vector<double> sum(joint.pValues.size(), 0.0);
            for (const ImageData& d : data)
            {
                if (d.hough.pValues.empty())
                    continue;
                for (size_t k = 0; k < sum.size(); ++k)
                {
                    const double full = k < d.hough.scores.size() ? d.hough.scores[k] : NAN;
                    const double coarse = k < d.hough.coarseScores.size() ? d.hough.coarseScores[k] : NAN;
                    sum[k] += std::isfinite(full) ? full : coarse;
                }
            }
            return sum;
        };
        double t = detail::nowMs();
        // Every image votes on one more stretch of the grid, and the curves are summed again.
        auto addChunk = [&](const EstimationParams& chunk) {
            for (size_t i = 0; i < n; ++i)
                if (!data[i].points.empty())
                {
                    std::vector<std::vector<HoughLine>> chunkLines;
                    const HoughResult more = detail::houghDivisionLines(*data[i].input, chunk, &chunkLines);
                    const bool above = more.pValues.front() > data[i].hough.pValues.back();
                    detail::mergeSearchChunk(data[i].hough, more);
                    data[i].linesAtP.insert(above ? data[i].linesAtP.end() : data[i].linesAtP.begin(),
                                            chunkLines.begin(), chunkLines.end());
                    report.images[i].p0 = data[i].hough.p0;
                    report.images[i].pValues = data[i].hough.pValues;
                    report.images[i].houghScores = data[i].hough.scores;
                }
            sumCurves();
        };
        auto searchOn = [&]() {
            for (EstimationParams chunk; detail::nextSearchChunk(joint.pValues, p0, params, chunk);)
            {
                const double before = p0;
                addChunk(chunk);
                if (p0 == before)
                    break;
            }
        };
        searchOn();
        // A plateau of the summed curve that reaches the range's top: one stretch more.
        EstimationParams plateauChunk;
        if (detail::plateauChunkAbove(joint.pValues, joint.houghScores, p0, params, plateauChunk))
        {
            addChunk(plateauChunk);
            searchOn();
        }
        joint.timings.hough += detail::nowMs() - t;
        joint.p0 = p0;

        t = detail::nowMs();
        edges.clear();
        edges.reserve(n);
        for (size_t i = 0; i < n; ++i)
        {
            if (data[i].input)
                edges.emplace_back(data[i].input->pts, data[i].input->centered.nx, data[i].input->centered.ny);
            else
                edges.emplace_back(std::vector<Point2f>(), std::vector<float>(), std::vector<float>());
        }
        lines.assign(n, detail::ImageLines());
        auto associateAtP0 = [&]() {
            const DivisionModel model0 =
                DivisionModel::fromPWithCenter(p0, center, searchRadius > 0 ? searchRadius : rMax);
            size_t total = 0;
            for (size_t i = 0; i < n; ++i)
            {
                ImageData& d = data[i];
                lines[i].edges = &edges[i];
                lines[i].lines.clear();
                if (d.points.empty())
                    continue;
                // Every image voted on the same grid: the joint p0 is one of its values.
                std::vector<HoughLine> atP0 = d.hough.lines;
                for (size_t k = 0; k < d.hough.pValues.size(); ++k)
                    if (std::abs(d.hough.pValues[k] - p0) < 1e-9 && k < d.linesAtP.size())
                        atP0 = d.linesAtP[k];
                lines[i].lines = detail::associate(edges[i], model0, atP0, params);
                total += lines[i].lines.size();
            }
            if (total == 0)
                detail::throwNoLinesFound("no image has a line with enough aligned edge points to stand out from chance");
        };
        associateAtP0();
        joint.timings.association = detail::nowMs() - t;

        // Stage 3 on all lines together (refinement_pipeline.cpp), the same pipeline as one image's.
        t = detail::nowMs();
        /* Several photos' lines cover the frame, so the second term and the centre of a strong barrel
        lens are determined where one photo's are less often: stage 3 fits them when the
        one-parameter model cannot follow the lens (kStrongBarrelKappa), and k2 about the image
        centre for any other lens (kSecondTermPhotos), and keeps them when they are determined and
        predict the other photos' lines better (measured, doc/accuracy.md). One image is the
        estimate of that image. */
        // A fisheye seen through a disc is fitted with k2 and the centre, as one image's estimate
        // fits it (estimation.cpp says why).
        stage3Params = params;
        if (searchRadius > 0 && params.model == MODEL_K1 && haveCeresRefinement())
            stage3Params.model = MODEL_K1K2_CENTER;
        searchedToTheTop = detail::searchedToTheTop(joint.pValues, params);
        detail::Stage3Outcome out = detail::refineStage3(lines, p0, size, Vec2d(joint.pValues.front(), joint.pValues.back()),
                                                         stage3Params, searchRadius, !searchedToTheTop, true);
        while (std::isfinite(out.searchFurtherTo))
        {   // the lines want a p beyond the searched range: search up to there, and start again, as
            // estimateDivisionModel does (detail::extendSearchTo), until the range reaches its top
            EstimationParams chunk;
            if (detail::searchChunkUpTo(joint.pValues, out.searchFurtherTo, params, chunk))
                addChunk(chunk);
            searchOn();
            joint.p0 = p0;
            searchedToTheTop = detail::searchedToTheTop(joint.pValues, params);
            associateAtP0();
            out = detail::refineStage3(lines, p0, size, Vec2d(joint.pValues.front(), joint.pValues.back()),
                                       stage3Params, searchRadius, !searchedToTheTop, true);
        }
        if (std::isfinite(out.ranAwayTo))
        {   // the lines of the peak ran away inside the range: once more from where they went, as
            // estimateDivisionModel does (detail::restartAfterRunaway)
            String note;
            const double start = detail::restartAfterRunaway(out, joint.pValues, joint.houghScores, p0, note);
            p0 = joint.p0 = start;
            associateAtP0();
            out = detail::refineStage3(lines, p0, size, Vec2d(joint.pValues.front(), joint.pValues.back()), stage3Params,
                                       searchRadius, false);
            out.warnings.push_back(note);
        }
        // A flat score curve: stage 3 from its other peaks too, and the lines choose, as for one
        // image (detail::flatCurveStarts).
        const std::vector<double> filled = coarseSum();
        prominence = detail::peakProminence(joint.houghScores, filled);
        const std::vector<double> others = detail::flatCurveStarts(joint.pValues, joint.houghScores, filled, p0, params);
        if (!others.empty())
        {
            std::vector<detail::Stage3Outcome> runs;
            std::vector<std::vector<detail::ImageLines>> runLines;
            std::vector<double> ran{ p0 };
            runs.push_back(std::move(out));
            runLines.push_back(lines);
            const size_t chosen = detail::runFromFlatCurveStarts(runs, ran, others, [&](double start) {
                p0 = start;
                associateAtP0();
                detail::Stage3Outcome run = detail::refineStage3(
                    lines, p0, size, Vec2d(joint.pValues.front(), joint.pValues.back()), stage3Params, searchRadius, false);
                runLines.push_back(lines);
                return run;
            });
            p0 = joint.p0 = ran[chosen];
            lines = std::move(runLines[chosen]);
            out = std::move(runs[chosen]);
        }
        joint.timings.refine = detail::nowMs() - t;
        return out;
    };

    double searchRadius = circle > 0 ? detail::kImageCircleDisc * circle : 0.0;
    detail::Stage3Outcome out;
    try
    {
        out = attempt(searchRadius);
    }
    catch (const cv::Exception& e)
    {
        // A full-frame fisheye beyond the reach of p, as estimateDivisionModel retries it: the
        // frame's inscribed disc (estimation.cpp says why).
        if (e.code != Error::StsObjectNotFound || circle > 0 || !searchedToTheTop)
            throw;
        searchRadius = detail::inscribedDiscRadius(size);
        out = attempt(searchRadius);
    }
    out.imageCircleRadius = circle;
    const DivisionModel model0 = DivisionModel::fromPWithCenter(p0, center, searchRadius > 0 ? searchRadius : rMax);
    const double pixelArea = scale.lengthScale() * scale.lengthScale(); // E in px^2 of the photo
    for (size_t i = 0; i < n; ++i)
    {
        EstimationReport& r = report.images[i];
        r.p = out.chosen.p;
        r.numLines = (int)lines[i].lines.size();
        r.linesFound = r.numLines > 0;
        r.error0 = r.linesFound ? pixelArea * straightnessError(lines[i].lines, model0) : 0.0;
        r.error = r.linesFound ? pixelArea * straightnessError(lines[i].lines, out.chosen.model) : 0.0;
        scale.toFrame(lines[i].lines);
        r.searchRadius = searchRadius > 0 ? searchRadius * scale.lengthScale() : frameRMax;
        r.imageCircleRadius = data[i].imageCircle * scale.lengthScale();
        for (const DetectedLine& l : lines[i].lines)
        {
            r.numPoints += (int)l.points.size();
            joint.lines.push_back(l);
            report.lineImage.push_back((int)i);
        }
        r.lines = std::move(lines[i].lines);
    }
    scale.toFrame(out);
    const DivisionModel& model = out.chosen.model;
    for (EstimationReport& r : report.images)
        r.k1 = model.k1;
    joint.evidence.peakProminence = prominence;
    detail::fillReport(joint, out, stage3Params, scale.factor());
    if (circle > 0)
        joint.warnings.push_back(detail::imageCircleNote(joint, model));
    else if (searchRadius > 0)
        joint.warnings.push_back(detail::inscribedDiscNote(joint, model));
    if (scale.reduced())
        joint.warnings.push_back(scale.note());
    for (EstimationReport& r : report.images)
    {   // the frame's figures, as the joint report has them (p NaN where the lens has none)
        r.p = joint.p;
        r.kappa = joint.kappa;
    }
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
