// Private header: the input check shared by the exports to other tools (tool_exports.cpp) and to
// OpenCV's camera models (opencv_export.cpp).
#ifndef OPENCV_LD_EXPORT_INPUT_HPP
#define OPENCV_LD_EXPORT_INPUT_HPP

#include "opencv2/ld/division_model.hpp"

#include <cmath>

namespace cv {
namespace ld {
namespace detail {

/** Throws unless @p imageSize is positive and @p model is finite and one-to-one on the image;
@p target names what the export goes to in the one-to-one message ("... so no TARGET can
represent it"). */
inline void checkExportInput(const DivisionModel& model, Size imageSize, const char* target)
{
    if (imageSize.width <= 0 || imageSize.height <= 0)
        CV_Error_(Error::StsBadSize, ("image size must be positive, got %dx%d", imageSize.width, imageSize.height));
    if (!std::isfinite(model.k1) || !std::isfinite(model.k2) || !std::isfinite(model.center.x) ||
        !std::isfinite(model.center.y))
        CV_Error(Error::StsOutOfRange, "the division model must have finite k1, k2 and centre");
    const double rMax = maxRadius(imageSize, model.center);
    if (singularRadius(model) <= rMax)
        CV_Error_(Error::StsOutOfRange,
                  ("the division model's singular circle lies inside the image (a circular fisheye: kappa = k1 "
                   "r_max^2 = %g <= -1), so it corrects only the picture inside that circle, and this export, fitted "
                   "over the whole image, has no equivalent %s; correct with ld itself (undistortDivision, "
                   "ld_correct -o, --fov)",
                   model.k1 * rMax * rMax, target));
    if (!model.isOneToOne(rMax))
        CV_Error_(Error::StsOutOfRange, ("the division model is not one-to-one on the image (p = %g; Equation 8 "
                                         "needs p > -0.5), so no %s can represent it",
                                         model.toP(rMax), target));
}

} // namespace detail
} // namespace ld
} // namespace cv

#endif
