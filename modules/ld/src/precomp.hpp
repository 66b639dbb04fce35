// Private header shared by the ld sources (opencv_contrib habit).
#ifndef OPENCV_LD_PRECOMP_HPP
#define OPENCV_LD_PRECOMP_HPP

#include "opencv2/ld.hpp"
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace cv {
namespace ld {
namespace detail {

//! Milliseconds since an arbitrary origin, for stage timings.
inline double nowMs() { return static_cast<double>(getTickCount()) * 1000.0 / getTickFrequency(); }

//! Reads an InputArray of 2-D points (vector<Point2f>, CV_32FC2 or Nx2 CV_32F) as Point2f.
std::vector<Point2f> readPoints(InputArray points, const char* argName);
//! Reads an InputArray of scalars (vector<float>, CV_32F or CV_64F) as float.
std::vector<float> readScalars(InputArray values, const char* argName);

//! The straight line that best fits the corrected points (the minimiser of Equation 10), in
//! corrected image coordinates; votes are left 0.
HoughLine fitCorrectedLine(const std::vector<Point2f>& points, const DivisionModel& model);

//! Validates the parameters and the image size the Hough stage works on.
void checkImageSize(Size imageSize, const char* argName);

} // namespace detail
} // namespace ld
} // namespace cv

#endif
