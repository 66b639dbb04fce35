// Single-image estimation and its results: ld_estimate, the report and model it writes, and the
// ld_result handle's accessors (ld_result_*: lines, their points, the score curve, warnings),
// which the joint estimate's per-image results (ld_c_io.cpp) share.
#include "ld/ld.h"
#include "ld_c_internal.hpp"

#include <opencv2/core.hpp>
#include <opencv2/ld.hpp>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <vector>

using namespace ld_c_internal;

namespace {

// Finite float samples beyond ~1e19 still overflow the gradient norm to infinity, which the core's
// edge detector does not survive (found by fuzzing); 1e18 leaves a margin.
constexpr double kMaxFloatSample = 1e18;

const cv::ld::DetectedLine& lineAt(const ld_result* result, size_t index)
{
    requireNonNull(result, "result");
    const size_t n = result->report.lines.size();
    if (index >= n)
        fail(LD_ERROR_OUT_OF_RANGE, "index %zu is out of range: the result has %zu lines", index, n);
    return result->report.lines[index];
}

} // namespace

namespace ld_c_internal {

cv::Mat estimationImage(const ld_image* image, const char* name)
{
    const View v = viewOf(image, name);
    if (v.mat.depth() == CV_32F && !cv::checkRange(v.mat, true, nullptr, -kMaxFloatSample, kMaxFloatSample))
        fail(LD_ERROR_INVALID_ARGUMENT, "%s holds float samples that are NaN or infinite or of magnitude above %g; "
                                        "clean or rescale the image", name, kMaxFloatSample);
    return v.mat;
}

void storeReport(ld_report* out, const cv::ld::EstimationReport& r, const cv::ld::DivisionModel* model)
{
    ld_report v;
    std::memset(&v, 0, sizeof v);
    v.struct_size = sizeof v;
    v.width = r.imageSize.width;
    v.height = r.imageSize.height;
    v.lines_found = r.linesFound ? 1 : 0;
    v.r_max = r.rMax;
    v.p0 = r.p0;
    v.p = r.p;
    v.k1 = r.k1;
    const cv::Point2d c = model ? model->center : cv::ld::imageCenter(r.imageSize);
    v.cx = c.x;
    v.cy = c.y;
    v.error0 = r.error0;
    v.error = r.error;
    v.num_edge_points = r.numEdgePoints;
    v.num_lines = r.numLines;
    v.num_points = r.numPoints;
    // The solver that produced the model: Ceres for REFINE_CERES and the extended models.
    const cv::ld::RefinementResult& by = r.refinedBy == cv::ld::REFINE_CERES ? r.ceres : r.newton;
    v.iterations = by.iterations;
    v.converged = by.converged ? 1 : 0;
    v.refined_by = r.refinedBy;
    v.fitted_model = r.fittedModel;
    v.p_std = r.pStd;
    v.corner_px = r.cornerStd;
    v.reach = r.evidence.reach;
    v.line_agreement = r.evidence.lineAgreement;
    v.line_spread_p = r.evidence.lineSpreadP;
    v.peak_prominence = r.evidence.peakProminence;
    v.p_searched_min = r.evidence.pSearchedMin;
    v.p_searched_max = r.evidence.pSearchedMax;
    v.at_range_end = r.evidence.atRangeEnd ? 1 : 0;
    v.reliable = r.reliable ? 1 : 0;
    v.center_std_x = r.centerStd.x;
    v.center_std_y = r.centerStd.y;
    v.k2_std = r.k2Std;
    v.kappa = r.kappa;
    v.kappa_std = r.kappaStd;
    v.image_circle_radius = r.imageCircleRadius;
    v.search_radius = r.searchRadius;
    v.image_px = r.imageStd;
    v.working_width = r.workingSize.width;
    v.working_height = r.workingSize.height;
    v.time_edges_ms = r.timings.edges;
    v.time_hough_ms = r.timings.hough;
    v.time_association_ms = r.timings.association;
    v.time_refine_ms = r.timings.refine;
    v.time_total_ms = r.timings.total;
    writeStruct(out, v);
}

ld_result* newResult(const cv::ld::EstimationReport& report, const cv::ld::DivisionModel& model)
{
    ld_result* r = new ld_result();
    r->report = report;
    r->model = model;
    return r;
}

} // namespace ld_c_internal

extern "C" {

LD_API ld_status ld_estimate(const ld_image* image, const ld_params* params, ld_model* model, ld_report* report,
                             ld_result** result)
{
    if (result)
        *result = nullptr;
    return guard("ld_estimate", [&] {
        // Outputs first, so that every failure leaves them cleared.
        if (model)
            prepareOutput(model, "model");
        if (report)
            prepareOutput(report, "report");
        const cv::Mat pixels = estimationImage(image, "image");
        const cv::ld::EstimationParams ep = estimationParams(params);

        handOver(result, [&](ld_result& r) {
            try
            {
                r.model = cv::ld::estimateDivisionModel(pixels, ep, &r.report);
            }
            catch (const cv::Exception& e)
            {
                if (e.code == cv::Error::StsObjectNotFound && report)
                    storeReport(report, r.report, nullptr);
                throw;
            }
            if (model)
                storeModel(model, r.model, r.report.p);
            if (report)
                storeReport(report, r.report, &r.model);
        });
    });
}

LD_API void ld_result_destroy(ld_result* result) { delete result; }

LD_API ld_status ld_result_model(const ld_result* result, ld_model* model)
{
    return guard("ld_result_model", [&] {
        prepareOutput(model, "model");
        requireNonNull(result, "result");
        storeModel(model, result->model, result->report.p);
    });
}

LD_API ld_status ld_result_report(const ld_result* result, ld_report* report)
{
    return guard("ld_result_report", [&] {
        prepareOutput(report, "report");
        requireNonNull(result, "result");
        storeReport(report, result->report, &result->model);
    });
}

LD_API ld_status ld_result_line_count(const ld_result* result, size_t* count)
{
    return guard("ld_result_line_count", [&] {
        requireNonNull(count, "count");
        *count = 0;
        requireNonNull(result, "result");
        *count = result->report.lines.size();
    });
}

LD_API ld_status ld_result_line(const ld_result* result, size_t index, double* angle, double* distance, double* votes,
                                size_t* num_points)
{
    return guard("ld_result_line", [&] {
        const cv::ld::DetectedLine& l = lineAt(result, index);
        if (angle)
            *angle = l.line.angle;
        if (distance)
            *distance = l.line.distance;
        if (votes)
            *votes = l.line.votes;
        if (num_points)
            *num_points = l.points.size();
    });
}

LD_API ld_status ld_result_line_points(const ld_result* result, size_t index, double* xy, size_t capacity,
                                       size_t* count)
{
    return guard("ld_result_line_points", [&] {
        requireNonNull(count, "count");
        *count = 0;
        const cv::ld::DetectedLine& l = lineAt(result, index);
        const size_t n = l.points.size();
        *count = n;
        if (!xy)
            return;
        if (capacity < n)
            fail(LD_ERROR_BUFFER_TOO_SMALL, "capacity (%zu points) is smaller than line %zu's %zu points", capacity,
                 index, n);
        for (size_t i = 0; i < n; ++i)
        {
            xy[2 * i] = l.points[i].x;
            xy[2 * i + 1] = l.points[i].y;
        }
    });
}

LD_API ld_status ld_result_line_points_ptr(const ld_result* result, size_t index, const float** xy, size_t* count)
{
    return guard("ld_result_line_points_ptr", [&] {
        requireNonNull(xy, "xy");
        requireNonNull(count, "count");
        *xy = nullptr;
        *count = 0;
        const cv::ld::DetectedLine& l = lineAt(result, index);
        static_assert(sizeof(cv::Point2f) == 2 * sizeof(float), "Point2f must be two packed floats");
        *xy = l.points.empty() ? nullptr : &l.points[0].x;
        *count = l.points.size();
    });
}

LD_API ld_status ld_result_scores(const ld_result* result, double* p_values, double* scores, size_t capacity,
                                  size_t* count)
{
    return guard("ld_result_scores", [&] {
        requireNonNull(count, "count");
        *count = 0;
        requireNonNull(result, "result");
        const std::vector<double>& pv = result->report.pValues;
        const std::vector<double>& sc = result->report.houghScores;
        const size_t n = std::min(pv.size(), sc.size());
        *count = n;
        if ((p_values || scores) && capacity < n)
            fail(LD_ERROR_BUFFER_TOO_SMALL, "capacity (%zu) is smaller than the %zu values of the score curve",
                 capacity, n);
        if (p_values && n)
            std::memcpy(p_values, pv.data(), n * sizeof(double));
        if (scores && n)
            std::memcpy(scores, sc.data(), n * sizeof(double));
    });
}

LD_API ld_status ld_result_scores_ptr(const ld_result* result, const double** p_values, const double** scores,
                                      size_t* count)
{
    return guard("ld_result_scores_ptr", [&] {
        requireNonNull(count, "count");
        *count = 0;
        if (p_values)
            *p_values = nullptr;
        if (scores)
            *scores = nullptr;
        requireNonNull(result, "result");
        const std::vector<double>& pv = result->report.pValues;
        const std::vector<double>& sc = result->report.houghScores;
        const size_t n = std::min(pv.size(), sc.size());
        *count = n;
        if (p_values && n)
            *p_values = pv.data();
        if (scores && n)
            *scores = sc.data();
    });
}

LD_API ld_status ld_result_warning_count(const ld_result* result, size_t* count)
{
    return guard("ld_result_warning_count", [&] {
        requireNonNull(count, "count");
        *count = 0;
        requireNonNull(result, "result");
        *count = result->report.warnings.size();
    });
}

LD_API ld_status ld_result_warning(const ld_result* result, size_t index, const char** text)
{
    return guard("ld_result_warning", [&] {
        requireNonNull(text, "text");
        *text = nullptr;
        requireNonNull(result, "result");
        const size_t n = result->report.warnings.size();
        if (index >= n)
            fail(LD_ERROR_OUT_OF_RANGE, "index %zu is out of range: the result has %zu warnings", index, n);
        *text = result->report.warnings[index].c_str();
    });
}

} // extern "C"
