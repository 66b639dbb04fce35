// The whole estimate (stages 1-3 of Table 1): image -> division model, with its report.
#include "precomp.hpp"
#include "improved_hough.hpp"
#include "refinement_pipeline.hpp"
#include "working_scale.hpp"
#include "ld_config.hpp"

namespace cv {
namespace ld {

EstimationReport::EstimationReport()
    : linesFound(false), rMax(0), p0(0), p(0), k1(0), kappa(0), kappaStd(0), searchRadius(0), imageCircleRadius(0),
      error0(0), error(0), numEdgePoints(0), numLines(0), numPoints(0),
      refinedBy(REFINE_NEWTON), fittedModel(MODEL_K1), pStd(0), cornerStd(0), imageStd(0), k2Std(0), reliable(false)
{
}

DivisionModel estimateDivisionModel(InputArray image, const EstimationParams& params, EstimationReport* reportOut)
{
    const double tStart = detail::nowMs();
    params.validate();
    detail::refuseWithoutCeres(params);
    EstimationReport localReport;
    EstimationReport& report = reportOut ? *reportOut : localReport;
    report = EstimationReport();

    // Stage 1
    std::vector<Point2f> points;
    std::vector<float> orientations;
    double t = detail::nowMs();
    // An 8- or 16-bit picture stored as float is read as that picture, here and by the frame tests.
    // A large photo is estimated halved (working_scale.cpp); everything up to the report is in
    // the pixels of that working size.
    const detail::WorkingScale scale(image.size(), params.reduceLargeImages);
    const Mat picture = scale.reduce(detail::pictureLevels(image));
    detectOrientedEdges(picture, points, orientations, params.cannySigma, params.cannyLow, params.cannyHigh, noArray(),
                        params.subpixelEdges);
    detail::dropFrameEdges(picture, points, orientations, params.cannySigma, params.maxAngle);
    const Size size = picture.size();
    const Point2d center = imageCenter(size);
    report.imageSize = scale.frameSize();
    report.workingSize = size;
    report.rMax = maxRadius(report.imageSize, imageCenter(report.imageSize));
    // A circular fisheye: the picture ends on its image circle. The estimate keeps the edge points
    // of the disc of kImageCircleDisc of it and measures p about the disc's radius, where the lens
    // has a p even when its singular circle lies inside the frame (frame_edges.cpp says why).
    const double circle = detail::imageCircleRadius(picture, params.cannySigma);
    report.imageCircleRadius = circle * scale.lengthScale();
    report.timings.edges = detail::nowMs() - t;
    if (points.empty())
        detail::throwNoLinesFound("the image has no edges (is it uniform?)");

    // Stages 2 and 3 on the edge points of the disc of @p searchRadius (0: the whole frame).
    struct Attempt
    {
        HoughResult hough;
        detail::Stage3Outcome out;
        std::vector<DetectedLine> lines;
        EstimationParams stage3Params;
        int numEdgePoints = 0;
    };
    bool searchedToTheTop = false; // the last attempt's search reached kMaxSearchedP
    auto attempt = [&](double searchRadius, std::vector<Point2f> pts, std::vector<float> ori) {
        Attempt a;
        if (searchRadius > 0)
            detail::keepDisc(pts, ori, center, searchRadius);
        a.numEdgePoints = (int)pts.size();
        if (pts.empty())
            detail::throwNoLinesFound("the image has no edges (is it uniform?)");
        // Stage 2
        double ts = detail::nowMs();
        const detail::HoughInput houghInput(pts, ori, size, searchRadius);
        a.hough = detail::houghDivisionLines(houghInput, params);
        auto searchOn = [&]() {
            for (EstimationParams chunk; detail::nextSearchChunk(a.hough.pValues, a.hough.p0, params, chunk);)
            {
                const double before = a.hough.p0;
                detail::mergeSearchChunk(a.hough, detail::houghDivisionLines(houghInput, chunk));
                if (a.hough.p0 == before)
                    break;
            }
        };
        searchOn();
        // A plateau that reaches the range's top: one stretch more (detail::plateauChunkAbove).
        EstimationParams plateauChunk;
        if (detail::plateauChunkAbove(a.hough.pValues, a.hough.scores, a.hough.p0, params, plateauChunk))
        {
            detail::mergeSearchChunk(a.hough, detail::houghDivisionLines(houghInput, plateauChunk));
            searchOn();
        }
        searchedToTheTop = detail::searchedToTheTop(a.hough.pValues, params);
        report.timings.hough += detail::nowMs() - ts;

        ts = detail::nowMs();
        // The cosines and sines of the orientations are the Hough input's centred normals: computed
        // once (38000 points: 1.1 ms of trigonometry serially).
        const detail::AssociationInput edges(houghInput.pts, houghInput.centered.nx, houghInput.centered.ny);
        auto associateAtP0 = [&]() {
            const DivisionModel model0 = DivisionModel::fromPWithCenter(a.hough.p0, center, houghInput.rMax);
            std::vector<DetectedLine> ls = detail::associate(edges, model0, a.hough.lines, params);
            if (ls.empty())
                detail::throwNoLinesFound("no line has enough aligned edge points to stand out from chance "
                                          "(min-length, significance and extent tests)");
            return ls;
        };
        std::vector<DetectedLine> lines = associateAtP0();
        report.timings.association += detail::nowMs() - ts;

        /* A fisheye seen through a disc (a circular fisheye's, or the frame's inscribed disc for a
        full-frame lens beyond the division model of the whole frame, below) is fitted with k2 and
        the centre (MODEL_K1K2_CENTER) where the model asked for is the paper's one-parameter model:
        no division model is a fisheye's projection, and one parameter cannot follow it from the
        axis to the rim (lines at 30 and at 75 degrees want kappas 10 % apart), so its estimates
        scatter at about two floors; the second term follows it (measured on rendered equidistant
        lenses, doc/accuracy.md: medians 1.2-2.3 px against 2.8-3.6). The paper's method does not
        cover such lenses; for every lens it does cover, MODEL_K1 stays MODEL_K1. A fit that runs
        off falls back to the one-parameter model and says so, as for any extended model. */
        a.stage3Params = params;
        if (searchRadius > 0 && params.model == MODEL_K1 && haveCeresRefinement())
            a.stage3Params.model = MODEL_K1K2_CENTER;
        // Stage 3 (refinement_pipeline.cpp): the estimate of one image is the joint estimate of it.
        ts = detail::nowMs();
        auto stage3 = [&](std::vector<DetectedLine> ls, double p, bool searchFurther, bool restart) {
            std::vector<detail::ImageLines> images(1);
            images[0].edges = &edges;
            images[0].lines = std::move(ls);
            const Vec2d searched(a.hough.pValues.front(), a.hough.pValues.back());
            detail::Stage3Outcome o =
                detail::refineStage3(images, p, size, searched, a.stage3Params, searchRadius, searchFurther, restart);
            o.imageCircleRadius = circle;
            return std::make_pair(std::move(o), std::move(images[0].lines));
        };
        // Stage 3 from another start, with the Hough lines of that value of p (no search beyond the
        // range, no restart: its lines are final).
        auto runFrom = [&](double start) {
            std::vector<HoughLine> atStart;
            detail::scoreAtP(houghInput, start, params, atStart);
            std::vector<DetectedLine> ls = detail::associate(
                edges, DivisionModel::fromPWithCenter(start, center, houghInput.rMax), atStart, params);
            if (ls.empty())
                detail::throwNoLinesFound("no line at this start");
            return stage3(std::move(ls), start, false, false);
        };
        auto outcome = stage3(std::move(lines), a.hough.p0, true, true);
        while (std::isfinite(outcome.first.searchFurtherTo))
        {   // the lines want a p beyond the searched range: search up to there, and start again, until
            // the range reaches its top (each pass grows it; if the best p0 stays, the same lines run
            // away again: "no lines found")
            detail::extendSearchTo(a.hough, houghInput, params, outcome.first.searchFurtherTo);
            searchedToTheTop = detail::searchedToTheTop(a.hough.pValues, params);
            outcome = stage3(associateAtP0(), a.hough.p0, !searchedToTheTop, true);
        }
        if (std::isfinite(outcome.first.ranAwayTo))
        {   // the lines of the peak ran away inside the range: once more from where they went
            String note;
            const double start =
                detail::restartAfterRunaway(outcome.first, a.hough.pValues, a.hough.scores, a.hough.p0, note);
            outcome = runFrom(start);
            outcome.first.warnings.push_back(note);
            a.hough.p0 = start;
        }
        // A flat score curve: stage 3 from its other peaks too, and the lines choose (flatCurveStarts).
        const std::vector<double> others =
            detail::flatCurveStarts(a.hough.pValues, a.hough.scores, a.hough.coarseScores, a.hough.p0, params);
        if (!others.empty())
        {
            std::vector<detail::Stage3Outcome> runs;
            std::vector<std::vector<DetectedLine>> runLines;
            std::vector<double> ran{ a.hough.p0 };
            runs.push_back(std::move(outcome.first));
            runLines.push_back(std::move(outcome.second));
            const size_t chosen = detail::runFromFlatCurveStarts(runs, ran, others, [&](double start) {
                auto run = runFrom(start);
                runLines.push_back(std::move(run.second));
                return std::move(run.first);
            });
            a.hough.p0 = ran[chosen];
            outcome = std::make_pair(std::move(runs[chosen]), std::move(runLines[chosen]));
        }
        report.timings.refine += detail::nowMs() - ts;
        a.out = std::move(outcome.first);
        a.lines = std::move(outcome.second);
        return a;
    };

    report.timings.hough = report.timings.association = report.timings.refine = 0;
    double searchRadius = circle > 0 ? detail::kImageCircleDisc * circle : 0.0;
    Attempt a;
    try
    {
        a = attempt(searchRadius, points, orientations);
    }
    catch (const cv::Exception& e)
    {
        /* A full-frame fisheye beyond 180 degrees: its best division model of the whole frame has
        its singular circle inside the frame's corners (kappa < -1 about r_max), which no p
        expresses, so the search climbs to its top (p = kMaxSearchedP, kappa = -0.95) and the lines
        still want more. About the radius of the frame's inscribed disc, half the short side (0.6
        r_max on a 4:3 frame, where kappa is 0.36 of its value about r_max), the same lens has a p:
        the estimate starts again there, as for a circular fisheye's disc. Only that failure is
        retried: a photo without lines still says "no lines found". */
        if (e.code != Error::StsObjectNotFound || circle > 0 || !searchedToTheTop)
            throw;
        searchRadius = detail::inscribedDiscRadius(size);
        a = attempt(searchRadius, points, orientations);
    }
    report.numEdgePoints = a.numEdgePoints;
    report.p0 = a.hough.p0;
    report.pValues = a.hough.pValues;
    report.houghScores = a.hough.scores;
    detail::Stage3Outcome& out = a.out;
    scale.toFrame(out);
    report.lines = std::move(a.lines);
    scale.toFrame(report.lines);
    report.evidence.peakProminence = detail::peakProminence(a.hough.scores, a.hough.coarseScores);
    detail::fillReport(report, out, a.stage3Params, scale.factor());
    if (circle > 0)
        report.warnings.push_back(detail::imageCircleNote(report, out.chosen.model));
    else if (searchRadius > 0)
        report.warnings.push_back(detail::inscribedDiscNote(report, out.chosen.model));
    if (scale.reduced())
        report.warnings.push_back(scale.note());
    report.timings.total = detail::nowMs() - tStart;
    return out.chosen.model;
}

DivisionModel estimateDivisionModel(InputArray image, const EstimationParams& params, EstimationReport& report)
{
    return estimateDivisionModel(image, params, &report);
}

} // namespace ld
} // namespace cv
