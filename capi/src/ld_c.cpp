// The boundary of the flat C API (ld.h) over cv::ld: the thread-local message and the statuses
// that guard() (ld_c_internal.hpp) turns every exception into, the checks of images and models
// that every entry point shares, and the entry points of the status, the version and the model.
// The other entry points live in a file each by job: ld_c_params.cpp, ld_c_estimate.cpp,
// ld_c_undistort.cpp, ld_c_points.cpp and ld_c_io.cpp.
#include "ld/ld.h"
#include "ld_c_internal.hpp"

#include <opencv2/core.hpp>
#include <opencv2/ld.hpp>

#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstddef>
#include <cstring>
#include <string>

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

void vsetMessage(const char* fmt, va_list args)
{
    int n = std::snprintf(t_message, kMessageCapacity, "%s: ", t_function);
    if (n < 0 || (size_t)n >= kMessageCapacity)
        n = 0;
    std::vsnprintf(t_message + n, kMessageCapacity - (size_t)n, fmt, args);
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

} // namespace

namespace ld_c_internal {

void fail(ld_status status, const char* fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    vsetMessage(fmt, args);
    va_end(args);
    throw Failure{ status };
}

void setMessage(const char* fmt, ...)
{
    va_list args;
    va_start(args, fmt);
    vsetMessage(fmt, args);
    va_end(args);
}

void beginCall(const char* function) noexcept
{
    t_function = function;
    t_message[0] = '\0';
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

ld_status statusOfCvException(const cv::Exception& e) noexcept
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

void requireFinite(double v, const char* name)
{
    if (!std::isfinite(v))
        fail(LD_ERROR_INVALID_ARGUMENT, "%s must be finite, got %g", name, v);
}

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

cv::ld::DivisionModel readModel(const ld_model* m, const char* name)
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

void storeModel(ld_model* out, const cv::ld::DivisionModel& m, double p)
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

} // namespace ld_c_internal

using namespace ld_c_internal;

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

LD_API ld_status ld_model_from_p(double p, int width, int height, ld_model* model)
{
    return guard("ld_model_from_p", [&] {
        prepareOutput(model, "model");
        requireFinite(p, "p");
        if (!(p > -0.5))
            fail(LD_ERROR_OUT_OF_RANGE, "p must be > -0.5 (Equation 8: otherwise the model is not one-to-one), got %g",
                 p);
        checkImageDims(width, height, "width", "height");
        const cv::ld::DivisionModel m = cv::ld::DivisionModel::fromP(p, cv::Size(width, height));
        storeModel(model, m, p);
    });
}

} // extern "C"
