// The flat C API (ld.h) over cv::ld. Every entry point runs its body inside guard(), which turns
// every exception into a status and a thread-local message: nothing thrown may reach a C caller.
#include "ld/ld.h"
#include "ld_c_internal.hpp"
#include "ld_c_param_field.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ld.hpp>

// The core's table of parameters (modules/ld/src, private to this project, not installed; the
// target ld_private_headers): ld_params' fields and their copies to and from
// cv::ld::EstimationParams are generated from it.
#include "params_table.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstddef>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <type_traits>
#include <vector>

struct ld_result
{
    cv::ld::EstimationReport report;
    cv::ld::DivisionModel model;
};

struct ld_undistorter
{
    cv::Size inSize, outSize;
    cv::Mat map1, map2;
    int interpolation = cv::INTER_LINEAR;
    double borderValue = 0.0;
};

namespace {

// A fixed buffer, not std::string: reporting an out-of-memory error must not allocate, and a
// trivially destructible thread_local needs no TLS destructor in a dlopen'ed library.
constexpr size_t kMessageCapacity = 1024;
thread_local char t_message[kMessageCapacity];
thread_local const char* t_function = "ld";

// Both caps bound the memory a call may take (the maps cost up to 14 bytes per output pixel);
// they exceed any camera sensor and match the core's 1e9-pixel limit for estimation.
constexpr int kMaxSide = 1 << 20;
constexpr double kMaxPixels = 1073741824.0; // 2^30
constexpr double kMaxFloatSample = 1e18;

#if defined(__GNUC__)
#define LD_C_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define LD_C_PRINTF(fmt, args)
#endif

struct Failure
{
    ld_status status;
};

void vsetMessage(const char* fmt, va_list args)
{
    int n = std::snprintf(t_message, kMessageCapacity, "%s: ", t_function);
    if (n < 0 || (size_t)n >= kMessageCapacity)
        n = 0;
    std::vsnprintf(t_message + n, kMessageCapacity - (size_t)n, fmt, args);
}

[[noreturn]] LD_C_PRINTF(2, 3) void fail(ld_status status, const char* fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    vsetMessage(fmt, args);
    va_end(args);
    throw Failure{ status };
}

LD_C_PRINTF(1, 2) void setMessage(const char* fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    vsetMessage(fmt, args);
    va_end(args);
}

ld_status statusOfCvCode(int code)
{
    switch (code)
    {
    case cv::Error::StsBadArg: return LD_ERROR_INVALID_ARGUMENT;
    case cv::Error::StsOutOfRange: return LD_ERROR_OUT_OF_RANGE;
    case cv::Error::StsBadSize: return LD_ERROR_BAD_SIZE;
    case cv::Error::StsUnsupportedFormat: return LD_ERROR_UNSUPPORTED_FORMAT;
    case cv::Error::StsObjectNotFound: return LD_ERROR_NO_LINES;
    case cv::Error::StsNotImplemented: return LD_ERROR_NOT_IMPLEMENTED;
    case cv::Error::StsNoMem: return LD_ERROR_OUT_OF_MEMORY;
    default: return LD_ERROR_INTERNAL;
    }
}

template <class Body>
ld_status guard(const char* function, Body&& body) noexcept
{
    t_function = function;
    t_message[0] = '\0';
    try
    {
        body();
        return LD_OK;
    }
    catch (const Failure& f)
    {
        return f.status;
    }
    catch (const cv::Exception& e)
    {
        const ld_status status = statusOfCvCode(e.code);
        try
        {
            const std::string& err = e.err.empty() ? std::string(e.what()) : e.err;
            if (status == LD_ERROR_INTERNAL)
                setMessage("%s (OpenCV error %d in %s)", err.c_str(), e.code, e.func.c_str());
            else
                setMessage("%s", err.c_str());
        }
        catch (...)
        {
            setMessage("OpenCV error %d", e.code);
        }
        return status;
    }
    catch (const std::bad_alloc&)
    {
        setMessage("out of memory");
        return LD_ERROR_OUT_OF_MEMORY;
    }
    catch (const std::exception& e)
    {
        setMessage("internal error: %s", e.what());
        return LD_ERROR_INTERNAL;
    }
    catch (...)
    {
        setMessage("internal error: unknown exception");
        return LD_ERROR_INTERNAL;
    }
}

template <class T>
void requireNonNull(const T* p, const char* name)
{
    if (!p)
        fail(LD_ERROR_NULL_ARGUMENT, "%s is NULL", name);
}

// ABI rule 2. The smallest accepted size is the struct's first layout; the library copies only
// what the caller has. ld_report grew (its confidence fields), ld_params too (subpixel_edges,
// refine_tolerance); the others are at their first.
template <class T>
size_t firstLayoutSize()
{
    return sizeof(T);
}
template <>
size_t firstLayoutSize<ld_report>()
{
    return offsetof(ld_report, time_total_ms) + sizeof(double);
}
template <>
size_t firstLayoutSize<ld_params>()
{
    return offsetof(ld_params, cross_check_tolerance) + sizeof(double);
}

template <class T>
void checkStructSize(const T* s, const char* name)
{
    requireNonNull(s, name);
    const size_t kMin = firstLayoutSize<T>();
    if (s->struct_size < kMin || s->struct_size > sizeof(T))
        fail(LD_ERROR_STRUCT_SIZE, "%s->struct_size is %zu; this library (%d.%d.%d) takes %zu", name, s->struct_size,
             LD_VERSION_MAJOR, LD_VERSION_MINOR, LD_VERSION_PATCH, sizeof(T));
}

//! Copies a caller's input struct over the defaults in @p out (fields past its size keep them).
template <class T>
void readStruct(const T* in, const char* name, T& out)
{
    checkStructSize(in, name);
    const size_t keep = out.struct_size;
    std::memcpy(&out, in, std::min(in->struct_size, sizeof(T)));
    out.struct_size = keep;
}

//! Writes @p value into a caller's output struct, no further than its struct_size.
template <class T>
void writeStruct(T* out, const T& value)
{
    const size_t size = out->struct_size;
    std::memcpy(out, &value, std::min(size, sizeof(T)));
    out->struct_size = size;
}

//! Resets a caller's output struct to zeros (its defaults) once its size is known to be good.
template <class T>
void clearStruct(T* out)
{
    T zero;
    std::memset(&zero, 0, sizeof zero);
    zero.struct_size = sizeof(T);
    writeStruct(out, zero);
}

void requireFinite(double v, const char* name)
{
    if (!std::isfinite(v))
        fail(LD_ERROR_INVALID_ARGUMENT, "%s must be finite, got %g", name, v);
}

int cvDepth(int depth)
{
    switch (depth)
    {
    case LD_DEPTH_8U: return CV_8U;
    case LD_DEPTH_16U: return CV_16U;
    default: return CV_32F;
    }
}

size_t sampleBytes(int depth) { return depth == LD_DEPTH_8U ? 1 : depth == LD_DEPTH_16U ? 2 : 4; }

void checkImageDims(int width, int height, const char* wname, const char* hname)
{
    if (width <= 0)
        fail(LD_ERROR_BAD_SIZE, "%s must be > 0, got %d", wname, width);
    if (height <= 0)
        fail(LD_ERROR_BAD_SIZE, "%s must be > 0, got %d", hname, height);
    if (width > kMaxSide || height > kMaxSide || (double)width * height > kMaxPixels)
        fail(LD_ERROR_BAD_SIZE, "%s x %s (%d x %d) exceeds the limits of ld (at most %d per side and 2^30 pixels)",
             wname, hname, width, height, kMaxSide);
}

struct View
{
    cv::Mat mat;
    const unsigned char* begin;
    const unsigned char* end; // one past the last byte of the image
};

// Everything a view could get wrong is caught here, before OpenCV sees the memory: OpenCV would
// assert on some of it and read out of bounds on the rest.
View viewOf(const ld_image* img, const char* name)
{
    checkStructSize(img, name);
    char w[64], h[64];
    std::snprintf(w, sizeof w, "%s->width", name);
    std::snprintf(h, sizeof h, "%s->height", name);
    checkImageDims(img->width, img->height, w, h);
    if (img->channels != 1 && img->channels != 3 && img->channels != 4)
        fail(LD_ERROR_UNSUPPORTED_FORMAT, "%s->channels must be 1 (gray), 3 (BGR) or 4 (BGRA), got %d", name,
             img->channels);
    if (img->depth != LD_DEPTH_8U && img->depth != LD_DEPTH_16U && img->depth != LD_DEPTH_32F)
        fail(LD_ERROR_UNSUPPORTED_FORMAT, "%s->depth must be LD_DEPTH_8U, LD_DEPTH_16U or LD_DEPTH_32F, got %d", name,
             img->depth);
    if (!img->data)
        fail(LD_ERROR_NULL_ARGUMENT, "%s->data is NULL", name);
    const size_t sample = sampleBytes(img->depth);
    const size_t row = (size_t)img->width * (size_t)img->channels * sample;
    if (img->stride < 0)
        fail(LD_ERROR_BAD_SIZE, "%s->stride must not be negative, got %td", name, img->stride);
    const size_t stride = (size_t)img->stride;
    if (stride < row)
        fail(LD_ERROR_BAD_SIZE, "%s->stride (%zu bytes) is smaller than a row (%d pixels x %d channels x %zu bytes = %zu)",
             name, stride, img->width, img->channels, sample, row);
    if (stride % sample != 0)
        fail(LD_ERROR_BAD_SIZE, "%s->stride (%zu bytes) must be a multiple of the sample size (%zu bytes)", name, stride,
             sample);
    if ((uintptr_t)img->data % sample != 0)
        fail(LD_ERROR_INVALID_ARGUMENT, "%s->data must be aligned to the sample size (%zu bytes)", name, sample);
    size_t needed = 0;
    if (__builtin_mul_overflow(stride, (size_t)(img->height - 1), &needed) ||
        __builtin_add_overflow(needed, row, &needed))
        fail(LD_ERROR_BAD_SIZE, "%s->stride x %s->height overflows the address space", name, name);
    if (img->size < needed)
        fail(LD_ERROR_BUFFER_TOO_SMALL,
             "%s->size (%zu bytes) is smaller than the image needs (stride x (height - 1) + row = %zu bytes)", name,
             img->size, needed);
    const unsigned char* begin = static_cast<const unsigned char*>(img->data);
    if ((uintptr_t)begin > UINTPTR_MAX - needed)
        fail(LD_ERROR_INVALID_ARGUMENT, "%s->data + %s->size wraps around the address space", name, name);
    View v;
    v.mat = cv::Mat(img->height, img->width, CV_MAKETYPE(cvDepth(img->depth), img->channels), img->data, stride);
    v.begin = begin;
    v.end = begin + needed;
    return v;
}

// ---- parameters: every field of ld_params is a row of the core's table (params_table.hpp) ----

struct CField
{
    const char* name;
    size_t offset;
    int type; // a cv::ld::ParamType
};
typedef double CTypeDOUBLE;
typedef int CTypeINT;
typedef int CTypeBOOL;
typedef int CTypeENUM;
// A row whose C field ld.h lacks, or declares with another type, does not compile.
#define LD_C_FIELD(stage, type, field, flag, cField, ...)                                                              \
    { #cField, offsetof(ld_params, cField), cv::ld::PARAM_TYPE_##type },
const CField kCFields[] = { LD_PARAMS_TABLE(LD_C_FIELD) };
#undef LD_C_FIELD
#define LD_C_FIELD_TYPE(stage, type, field, flag, cField, ...)                                                         \
    static_assert(std::is_same<decltype(ld_params::cField), CType##type>::value,                                      \
                  "ld_params::" #cField " has the wrong type");
LD_PARAMS_TABLE(LD_C_FIELD_TYPE)
#undef LD_C_FIELD_TYPE
constexpr size_t kParamCount = sizeof kCFields / sizeof kCFields[0];
static_assert((int)LD_PARAM_DOUBLE == (int)cv::ld::PARAM_TYPE_DOUBLE &&
                  (int)LD_PARAM_INT == (int)cv::ld::PARAM_TYPE_INT &&
                  (int)LD_PARAM_BOOL == (int)cv::ld::PARAM_TYPE_BOOL &&
                  (int)LD_PARAM_ENUM == (int)cv::ld::PARAM_TYPE_ENUM,
              "ld_param_type and cv::ld::ParamType");
static_assert((int)LD_STAGE_EDGES == (int)cv::ld::PARAM_STAGE_EDGES &&
                  (int)LD_STAGE_HOUGH == (int)cv::ld::PARAM_STAGE_HOUGH &&
                  (int)LD_STAGE_REFINEMENT == (int)cv::ld::PARAM_STAGE_REFINEMENT,
              "ld_param_stage and cv::ld::ParamStage");

double fieldValue(const ld_params& p, const CField& f)
{
    return ld_c_internal::paramField(p, f.offset, f.type == cv::ld::PARAM_TYPE_DOUBLE);
}

void setField(ld_params& p, const CField& f, double value)
{
    ld_c_internal::setParamField(p, f.offset, f.type == cv::ld::PARAM_TYPE_DOUBLE, value);
}

//! The core's parameters of a caller's (complete) ld_params, validated: a bad one fails naming its field.
cv::ld::EstimationParams toCore(const ld_params& p)
{
    cv::ld::EstimationParams e;
    for (size_t i = 0; i < kParamCount; ++i)
    {
        const double v = fieldValue(p, kCFields[i]);
        if (kCFields[i].type == cv::ld::PARAM_TYPE_BOOL && v != 0 && v != 1)
            fail(LD_ERROR_INVALID_ARGUMENT, "params->%s must be 0 or 1, got %d", kCFields[i].name, (int)v);
        cv::ld::setParam(e, i, v);
    }
    cv::String bad, message;
    int code = 0;
    if (!cv::ld::validateParams(e, &bad, &message, &code))
    {
        const int i = cv::ld::findParam(bad);
        fail(statusOfCvCode(code), "params->%s: %s", i >= 0 ? kCFields[i].name : bad.c_str(), message.c_str());
    }
    return e;
}

ld_params defaultParams()
{
    const cv::ld::EstimationParams e;
    ld_params p;
    std::memset(&p, 0, sizeof p);
    p.struct_size = sizeof p;
    for (size_t i = 0; i < kParamCount; ++i)
        setField(p, kCFields[i], cv::ld::getParam(e, i));
    return p;
}

ld_undistort_options defaultOptions()
{
    ld_undistort_options o;
    std::memset(&o, 0, sizeof o);
    o.struct_size = sizeof o;
    o.alpha = -1.0;
    o.output_width = 0;
    o.output_height = 0;
    o.interpolation = LD_INTERP_LINEAR;
    o.border_value = 0.0;
    o.fov_deg = cv::ld::kDefaultFovDeg;
    return o;
}

cv::ld::DivisionModel modelOf(const ld_model* m, const char* name)
{
    ld_model in;
    std::memset(&in, 0, sizeof in);
    in.struct_size = sizeof in;
    readStruct(m, name, in);
    char field[64];
    const struct { double v; const char* f; } values[] = { { in.k1, "k1" }, { in.k2, "k2" }, { in.cx, "cx" },
                                                          { in.cy, "cy" } };
    for (const auto& v : values)
    {
        std::snprintf(field, sizeof field, "%s->%s", name, v.f);
        requireFinite(v.v, field);
    }
    return cv::ld::DivisionModel(in.k1, cv::Point2d(in.cx, in.cy), in.k2);
}

void writeModel(ld_model* out, const cv::ld::DivisionModel& m, double p)
{
    ld_model v;
    std::memset(&v, 0, sizeof v);
    v.struct_size = sizeof v;
    v.k1 = m.k1;
    v.k2 = m.k2;
    v.cx = m.center.x;
    v.cy = m.center.y;
    v.p = p;
    writeStruct(out, v);
}

void writeReport(ld_report* out, const cv::ld::EstimationReport& r, const cv::ld::DivisionModel* model)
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
    v.time_edges_ms = r.timings.edges;
    v.time_hough_ms = r.timings.hough;
    v.time_association_ms = r.timings.association;
    v.time_refine_ms = r.timings.refine;
    v.time_total_ms = r.timings.total;
    writeStruct(out, v);
}

const cv::ld::DetectedLine& lineAt(const ld_result* result, size_t index)
{
    requireNonNull(result, "result");
    const size_t n = result->report.lines.size();
    if (index >= n)
        fail(LD_ERROR_OUT_OF_RANGE, "index %zu is out of range: the result has %zu lines", index, n);
    return result->report.lines[index];
}

struct Framing
{
    double alpha;
    double fovDeg;
    cv::Size outSize;
    int interpolation;
    double border;
};

Framing framingOf(const ld_undistort_options* options, cv::Size inSize)
{
    ld_undistort_options o = defaultOptions();
    if (options)
        readStruct(options, "options", o);
    requireFinite(o.alpha, "options->alpha");
    if (o.alpha > 1.0)
        fail(LD_ERROR_OUT_OF_RANGE, "options->alpha must be negative (the model's framing) or in [0, 1], got %g",
             o.alpha);
    if (o.output_width < 0 || o.output_height < 0)
        fail(LD_ERROR_BAD_SIZE, "options->output_width and options->output_height must be >= 0 (0: the input's), got "
                                "%d x %d", o.output_width, o.output_height);
    requireFinite(o.fov_deg, "options->fov_deg");
    if (o.fov_deg == 0.0)
        o.fov_deg = cv::ld::kDefaultFovDeg;
    if (!(o.fov_deg > 0.0 && o.fov_deg < 180.0))
        fail(LD_ERROR_OUT_OF_RANGE, "options->fov_deg must be in (0, 180) degrees (0: the default, 120), got %g",
             o.fov_deg);
    Framing f;
    f.alpha = o.alpha;
    f.fovDeg = o.fov_deg;
    f.outSize = cv::Size(o.output_width ? o.output_width : inSize.width,
                         o.output_height ? o.output_height : inSize.height);
    checkImageDims(f.outSize.width, f.outSize.height, "options->output_width", "options->output_height");
    if (o.interpolation != LD_INTERP_NEAREST && o.interpolation != LD_INTERP_LINEAR &&
        o.interpolation != LD_INTERP_CUBIC && o.interpolation != LD_INTERP_LANCZOS4)
        fail(LD_ERROR_INVALID_ARGUMENT,
             "options->interpolation must be LD_INTERP_NEAREST, _LINEAR, _CUBIC or _LANCZOS4, got %d", o.interpolation);
    f.interpolation = o.interpolation;
    requireFinite(o.border_value, "options->border_value");
    f.border = o.border_value;
    return f;
}

ld_undistorter* makeUndistorter(const cv::ld::DivisionModel& model, cv::Size inSize, const Framing& f)
{
    ld_undistorter* u = new ld_undistorter();
    try
    {
        u->inSize = inSize;
        u->outSize = f.outSize;
        u->interpolation = f.interpolation;
        u->borderValue = f.border;
        // remap turns float maps into 16-bit fixed point for every interpolation but nearest, so
        // converting once here gives the same pixels faster and in less memory. Nearest rounds
        // float maps but truncates fixed ones, and fixed coordinates stop at 32767.
        const bool fixed = f.interpolation != LD_INTERP_NEAREST && inSize.width < 32000 && inSize.height < 32000;
        // A circular fisheye has no border to frame by: its field of view frames it.
        const bool circular = cv::ld::singularRadius(model) <= cv::ld::maxRadius(inSize, model.center);
        const cv::Matx33d framing = circular ? cv::ld::getUndistortedFramingFov(model, inSize, f.fovDeg, f.outSize)
                                             : cv::ld::getUndistortedFraming(model, inSize, f.alpha, f.outSize);
        cv::ld::initUndistortDivisionMapWithFraming(model, inSize, framing, f.outSize, fixed ? CV_16SC2 : CV_32FC1,
                                                    u->map1, u->map2);
    }
    catch (...)
    {
        delete u;
        throw;
    }
    return u;
}

void checkPair(const ld_image* src, const ld_image* dst, const View& s, const View& d, cv::Size expectIn,
               cv::Size expectOut)
{
    if (src->channels != dst->channels || src->depth != dst->depth)
        fail(LD_ERROR_UNSUPPORTED_FORMAT,
             "dst (%d channels, depth %d) must have the format of src (%d channels, depth %d)", dst->channels,
             dst->depth, src->channels, src->depth);
    if (s.mat.size() != expectIn)
        fail(LD_ERROR_BAD_SIZE, "src is %d x %d but the undistorter was made for %d x %d", s.mat.cols, s.mat.rows,
             expectIn.width, expectIn.height);
    if (d.mat.size() != expectOut)
        fail(LD_ERROR_BAD_SIZE, "dst is %d x %d but the output is %d x %d", d.mat.cols, d.mat.rows, expectOut.width,
             expectOut.height);
}

void apply(const ld_undistorter& u, View s, View& d)
{
    // remap reads the source while it writes the destination: overlapping memory needs a copy.
    if (s.begin < d.end && d.begin < s.end)
        s.mat = s.mat.clone();
    unsigned char* const expected = d.mat.data;
    cv::remap(s.mat, d.mat, u.map1, u.map2, u.interpolation, cv::BORDER_CONSTANT, cv::Scalar::all(u.borderValue));
    if (d.mat.data != expected)
        fail(LD_ERROR_INTERNAL, "the corrected image was not written into dst");
}

enum class PointMap { Undistort, Distort };

void mapPoints(const ld_model* model, const double* src, double* dst, size_t count, PointMap how)
{
    const cv::ld::DivisionModel m = modelOf(model, "model");
    if (count == 0)
        return;
    requireNonNull(src, "src");
    requireNonNull(dst, "dst");
    if (count > SIZE_MAX / (2 * sizeof(double)))
        fail(LD_ERROR_OUT_OF_RANGE, "count (%zu) is larger than any array of points", count);
    // cv::Mat counts rows in int: go through huge arrays in chunks.
    const size_t chunk = (size_t)1 << 30;
    for (size_t done = 0; done < count; done += chunk)
    {
        const int n = (int)std::min(chunk, count - done);
        const cv::Mat in(n, 1, CV_64FC2, const_cast<double*>(src + 2 * done));
        cv::Mat out(n, 1, CV_64FC2, dst + 2 * done);
        if (how == PointMap::Undistort)
            cv::ld::undistortPointsDivision(in, out, m);
        else
            cv::ld::distortPointsDivision(in, out, m);
        if (out.data != (uchar*)(dst + 2 * done))
            fail(LD_ERROR_INTERNAL, "the points were not written into dst");
    }
}

} // namespace

extern "C" {

LD_API const char* ld_status_string(ld_status status)
{
    switch (status)
    {
    case LD_OK: return "LD_OK";
    case LD_ERROR_NULL_ARGUMENT: return "LD_ERROR_NULL_ARGUMENT";
    case LD_ERROR_INVALID_ARGUMENT: return "LD_ERROR_INVALID_ARGUMENT";
    case LD_ERROR_OUT_OF_RANGE: return "LD_ERROR_OUT_OF_RANGE";
    case LD_ERROR_BAD_SIZE: return "LD_ERROR_BAD_SIZE";
    case LD_ERROR_UNSUPPORTED_FORMAT: return "LD_ERROR_UNSUPPORTED_FORMAT";
    case LD_ERROR_NO_LINES: return "LD_ERROR_NO_LINES";
    case LD_ERROR_NOT_IMPLEMENTED: return "LD_ERROR_NOT_IMPLEMENTED";
    case LD_ERROR_STRUCT_SIZE: return "LD_ERROR_STRUCT_SIZE";
    case LD_ERROR_BUFFER_TOO_SMALL: return "LD_ERROR_BUFFER_TOO_SMALL";
    case LD_ERROR_OUT_OF_MEMORY: return "LD_ERROR_OUT_OF_MEMORY";
    case LD_ERROR_INTERNAL: return "LD_ERROR_INTERNAL";
    }
    return "LD_STATUS_UNKNOWN";
}

LD_API const char* ld_last_error_message(void) { return t_message; }

LD_API int ld_version(void) { return LD_VERSION; }

LD_API ld_status ld_params_init(ld_params* params)
{
    return guard("ld_params_init", [&] {
        checkStructSize(params, "params");
        writeStruct(params, defaultParams());
    });
}

LD_API size_t ld_param_count(void) { return kParamCount; }

LD_API ld_status ld_param_describe(size_t index, ld_param_info* info)
{
    return guard("ld_param_describe", [&] {
        checkStructSize(info, "info");
        clearStruct(info);
        if (index >= kParamCount)
            fail(LD_ERROR_OUT_OF_RANGE, "index %zu is out of range: ld_params has %zu parameters", index, kParamCount);
        const cv::ld::ParamInfo& c = cv::ld::paramInfo(index);
        if (std::strcmp(c.cName, kCFields[index].name) != 0)
            fail(LD_ERROR_INTERNAL, "the core's parameter %zu is %s, not %s: libopencv_ld is another version", index,
                 c.cName, kCFields[index].name);
        ld_param_info v;
        std::memset(&v, 0, sizeof v);
        v.struct_size = sizeof v;
        v.name = kCFields[index].name;
        v.cli_flag = c.flag;
        v.cxx_name = c.name;
        v.offset = kCFields[index].offset;
        v.type = c.type; // ld_param_type and cv::ld::ParamType have the same values
        v.stage = c.stage;
        v.default_value = c.defaultValue;
        v.min_value = c.minValue;
        v.max_value = c.maxValue;
        v.min_exclusive = c.minExclusive ? 1 : 0;
        v.max_exclusive = c.maxExclusive ? 1 : 0;
        v.choices = c.choices;
        v.help = c.help;
        writeStruct(info, v);
    });
}

LD_API ld_status ld_undistort_options_init(ld_undistort_options* options)
{
    return guard("ld_undistort_options_init", [&] {
        checkStructSize(options, "options");
        writeStruct(options, defaultOptions());
    });
}

LD_API ld_status ld_model_from_p(double p, int width, int height, ld_model* model)
{
    return guard("ld_model_from_p", [&] {
        checkStructSize(model, "model");
        clearStruct(model);
        requireFinite(p, "p");
        if (!(p > -0.5))
            fail(LD_ERROR_OUT_OF_RANGE, "p must be > -0.5 (Equation 8: otherwise the model is not one-to-one), got %g",
                 p);
        checkImageDims(width, height, "width", "height");
        const cv::ld::DivisionModel m = cv::ld::DivisionModel::fromP(p, cv::Size(width, height));
        writeModel(model, m, p);
    });
}

LD_API ld_status ld_estimate(const ld_image* image, const ld_params* params, ld_model* model, ld_report* report,
                             ld_result** result)
{
    if (result)
        *result = nullptr;
    return guard("ld_estimate", [&] {
        // Outputs first, so that every failure leaves them cleared.
        if (model)
        {
            checkStructSize(model, "model");
            clearStruct(model);
        }
        if (report)
        {
            checkStructSize(report, "report");
            clearStruct(report);
        }
        const View v = viewOf(image, "image");
        // Finite float samples beyond ~1e19 still overflow the gradient norm to infinity, which
        // the core's edge detector does not survive (found by fuzzing); 1e18 leaves a margin.
        if (v.mat.depth() == CV_32F && !cv::checkRange(v.mat, true, nullptr, -kMaxFloatSample, kMaxFloatSample))
            fail(LD_ERROR_INVALID_ARGUMENT, "image holds float samples that are NaN or infinite or of magnitude "
                                            "above %g; clean or rescale the image", kMaxFloatSample);
        ld_params p = defaultParams();
        if (params)
            readStruct(params, "params", p);
        const cv::ld::EstimationParams ep = toCore(p);

        ld_c_internal::handOver(result, [&](ld_result& r) {
            try
            {
                r.model = cv::ld::estimateDivisionModel(v.mat, ep, &r.report);
            }
            catch (const cv::Exception& e)
            {
                if (e.code == cv::Error::StsObjectNotFound && report)
                    writeReport(report, r.report, nullptr);
                throw;
            }
            if (model)
                writeModel(model, r.model, r.report.p);
            if (report)
                writeReport(report, r.report, &r.model);
        });
    });
}

LD_API void ld_result_destroy(ld_result* result) { delete result; }

LD_API ld_status ld_result_model(const ld_result* result, ld_model* model)
{
    return guard("ld_result_model", [&] {
        checkStructSize(model, "model");
        clearStruct(model);
        requireNonNull(result, "result");
        writeModel(model, result->model, result->report.p);
    });
}

LD_API ld_status ld_result_report(const ld_result* result, ld_report* report)
{
    return guard("ld_result_report", [&] {
        checkStructSize(report, "report");
        clearStruct(report);
        requireNonNull(result, "result");
        writeReport(report, result->report, &result->model);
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

LD_API ld_status ld_undistort(const ld_image* src, const ld_image* dst, const ld_model* model,
                              const ld_undistort_options* options)
{
    return guard("ld_undistort", [&] {
        const View s = viewOf(src, "src");
        View d = viewOf(dst, "dst");
        const cv::ld::DivisionModel m = modelOf(model, "model");
        const Framing f = framingOf(options, s.mat.size());
        checkPair(src, dst, s, d, s.mat.size(), f.outSize);
        // One code path with the undistorter, so that both give the same pixels.
        ld_undistorter* u = makeUndistorter(m, s.mat.size(), f);
        try
        {
            apply(*u, s, d);
        }
        catch (...)
        {
            delete u;
            throw;
        }
        delete u;
    });
}

LD_API ld_status ld_undistorter_create(const ld_model* model, int width, int height,
                                       const ld_undistort_options* options, ld_undistorter** undistorter)
{
    if (undistorter)
        *undistorter = nullptr;
    return guard("ld_undistorter_create", [&] {
        requireNonNull(undistorter, "undistorter");
        const cv::ld::DivisionModel m = modelOf(model, "model");
        checkImageDims(width, height, "width", "height");
        const Framing f = framingOf(options, cv::Size(width, height));
        *undistorter = makeUndistorter(m, cv::Size(width, height), f);
    });
}

LD_API ld_status ld_undistorter_apply(const ld_undistorter* undistorter, const ld_image* src, const ld_image* dst)
{
    return guard("ld_undistorter_apply", [&] {
        requireNonNull(undistorter, "undistorter");
        const View s = viewOf(src, "src");
        View d = viewOf(dst, "dst");
        checkPair(src, dst, s, d, undistorter->inSize, undistorter->outSize);
        apply(*undistorter, s, d);
    });
}

LD_API ld_status ld_undistorter_size(const ld_undistorter* undistorter, int* width, int* height, int* output_width,
                                     int* output_height)
{
    return guard("ld_undistorter_size", [&] {
        requireNonNull(undistorter, "undistorter");
        if (width)
            *width = undistorter->inSize.width;
        if (height)
            *height = undistorter->inSize.height;
        if (output_width)
            *output_width = undistorter->outSize.width;
        if (output_height)
            *output_height = undistorter->outSize.height;
    });
}

LD_API void ld_undistorter_destroy(ld_undistorter* undistorter) { delete undistorter; }

LD_API ld_status ld_undistort_points(const ld_model* model, const double* src, double* dst, size_t count)
{
    return guard("ld_undistort_points", [&] { mapPoints(model, src, dst, count, PointMap::Undistort); });
}

LD_API ld_status ld_distort_points(const ld_model* model, const double* src, double* dst, size_t count)
{
    return guard("ld_distort_points", [&] { mapPoints(model, src, dst, count, PointMap::Distort); });
}

} // extern "C"

// ---- the rules above, for the other translation units of libld_c (ld_c_internal.hpp) ----------

namespace ld_c_internal {

ld_status guarded(const char* function, const std::function<void()>& body) noexcept { return guard(function, body); }

void fail(ld_status status, const char* fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    vsetMessage(fmt, args);
    va_end(args);
    throw Failure{ status };
}

void requireNonNull(const void* p, const char* name) { ::requireNonNull(p, name); }

void checkImageDims(int width, int height, const char* wname, const char* hname)
{
    ::checkImageDims(width, height, wname, hname);
}

cv::Mat estimationImage(const ld_image* image, const char* name)
{
    const View v = viewOf(image, name);
    if (v.mat.depth() == CV_32F && !cv::checkRange(v.mat, true, nullptr, -kMaxFloatSample, kMaxFloatSample))
        ::fail(LD_ERROR_INVALID_ARGUMENT, "%s holds float samples that are NaN or infinite or of magnitude above %g; "
                                          "clean or rescale the image", name, kMaxFloatSample);
    return v.mat;
}

cv::ld::EstimationParams estimationParams(const ld_params* params)
{
    ld_params p = defaultParams();
    if (params)
        readStruct(params, "params", p);
    return toCore(p);
}

cv::ld::DivisionModel readModel(const ld_model* model, const char* name) { return modelOf(model, name); }

void prepareOutput(ld_model* model, const char* name)
{
    checkStructSize(model, name);
    clearStruct(model);
}

void prepareOutput(ld_report* report, const char* name)
{
    checkStructSize(report, name);
    clearStruct(report);
}

void storeModel(ld_model* out, const cv::ld::DivisionModel& model, double p) { writeModel(out, model, p); }

void storeReport(ld_report* out, const cv::ld::EstimationReport& report, const cv::ld::DivisionModel* model)
{
    writeReport(out, report, model);
}

ld_result* newResult(const cv::ld::EstimationReport& report, const cv::ld::DivisionModel& model)
{
    ld_result* r = new ld_result();
    r->report = report;
    r->model = model;
    return r;
}

} // namespace ld_c_internal
