// Measuring an estimated distortion model against a calibrated truth: the figures of
// shared/data/realgt/README.md (whole-image error, its floor, no correction, pattern straightness).
//
// Used by ld_eval_real (the accuracy benchmark, doc/accuracy.md) and by the real-lens accuracy
// tests, so that the tests and the published figures are computed by the same code.
#ifndef LD_REALGT_EVAL_HPP
#define LD_REALGT_EVAL_HPP

#include <opencv2/core.hpp>
#include <opencv2/ld.hpp>

#include <string>
#include <vector>

namespace ld_realgt {

//! One photo of a set.
struct Photo
{
    std::string file;   //!< file name inside the set's folder
    bool used = true;   //!< false: the sheet was bent in this view; not scored
    double viewRms = 0; //!< the calibration's reprojection error of this view
    int cols = 0;       //!< inner corners per pattern row
    std::vector<cv::Point2d> corners; //!< detected inner corners, row by row
};

//! The truth of a set: a calibrated OpenCV camera model and its photos (gt.json).
struct TruthSet
{
    std::string name, folder;
    cv::Size imageSize;
    bool fisheye = false;  //!< cv::fisheye model (k1..k4); otherwise the pinhole model of dist
    std::string variant;   //!< gt.json's model_variant (pinhole5, rational, fisheye...; may be empty)
    cv::Matx33d K;
    std::vector<double> dist;
    double coverageFraction = 1.0; //!< where the calibration corners reach (of the farthest corner)
    double rms = 0;                //!< the calibration's RMS reprojection error (px)
    std::vector<Photo> photos;

    //! Reads `folder`/gt.json; throws std::runtime_error saying what is missing or malformed.
    static TruthSet load(const std::string& folder);
    //! The truth's undistortion of pixel positions, in pixels of the camera matrix K (P = K).
    std::vector<cv::Point2d> undistort(const std::vector<cv::Point2d>& pts) const;
    //! The truth's projection of rays, given as normalised undistorted coordinates (x/z, y/z), to
    //! pixel positions: the inverse of undistort up to K.
    std::vector<cv::Point2d> project(const std::vector<cv::Point2d>& rays) const;
    /** The same camera in photos resized by @p scale (> 0): the size rounded, K and the corners
    scaled per axis by the new size over the old (pixel centres at integers, so a coordinate c
    becomes (c + 0.5) s - 0.5), the distortion coefficients unchanged. Resize the photos to
    imageSize to go with it (scaledPhoto). */
    TruthSet scaled(double scale) const;
    //! @p photo resized to imageSize: INTER_AREA when it shrinks, INTER_CUBIC when it grows.
    cv::Mat scaledPhoto(const cv::Mat& photo) const;
};

/** The whole-image model error of README figure 1 for one model.

The grid's points are undistorted with the model and with the truth; those within the truth's
coverage are kept; the least-squares homography from the model's points to the truth's takes out
what any straightening model is free to do (a projective map keeps lines straight); the RMS of
what is left, rescaled to the photo's own scale, is the error. A model that cannot undistort
some grid point (beyond the singular circle of a division model whose denominator vanishes
inside the frame) leaves those points out; `validFraction` says how many of the covered points
it kept. */
struct ModelError
{
    double rmsPx = 0;        //!< the figure, pixels
    double validFraction = 0; //!< share of the covered grid points the model could undistort
    int points = 0;          //!< grid points scored
};

//! Figure 1 for a division model (pixel centres at integers, as ld's models are).
ModelError wholeImageError(const TruthSet& truth, const cv::ld::DivisionModel& model);
/** Figure 1 between two truths of one camera: the grid points within @p a's coverage undistorted by
both, the least-squares homography from @p b's to @p a's taken out, the RMS of what is left at the
photo's scale (px). */
double truthDifference(const TruthSet& a, const TruthSet& b);

/** Figure 2: the best one-parameter division model about the image centre, by minimising
figure 1 over kappa = k1 r_max^2 (kappa < -1 puts the singular circle inside the frame, as for a
circular fisheye; the points beyond it are left out as in wholeImageError, and a model is only
considered while it keeps at least `minValid` of the covered points). */
struct Floor
{
    cv::ld::DivisionModel model;
    ModelError error;
};
Floor divisionFloor(const TruthSet& truth, double minValid = 0.9);

/** Figure 3 for one photo: each pattern row and column undistorted with the model, a total
least-squares line through it, the RMS orthogonal residual. Residuals are measured in the scale
of the photo (each line's corrected residual is multiplied by its raw length over its corrected
length, so that a correction that magnifies the frame does not look worse for it). */
struct Straightness
{
    double rawRms = 0;       //!< the corners as detected
    double correctedRms = 0; //!< after the model
    double removed() const { return rawRms > 0 ? 1.0 - correctedRms / rawRms : 0.0; }
};
Straightness patternStraightness(const Photo& photo, const cv::ld::DivisionModel& model);
//! Figure 3 with the truth's own correction: how straight the calibration makes this photo's
//! pattern (a truth that leaves it less straight than the raw corners is not exact there).
Straightness patternStraightness(const Photo& photo, const TruthSet& truth);

/** The kappa = k1 r_max^2 about the image centre whose one-parameter division model makes this
photo's own pattern straightest (figure 3 minimised): what the chessboard alone says about the
distortion where it lies. An estimate from lines that agrees with it, but not with the truth,
reads the photo correctly: the board bends, or the lens is no one-parameter model there. */
double patternKappa(const Photo& photo, cv::Size imageSize);

/** Distance from @p from to the farthest corner pixel of a frame of @p size: the radius the
coverage fraction is of. */
double farthestGridCorner(cv::Size size, cv::Point2d from);

/** How far the used photos' corners reach from @p truth's principal point, as a fraction of the
distance to the farthest corner pixel of the frame (the README's coverage); 0 without corners. */
double cornerReachFraction(const TruthSet& truth);

/** Which of @p used photos a sample of @p n keeps (ld_eval_real --sample): @p n of them drawn
without replacement by a partial Fisher-Yates shuffle driven by std::mt19937 seeded with @p seed
(whose sequence the standard fixes, unlike its distributions'), so that a seed names the same
photos with any compiler; every photo when @p n >= @p used. */
std::vector<bool> drawPhotos(int used, int n, unsigned long seed);

/** Writes @p truth as `file` (gt.json) in the realgt format; @p lens describes the lens in words.
Throws std::runtime_error when the file cannot be written. */
void writeTruth(const TruthSet& truth, const std::string& file, const std::string& lens);

//! Median of a list (the mean of the two middle values for an even count); NaN when empty.
double median(std::vector<double> v);

} // namespace ld_realgt

#endif
