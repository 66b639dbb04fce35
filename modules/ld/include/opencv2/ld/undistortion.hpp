#ifndef OPENCV_LD_UNDISTORTION_HPP
#define OPENCV_LD_UNDISTORTION_HPP

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ld/division_model.hpp>

namespace cv {
namespace ld {

//! @addtogroup ld
//! @{

/** The field of view a model with its singular circle inside the frame (a circular fisheye) is
framed to by default, across the output's diagonal, in degrees (see getUndistortedFramingFov). */
const double kDefaultFovDeg = 120.0;

/** @brief Where the corrected image is framed: a 3x3 matrix that maps corrected model
coordinates (those of DivisionModel::undistortPoint) to pixels of the output image.

@param model the distortion model.
@param imageSize size of the distorted input.
@param alpha framing, in the spirit of getOptimalNewCameraMatrix: a negative value (default)
  keeps the model's own coordinates (the output pixel x shows the corrected point x, as the paper
  does); 0 scales so that every output pixel comes from inside the input (no black border);
  1 scales so that every input pixel is in the output (black outside); values in between
  interpolate the scale.
@param newImageSize output size; Size() means imageSize.

@param fovDeg a model whose singular circle lies inside the frame (singularRadius() below r_max: a
  circular fisheye, kappa <= -1) corrects only the picture inside that circle, and its corrected
  image has no border to frame by: it is framed to this field of view (getUndistortedFramingFov),
  whatever alpha (which is still checked). In (0, 180) degrees.
*/
CV_EXPORTS_W Matx33d getUndistortedFraming(const DivisionModel& model, Size imageSize, double alpha = -1.0,
                                           Size newImageSize = Size(), double fovDeg = kDefaultFovDeg);

/** @brief Framing of the corrected image by field of view, for a model whose singular circle lies in
the frame (a circular fisheye).

The division model's corrected radius goes to infinity at its singular circle r_s (singularRadius):
that circle is the horizon, 90 degrees from the lens's axis. The angle theta of the other corrected
radii is that of a pinhole camera of focal length f = 2 r_s / pi, the focal length of an
equidistant fisheye (r = f theta) whose 90 degrees fall on r_s: the output's half diagonal shows
theta = fovDeg / 2, i.e. the corrected radius f tan(fovDeg / 2), about the output's centre. The
angles are those of an equidistant lens; other projections (equisolid, stereographic) differ by
a few degrees at 120.
@param model a one-parameter or k1k2 model with a finite singularRadius().
@param imageSize size of the distorted input; @param fovDeg in (0, 180).
@param newImageSize output size; Size() means imageSize.
@throws cv::Exception StsBadArg when the model has no singular circle (no horizon to measure
  angles from: use getUndistortedFraming), StsOutOfRange for fovDeg outside (0, 180).
*/
CV_EXPORTS_W Matx33d getUndistortedFramingFov(const DivisionModel& model, Size imageSize, double fovDeg,
                                              Size newImageSize = Size());

/** @brief Maps for cv::remap that undistort an image (§5, Algorithm 3).

For each output pixel, the corrected point (through the framing of getUndistortedFraming) is
taken back to the distorted image through a 1-D table of the inverse radial map (§5). Pixels with no source get
coordinates outside the input, so remap's border handling paints them.

@param model the distortion model (must be one-to-one on the image, isOneToOne(r_max), or inside
  its singular circle when that lies in the frame; output pixels beyond the horizon have no source).
@param imageSize size of the distorted input.
@param m1type CV_32FC1 (map1 = x, map2 = y), CV_32FC2 (map1 = xy, map2 empty) or CV_16SC2
  (fixed point, as cv::convertMaps makes).
@param map1, map2 the maps.
@param alpha, newImageSize, fovDeg framing, see getUndistortedFraming.
*/
CV_EXPORTS_W void initUndistortDivisionMap(const DivisionModel& model, Size imageSize, int m1type,
                                           OutputArray map1, OutputArray map2, double alpha = -1.0,
                                           Size newImageSize = Size(), double fovDeg = kDefaultFovDeg);

/** @brief initUndistortDivisionMap with a framing of the caller's: @p framing maps corrected model
coordinates to output pixels (getUndistortedFraming, getUndistortedFramingFov, or any scale and
shift of that form), as cv::initUndistortRectifyMap takes a new camera matrix. */
CV_EXPORTS_W void initUndistortDivisionMapWithFraming(const DivisionModel& model, Size imageSize,
                                                      const Matx33d& framing, Size newImageSize, int m1type,
                                                      OutputArray map1, OutputArray map2);

/** @brief Stage 4: the undistorted image.

Equivalent to initUndistortDivisionMap followed by cv::remap. Works for 1, 3 and 4 channels of
CV_8U, CV_16U and CV_32F (any type cv::remap takes). To correct many frames, make the maps once.
*/
CV_EXPORTS_W void undistortDivision(InputArray src, OutputArray dst, const DivisionModel& model,
                                    double alpha = -1.0, Size newImageSize = Size(),
                                    int interpolation = INTER_LINEAR, int borderMode = BORDER_CONSTANT,
                                    const Scalar& borderValue = Scalar(), double fovDeg = kDefaultFovDeg);

//! @}

} // namespace ld
} // namespace cv

#endif
