#ifndef OPENCV_LD_OPENCV_EXPORT_HPP
#define OPENCV_LD_OPENCV_EXPORT_HPP

#include <opencv2/core.hpp>
#include <opencv2/ld/division_model.hpp>

namespace cv {
namespace ld {

//! @addtogroup ld
//! @{

//! Which of OpenCV's camera models an OpenCVCameraExport holds.
enum OpenCVCameraModel
{
    OPENCV_MODEL_RATIONAL = 0, //!< calib3d's pinhole model with CALIB_RATIONAL_MODEL: 8 coefficients
    OPENCV_MODEL_FISHEYE  = 1  //!< cv::fisheye (equidistant, Kannala-Brandt): 4 coefficients
};

/** @brief A DivisionModel re-expressed as an OpenCV camera model, with the measured error of that
re-expression.

OpenCV's models map ideal (corrected) normalised points to distorted ones, the division model
the other way round, so no OpenCV model holds a division model exactly: the coefficients are
fitted and the error of the fit is measured and reported here.

The camera matrix is \f$K = [f, 0, c_x; 0, f, c_y; 0, 0, 1]\f$ with \f$(c_x, c_y)\f$ the model's
centre and f a scale chosen by the fit. Using the same K as the new camera matrix reproduces ld's
default framing (undistortDivision with alpha < 0: output pixel \f$\hat{x}\f$ shows the distorted
pixel model.distortPoint(\f$\hat{x}\f$)):
@code
    cv::ld::OpenCVCameraExport e = cv::ld::exportRationalModel(model, img.size());
    cv::undistort(img, fixed, e.cameraMatrix, e.distCoeffs);     // newCameraMatrix defaults to K
    cv::initUndistortRectifyMap(e.cameraMatrix, e.distCoeffs, cv::noArray(), e.cameraMatrix,
                                img.size(), CV_32FC1, map1, map2);
    cv::undistortPoints(pts, out, e.cameraMatrix, e.distCoeffs, cv::noArray(), e.cameraMatrix,
                        cv::TermCriteria(cv::TermCriteria::COUNT, e.undistortPointsIterations, 0));
    // fisheye: exportFisheyeModel, then cv::fisheye::undistortImage(img, fixed, K, D, K), ...
@endcode

@note cv::undistortPoints without a TermCriteria stops after 5 fixed-point iterations. Each
iteration shrinks the error only by the factor \f$-d\ln g / d\ln\hat{r}\f$ of the radial factor
g (about 2/3 at the corners for p = 1), so 5 iterations are enough only for mild distortion
(p up to about 0.1) and leave errors of many pixels for strong distortion, whatever the
coefficients are; pass undistortPointsIterations as shown above.
*/
struct CV_EXPORTS_W_SIMPLE OpenCVCameraExport
{
    CV_WRAP OpenCVCameraExport();

    //! An OpenCVCameraModel.
    CV_PROP_RW int model;
    //! K: fx = fy = f, (cx, cy) = the division model's centre, no skew.
    CV_PROP_RW Matx33d cameraMatrix;
    /** CV_64F row vector. Rational: 1x8 (k1, k2, p1, p2, k3, k4, k5, k6) with p1 = p2 = 0, the
    layout cv::undistort and cv::calibrateCamera (CALIB_RATIONAL_MODEL) use. Fisheye: 1x4
    (k1, k2, k3, k4). */
    CV_PROP_RW Mat distCoeffs;
    //! Size of the distorted image (and of the corrected one in the default framing).
    CV_PROP_RW Size imageSize;
    /** Largest corrected radius (px from the centre) the coefficients were fitted on: that of
    the farthest image corner plus 2% (less for a pincushion model close to its fold). Beyond it
    the OpenCV model is an extrapolation, checked only not to send output pixels back into the
    image. */
    CV_PROP_RW double fitRadius;
    /** Largest distance (px, in the distorted image) between the source position the OpenCV map
    gives and the exact one, model.distortPoint(\f$\hat{x}\f$), over every output pixel
    \f$\hat{x}\f$ whose exact source lies in the image. Measured on the CV_32FC1 maps of
    cv::initUndistortRectifyMap (or cv::fisheye::initUndistortRectifyMap), not estimated from the
    fit; it includes the maps' float rounding (about 3e-5 px at 640 px, 7e-5 px at 1280 px). */
    CV_PROP_RW double maxError;
    //! Root mean square of the same distances over the same pixels.
    CV_PROP_RW double rmsError;
    /** Largest distance (px, in the corrected image) between the point the OpenCV model
    undistorts an image pixel to (the exact inverse of its forward model, what
    cv::undistortPoints converges to) and model.undistortPoint, over the radii of the image. */
    CV_PROP_RW double maxPointError;
    /** Iterations cv::undistortPoints (rational: fixed point) or cv::fisheye::undistortPoints
    (fisheye: Newton) needs, as TermCriteria(TermCriteria::COUNT, n, 0), to come within 0.01 px
    (corrected) of that limit for every pixel of the image; -1 when OpenCV's iteration does not
    get there for some pixel. The rational model's fixed-point iteration diverges at the corners
    of strong pincushion models (p < -0.25 for k2 = 0) whatever the coefficients. */
    CV_PROP_RW int undistortPointsIterations;
};

/** @brief Fits OpenCV's rational model (cv::undistort, cv::initUndistortRectifyMap,
cv::undistortPoints, calibrateCamera's CALIB_RATIONAL_MODEL) to a division model.

The radial factor \f$(1 + k_1 s + k_2 s^2 + k_3 s^3)/(1 + k_4 s + k_5 s^2 + k_6 s^3)\f$,
\f$s = \|x_n\|^2\f$, is fitted on corrected radii from 0 to fitRadius, minimising the larger of
the distorted-image error (what maps see) and the corrected-image error (what undistortPoints
sees). The fit is checked: one-to-one with a positive numerator and denominator where the image
is, and, past it, never mapping an output pixel back into the image. Tangential terms are 0.

Barrel models (p > 0) fit to within 0.003 px for p <= 1, 0.02 px at p = 1.6 and 0.2 px at p = 3
on a 1280x720 image. Pincushion models are as good down to p = -0.2; below that the inverse
steepens towards the model's fold just past the image corner, a rational fit follows it with a
pole, and keeping that pole out of the frame costs accuracy: about 0.1 px at p = -0.3 and
several px at p = -0.4. Read maxError.

@param model a division model one-to-one on the image (DivisionModel::isOneToOne of the
  distance from its centre to the farthest corner; for k2 = 0 that is p > -0.5).
@param imageSize size of the distorted image, positive.
@throws cv::Exception StsBadSize for an empty size, StsOutOfRange for a model that is not
  one-to-one on the image or not finite, StsNoConv if no fitted candidate is one-to-one.
*/
CV_EXPORTS_W OpenCVCameraExport exportRationalModel(const DivisionModel& model, Size imageSize);

/** @brief Fits the cv::fisheye model (\f$\theta_d = \theta(1 + k_1\theta^2 + k_2\theta^4 +
k_3\theta^6 + k_4\theta^8)\f$, \f$\theta = \arctan\|x_n\|\f$) to a division model.

The scale f of K changes what the four coefficients can represent, so it is searched as well.
The fisheye model suits barrel distortion: with the best f it fits to within 0.005 px for
0 < p <= 3 on a 1280x720 image. Pincushion models it fits worse (0.05 px at p = -0.2, 0.7 px at
p = -0.3; f then grows large and the coefficients with it): read maxError. f is kept large enough that the image corners stay below \f$\theta_d = \pi/2\f$, where
cv::fisheye::undistortPoints clips.

Parameters and exceptions as exportRationalModel.
*/
CV_EXPORTS_W OpenCVCameraExport exportFisheyeModel(const DivisionModel& model, Size imageSize);

/** @brief Writes an export as a FileStorage map with the keys OpenCV's calibration sample uses:
distortion_model ("rational_polynomial" or "fisheye"), image_width, image_height, camera_matrix,
distortion_coefficients, then fit_radius_px, max_error_px, rms_error_px, max_point_error_px and
undistort_points_iterations. */
CV_EXPORTS void write(FileStorage& fs, const String& name, const OpenCVCameraExport& value);
/** @brief Reads what write() wrote. An empty node gives @p defaultValue; a malformed one throws
cv::Exception (StsParseError). */
CV_EXPORTS void read(const FileNode& node, OpenCVCameraExport& value,
                     const OpenCVCameraExport& defaultValue = OpenCVCameraExport());

//! @}

} // namespace ld
} // namespace cv

#endif
