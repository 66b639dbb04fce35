// Undistortion: the options (ld_undistort_options_init), the framing they choose, the remap
// tables of an ld_undistorter (ld_undistorter_*) and the one-shot ld_undistort, which goes through
// the same undistorter so that both give the same pixels.
#include "ld/ld.h"
#include "ld_c_internal.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ld.hpp>

#include <cstring>

struct ld_undistorter
{
    cv::Size inSize, outSize;
    cv::Mat map1, map2;
    int interpolation = cv::INTER_LINEAR;
    double borderValue = 0.0;
};

using namespace ld_c_internal;

namespace {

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
        // A circular fisheye has no border to frame by: fov_deg frames it.
        cv::ld::initUndistortDivisionMap(model, inSize, fixed ? CV_16SC2 : CV_32FC1, u->map1, u->map2, f.alpha,
                                         f.outSize, f.fovDeg);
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

} // namespace

extern "C" {

LD_API ld_status ld_undistort_options_init(ld_undistort_options* options)
{
    return guard("ld_undistort_options_init", [&] {
        checkStructSize(options, "options");
        writeStruct(options, defaultOptions());
    });
}

LD_API ld_status ld_undistort(const ld_image* src, const ld_image* dst, const ld_model* model,
                              const ld_undistort_options* options)
{
    return guard("ld_undistort", [&] {
        const View s = viewOf(src, "src");
        View d = viewOf(dst, "dst");
        const cv::ld::DivisionModel m = readModel(model, "model");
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
        const cv::ld::DivisionModel m = readModel(model, "model");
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

} // extern "C"
