#ifndef OPENCV_LD_DIVISION_MODEL_HPP
#define OPENCV_LD_DIVISION_MODEL_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace ld {

//! @addtogroup ld
//! @{

/** @brief Distance from @p center to the farthest of the four corner pixels of an image.

Pixel centres are at integer coordinates, so the corners are (0,0), (w-1,0), (0,h-1), (w-1,h-1).
This is the r_max of the paper's Equation 5.
*/
CV_EXPORTS_W double maxRadius(Size imageSize, Point2d center);

/** @brief The image centre ((w-1)/2, (h-1)/2), ld's default distortion centre. */
CV_EXPORTS_W Point2d imageCenter(Size imageSize);

/** @brief Radial lens distortion as a division model.

A distorted point x maps to its corrected (undistorted) position
\f[ \hat{x} = c + \frac{x - c}{1 + k_1 r^2 + k_2 r^4}, \qquad r = \|x - c\|. \f]
With k2 = 0 this is the one-parameter model of the paper (Equation 4). k1 < 0 is barrel
distortion (the usual wide-angle case), k1 > 0 pincushion.

The paper's normalised parameter p (Equation 5) is the relative change of r_max under the model:
\f$ p = -k_1 r_{max}^2 / (1 + k_1 r_{max}^2) \f$ and \f$ k_1 = -p / ((1 + p) r_{max}^2) \f$
(Equation 6). A one-parameter model is one-to-one on [0, r_max] iff p > -0.5 (Equation 8).
*/
class CV_EXPORTS_W_SIMPLE DivisionModel
{
public:
    //! The identity model: k1 = k2 = 0, centre (0, 0).
    CV_WRAP DivisionModel();
    CV_WRAP DivisionModel(double k1, Point2d center, double k2 = 0.0);

    /** @brief The one-parameter model of normalised parameter @p p for an image of this size,
    centred on the image centre. Throws cv::Error::StsOutOfRange unless p > -0.5 and finite. */
    CV_WRAP static DivisionModel fromP(double p, Size imageSize);
    /** @brief The one-parameter model of normalised parameter @p p about @p center, with the
    given r_max (see maxRadius()). */
    CV_WRAP static DivisionModel fromPWithCenter(double p, Point2d center, double rMax);

    //! p of this model (Equation 5) for the given r_max. With k2 != 0, p is still the relative
    //! change of r_max: p = 1 / (1 + k1 r_max^2 + k2 r_max^4) - 1. NaN when the model's singular
    //! circle lies within r_max (1 + k1 r_max^2 + k2 r_max^4 <= 0: a circular fisheye), where r_max
    //! has no corrected radius and p no meaning; kappa = k1 r_max^2 describes such a lens.
    CV_WRAP double toP(double rMax) const;
    //! p of this model for an image of this size (r_max measured from this model's centre).
    CV_WRAP double pForImage(Size imageSize) const;

    //! Corrected radius of a distorted radius r: r / (1 + k1 r^2 + k2 r^4).
    CV_WRAP double undistortRadius(double r) const;
    /** @brief Distorted radius whose corrected radius is @p rHat (the inverse of
    undistortRadius on [0, radial limit]). Uses Equation 13 when k2 = 0. Returns a negative value
    when no distorted radius maps to @p rHat (a pincushion model beyond its fold). */
    CV_WRAP double distortRadius(double rHat) const;

    //! Corrected position of a distorted point.
    CV_WRAP Point2d undistortPoint(Point2d distorted) const;
    //! Distorted position of a corrected point; (NaN, NaN) when it has none.
    CV_WRAP Point2d distortPoint(Point2d undistorted) const;

    /** @brief True when the radial map r -> undistortRadius(r) is increasing (hence one-to-one)
    with a positive denominator on [0, rMax]. For k2 = 0 this is Equation 7: k1 r_max^2 < 1. */
    CV_WRAP bool isOneToOne(double rMax) const;
    /** @brief The largest radius up to which undistortRadius is increasing (infinity when it
    always is). */
    CV_WRAP double monotonicRadius() const;

    //! Writes the keys type, k1, k2, cx, cy into the FileStorage map being written (as
    //! cv::Algorithm::write does); the free function write(fs, name, model) wraps them in a map.
    void write(FileStorage& fs) const;
    //! Reads what write() wrote. Missing k2 reads as 0. Throws cv::Error::StsParseError on a
    //! malformed node.
    void read(const FileNode& node);

    CV_PROP_RW double k1;
    CV_PROP_RW double k2;
    CV_PROP_RW Point2d center;
};

/** @brief The radius of the model's singular circle, where 1 + k1 r^2 + k2 r^4 = 0 and the corrected
radius goes to infinity (the horizon, 90 degrees from the axis): 1 / sqrt(-k1) for k2 = 0 and
k1 < 0; infinity when there is none (k1 >= 0 and k2 >= 0). Below r_max for a circular fisheye. */
CV_EXPORTS_W double singularRadius(const DivisionModel& model);

//! FileStorage support: `fs << "model" << model;` and `fs["model"] >> model;`.
CV_EXPORTS void write(FileStorage& fs, const String& name, const DivisionModel& model);
CV_EXPORTS void read(const FileNode& node, DivisionModel& model,
                     const DivisionModel& defaultValue = DivisionModel());

/** @brief Corrects distorted points: dst[i] = model.undistortPoint(src[i]).
@param src Nx2 / 1xN 2-channel array or std::vector of Point2f or Point2d.
@param dst same layout and depth as src. */
CV_EXPORTS_W void undistortPointsDivision(InputArray src, OutputArray dst, const DivisionModel& model);

/** @brief Distorts corrected points: dst[i] = model.distortPoint(src[i]). Points without a
distorted position become NaN. */
CV_EXPORTS_W void distortPointsDivision(InputArray src, OutputArray dst, const DivisionModel& model);

/** @brief The same lens for the same scene taken (or resized) at another image size.

A model estimated on an image of size @p fromSize is re-expressed for the image resized to
@p toSize. With pixel centres at integer coordinates (cv::resize's convention: pixel i covers
[i - 0.5, i + 0.5]), resizing by a factor s maps a point x to x' = s (x + 0.5) - 0.5, so the
image centre ((w-1)/2, (h-1)/2) goes to the new image centre and distances scale by s. The
model that corrects the resized image exactly as @p model corrects the original is then
[ c' = s (c + 0.5) - 0.5, \qquad k_1' = k_1 / s^2, \qquad k_2' = k_2 / s^4, ]
and its normalised parameter p is unchanged at the scaled radius: toP(s r_max) of the result is
toP(r_max) of @p model. pForImage(toSize) differs slightly from pForImage(fromSize) (0.73 at
640x480 is 0.724 at 320x240): r_max is measured to the corner pixel centres, and the corner pixel
of the resized image is not the image of the original corner pixel. Scaling k1 by 1/s^2 about
the centre c s, without the half-pixel shift, would move the centre by (s - 1)/2 px.

The scale is exact when toSize.width / fromSize.width == toSize.height / fromSize.height. Sizes
of the same aspect ratio rounded to whole pixels (e.g. 4000x3000 -> 1333x1000) are accepted
when each side is within one pixel of the other side's scale: the centre is then scaled per axis
(so the image centre stays the image centre) and k1, k2 by the geometric mean
$s = \sqrt{s_x s_y}$ (an error of at most $|s_x - s_y| r$ / 2 px at radius r).
@throws cv::Exception StsBadSize for an empty size, StsBadArg (with both sizes in the message)
  for another aspect ratio: a model of a 4:3 image does not describe a 16:9 crop of it.
*/
CV_EXPORTS_W DivisionModel rescaleDivisionModel(const DivisionModel& model, Size fromSize, Size toSize);

/** @brief True when rescaleDivisionModel accepts these sizes (same aspect ratio up to one pixel of
rounding). */
CV_EXPORTS_W bool sameAspectRatio(Size fromSize, Size toSize);

//! @}

} // namespace ld
} // namespace cv

#endif
