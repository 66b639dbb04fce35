// ld_correct --json: every key of one input's report (see cli_report.hpp).
#include "cli_output.hpp"
#include "cli_report.hpp"

#include <cstdio>
#include <fstream>
#include <limits>

namespace ld_cli {

using namespace cv;

namespace {

//! p0, E(p0), E and the counts of an estimate: the same keys for one image and for a joint estimate.
void writeEstimateFigures(JsonWriter& j, const ld::EstimationReport& rep)
{
    j.key("p0").value(rep.p0);
    j.key("error0").value(rep.error0);
    j.key("error").value(rep.error);
    j.key("num_lines").value(rep.numLines);
    j.key("num_points").value(rep.numPoints);
    j.key("num_edge_points").value(rep.numEdgePoints);
}

//! One input's object of the report: its failure, or its model, estimate, evidence and timings.
void writeResultJson(JsonWriter& j, const InputResult& r)
{
    j.beginObject();
    j.key("image").value(r.image);
    if (!r.ok)
    {
        j.key("error").value(r.failure.message);
        j.key("status").value(r.failure.status);
        if (r.size.area() > 0)
        {
            j.key("width").value(r.size.width);
            j.key("height").value(r.size.height);
        }
        if (r.estimated && r.report.numEdgePoints > 0)
            j.key("num_edge_points").value(r.report.numEdgePoints);
        j.endObject();
        return;
    }
    const ld::EstimationReport& rep = r.report;
    j.key("width").value(r.size.width);
    j.key("height").value(r.size.height);
    j.key("channels").value(r.channels);
    if (!r.cacheStatus.empty())
    {
        j.key("camera_cache").beginObject();
        j.key("status").value(r.cacheStatus);
        if (!r.cacheKey.empty())
            j.key("key").value(r.cacheKey);
        if (r.cachePhotos > 0)
            j.key("photos").value(r.cachePhotos);
        j.endObject();
    }
    if (r.exif.present)
    {
        j.key("exif").beginObject();
        j.key("make").value(r.exif.make);
        j.key("model").value(r.exif.model);
        j.key("focal_length").value(r.exif.focalLength);
        j.key("orientation").value(r.exif.orientation);
        j.endObject();
    }
    j.key("model").beginObject();
    j.key("k1").value(r.model.k1);
    j.key("k2").value(r.model.k2);
    j.key("cx").value(r.model.center.x);
    j.key("cy").value(r.model.center.y);
    j.key("p").value(r.model.pForImage(r.size)); // null for a lens with no p (kappa <= -1)
    {
        const double R = ld::maxRadius(r.size, r.model.center);
        j.key("kappa").value(r.model.k1 * R * R);
    }
    j.endObject();
    if (r.rescaledFrom.area() > 0)
        j.key("model_rescaled_from").beginArray().value(r.rescaledFrom.width).value(r.rescaledFrom.height).endArray();
    if (r.estimated)
    {
        if (r.joint)
        {
            const ld::EstimationReport& jr = r.joint->joint;
            j.key("joint").beginObject();
            j.key("num_images").value((int)r.joint->images.size());
            writeEstimateFigures(j, jr);
            j.endObject();
        }
        writeEstimateFigures(j, rep);
        j.key("refine").beginObject();
        auto refinement = [&](const char* name, const ld::RefinementResult& res) {
            j.key(name).beginObject();
            j.key("p").value(res.p);
            j.key("k1").value(res.model.k1);
            j.key("error").value(res.error);
            j.key("iterations").value(res.iterations);
            j.key("time_ms").value(res.timeMs);
            j.key("converged").value(res.converged);
            j.endObject();
        };
        // A refinement that ran made iterations (or converged at once); the other one is left at
        // its default. Which one produced the model is the report's refinedBy.
        const bool newtonRan = rep.newton.iterations > 0 || rep.newton.converged,
                   ceresRan = rep.ceres.iterations > 0 || rep.ceres.converged;
        if (newtonRan)
            refinement("newton", rep.newton);
        if (ceresRan)
            refinement("ceres", rep.ceres);
        if (newtonRan && ceresRan)
        {
            j.key("difference").beginObject();
            j.key("p").value(rep.ceres.p - rep.newton.p);
            j.key("error").value(rep.ceres.error - rep.newton.error);
            j.endObject();
        }
        j.endObject();
        j.key("refined_by").value(rep.refinedBy == ld::REFINE_CERES ? "ceres" : "newton");
        j.key("fitted_model").value(std::string(ld::distortionModelName(rep.fittedModel)));
        j.key("uncertainty").beginObject();
        j.key("p_std").value(rep.pStd);
        j.key("kappa_std").value(rep.kappaStd);
        j.key("corner_px").value(rep.cornerStd);
        j.key("image_px").value(rep.imageStd);
        j.endObject();
        // A circular fisheye: the image circle found and the disc the estimate used (p0 and the
        // Hough curve are p about its radius); null for other photos.
        if (rep.imageCircleRadius > 0)
        {
            j.key("image_circle").beginObject();
            j.key("radius").value(rep.imageCircleRadius);
            j.key("search_radius").value(rep.searchRadius);
            j.endObject();
        }
        else
            j.key("image_circle").value(std::numeric_limits<double>::quiet_NaN()); // null
        const ld::EstimationEvidence& ev = rep.evidence;
        j.key("evidence").beginObject();
        j.key("num_lines").value(rep.numLines);
        j.key("num_points").value(rep.numPoints);
        j.key("reach").value(ev.reach);
        j.key("line_agreement").value(ev.lineAgreement);
        j.key("line_spread_p").value(ev.lineSpreadP);
        j.key("peak_prominence").value(ev.peakProminence);
        j.key("p_searched").beginArray().value(ev.pSearchedMin).value(ev.pSearchedMax).endArray();
        // the radius p_searched is about: r_max, or the disc the estimate used (a circular
        // fisheye's, or the frame's inscribed disc for a full-frame fisheye beyond the reach of p)
        j.key("search_radius").value(rep.searchRadius);
        j.key("at_range_end").value(ev.atRangeEnd);
        // the size the estimate worked at (a large photo is halved: working_scale.cpp)
        j.key("working_size").beginArray().value(rep.workingSize.width).value(rep.workingSize.height).endArray();
        j.endObject();
        j.key("reliable").value(rep.reliable);
        j.key("warnings").beginArray();
        for (const String& w : rep.warnings)
            j.value(std::string(w));
        j.endArray();
        j.key("hough_scores").beginArray();
        for (size_t i = 0; i < rep.pValues.size(); ++i)
        {
            j.beginObject();
            j.key("p").value(rep.pValues[i]);
            j.key("score").value(rep.houghScores[i]);
            j.endObject();
        }
        j.endArray();
        j.key("lines").beginArray();
        for (const ld::DetectedLine& l : rep.lines)
        {
            j.beginObject();
            j.key("angle").value(l.line.angle);
            j.key("distance").value(l.line.distance);
            j.key("votes").value(l.line.votes);
            j.key("num_points").value((int)l.points.size());
            j.endObject();
        }
        j.endArray();
    }
    j.key("timings_ms").beginObject();
    j.key("read").value(r.readMs);
    j.key("edges").value(rep.timings.edges);
    j.key("hough").value(rep.timings.hough);
    j.key("association").value(rep.timings.association);
    j.key("refine").value(rep.timings.refine);
    j.key("estimate").value(r.estimateMs);
    j.key("undistort").value(r.undistortMs);
    j.key("write").value(r.writeMs);
    j.key("total").value(r.totalMs);
    j.endObject();
    j.endObject();
}

} // namespace

bool writeJsonReport(const std::string& path, const std::vector<InputResult>& results)
{
    JsonWriter j;
    const bool array = results.size() > 1;
    if (array)
        j.beginArray();
    for (const InputResult& r : results)
        writeResultJson(j, r);
    if (array)
        j.endArray();
    const std::string text = j.str() + "\n";
    if (path == "-")
    {
        std::fwrite(text.data(), 1, text.size(), stdout);
        return true;
    }
    std::ofstream f(path);
    f << text;
    if (!f)
    {
        std::fprintf(stderr, "ld_correct: cannot write the JSON report '%s'\n", path.c_str());
        return false;
    }
    return true;
}

} // namespace ld_cli
