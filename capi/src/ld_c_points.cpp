// Points: ld_undistort_points and ld_distort_points map arrays of (x, y) through a model, in
// chunks that cv::Mat's int row count can hold.
#include "ld/ld.h"
#include "ld_c_internal.hpp"

#include <opencv2/core.hpp>
#include <opencv2/ld.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>

using namespace ld_c_internal;

namespace {

enum class PointMap { Undistort, Distort };

void mapPoints(const ld_model* model, const double* src, double* dst, size_t count, PointMap how)
{
    const cv::ld::DivisionModel m = readModel(model, "model");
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

LD_API ld_status ld_undistort_points(const ld_model* model, const double* src, double* dst, size_t count)
{
    return guard("ld_undistort_points", [&] { mapPoints(model, src, dst, count, PointMap::Undistort); });
}

LD_API ld_status ld_distort_points(const ld_model* model, const double* src, double* dst, size_t count)
{
    return guard("ld_distort_points", [&] { mapPoints(model, src, dst, count, PointMap::Distort); });
}

} // extern "C"
