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
    //! change of r_max: p = 1 / (1 + k1 r_max^2 + k2 r_max^4) - 1.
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

//! @}

} // namespace ld
} // namespace cv

#endif
