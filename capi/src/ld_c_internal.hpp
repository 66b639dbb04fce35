// What the translation units of libld_c share: the boundary's rules (every exception turned into a
// status and the thread-local message, struct_size checks, image views, parameters, models,
// reports, result handles), so that every entry point, whichever file defines it, checks and
// reports the same way. Defined in ld_c.cpp (the boundary), ld_c_params.cpp and ld_c_estimate.cpp.
// Never installed; hidden in libld_c.so (C++ names: the version script exports ld_* C symbols only).
#ifndef LD_C_INTERNAL_HPP
#define LD_C_INTERNAL_HPP

#include "ld/ld.h"

#include <opencv2/core.hpp>
#include <opencv2/ld.hpp>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <exception>
#include <memory>
#include <new>

#if defined(__GNUC__)
#define LD_C_PRINTF(fmt, args) __attribute__((format(printf, fmt, args)))
#else
#define LD_C_PRINTF(fmt, args)
#endif

struct ld_result
{
    cv::ld::EstimationReport report;
    cv::ld::DivisionModel model;
};

namespace ld_c_internal {

//! What fail() throws: the status of the running entry point (its message is already set).
struct Failure
{
    ld_status status;
};

//! Fails the running entry point with @p status and a printf-style message (after "function: ").
[[noreturn]] LD_C_PRINTF(2, 3) void fail(ld_status status, const char* fmt, ...);
//! Sets the thread's message (after "function: ") without failing.
LD_C_PRINTF(1, 2) void setMessage(const char* fmt, ...);
//! Starts the entry point @p function: clears the thread's message and names it in the next one.
void beginCall(const char* function) noexcept;
//! The status of an OpenCV error code.
ld_status statusOfCvCode(int code);
//! The status of @p e, with the message set from its text.
ld_status statusOfCvException(const cv::Exception& e) noexcept;

//! Runs @p body as every entry point does: LD_OK, or the status of what it threw with the message
//! set; @p function names the entry point in the message. Nothing thrown leaves it.
template <class Body>
ld_status guard(const char* function, Body&& body) noexcept
{
    beginCall(function);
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
        return statusOfCvException(e);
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

inline void requireNonNull(const void* p, const char* name)
{
    if (!p)
        fail(LD_ERROR_NULL_ARGUMENT, "%s is NULL", name);
}

// ABI rule 2. The smallest accepted size is the struct's first layout; the library copies only
// what the caller has. ld_report grew (its confidence fields), ld_params too (subpixel_edges,
// refine_tolerance, then extend_strong_lenses); the others are at their first.
template <class T>
inline size_t firstLayoutSize()
{
    return sizeof(T);
}
template <>
inline size_t firstLayoutSize<ld_report>()
{
    return offsetof(ld_report, time_total_ms) + sizeof(double);
}
template <>
inline size_t firstLayoutSize<ld_params>()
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

//! Checks an output struct's struct_size and clears it, so that every failure leaves it cleared.
template <class T>
void prepareOutput(T* out, const char* name)
{
    checkStructSize(out, name);
    clearStruct(out);
}

void requireFinite(double v, const char* name);
void checkImageDims(int width, int height, const char* wname, const char* hname);

//! A caller's image as a cv::Mat over its memory, and the bytes it spans.
struct View
{
    cv::Mat mat;
    const unsigned char* begin;
    const unsigned char* end; // one past the last byte of the image
};

//! Checks a caller's image (struct_size, size, format, stride, buffer) and views it.
View viewOf(const ld_image* img, const char* name);
//! A cv::Mat over a caller's image, checked as ld_estimate checks its input (float samples too).
cv::Mat estimationImage(const ld_image* image, const char* name);
//! The parameters of an estimate: the defaults when @p params is NULL, validated as ld_estimate does.
cv::ld::EstimationParams estimationParams(const ld_params* params);

//! A caller's model, checked (struct_size, finite values).
cv::ld::DivisionModel readModel(const ld_model* model, const char* name);
//! Writes a model (with its p) / a report into a caller's struct, no further than its struct_size.
void storeModel(ld_model* out, const cv::ld::DivisionModel& model, double p);
void storeReport(ld_report* out, const cv::ld::EstimationReport& report, const cv::ld::DivisionModel* model);

/** A new handle of type T, filled by @p fill, handed to the caller through @p out; deleted instead
when @p out is NULL, and when @p fill throws (the exception goes on). */
template <class T, class Fill> void handOver(T** out, Fill&& fill)
{
    std::unique_ptr<T> handle(new T());
    fill(*handle);
    if (out)
        *out = handle.release();
}

//! A result handle holding @p report and @p model (released with ld_result_destroy).
ld_result* newResult(const cv::ld::EstimationReport& report, const cv::ld::DivisionModel& model);

} // namespace ld_c_internal

#endif
