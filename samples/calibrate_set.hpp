// A realgt truth made, or made again, from the chessboard corners of its photos: OpenCV's own
// calibration (calib3d), for ld_make_realgt (a set from anyone's chessboard photos) and for
// ld_eval_real --truth-spread (how far the truth of a set is determined by its views).
#ifndef LD_SAMPLES_CALIBRATE_SET_HPP
#define LD_SAMPLES_CALIBRATE_SET_HPP

#include "realgt_eval.hpp"

#include <string>
#include <vector>

namespace ld_realgt {

//! The OpenCV camera models a calibration can fit (the realgt `model_variant` names).
enum class CameraModel
{
    Pinhole3, //!< k1, k2 (k3 and the tangential terms held at 0)
    Pinhole4, //!< k1, k2, p1, p2 (k3 held at 0)
    Pinhole5, //!< k1, k2, p1, p2, k3: cv::calibrateCamera's default
    Rational, //!< k1..k6, p1, p2 (CALIB_RATIONAL_MODEL)
    Fisheye   //!< cv::fisheye, k1..k4
};

//! The variant's name in gt.json ("pinhole5", "fisheye", ...).
std::string cameraModelName(CameraModel m);
//! The variant named @p name; std::invalid_argument naming the choices otherwise.
CameraModel cameraModelFromName(const std::string& name);
//! The model a truth was calibrated with: its `model_variant`, or else what its coefficients say.
CameraModel cameraModelOf(const TruthSet& truth);

/** Finds the chessboard of @p pattern inner corners (cols x rows) in @p photo (any depth; grey,
colour, or another channel count, whose first channel is taken): cv::findChessboardCornersSB with
its sub-pixel accuracy. Returns false when no whole
board is found. Corners row by row, pixel centres at integers. */
bool findChessboard(const cv::Mat& photo, cv::Size pattern, std::vector<cv::Point2d>& corners);

/** The truth of @p views' used photos calibrated with @p model (square side 1: the distortion does
not depend on it): K, dist, rms, each used view's view_rms, and the coverage (how far from the
principal point the corners reach, as a fraction of the farthest image corner). @p leaveOut: the
index, among the used photos, of one to leave out (-1: none; it keeps its view_rms). Everything
else is copied from @p views. Throws std::runtime_error when fewer than 3 views are used or
OpenCV refuses the calibration (saying why). */
TruthSet calibrate(const TruthSet& views, cv::Size pattern, CameraModel model, int leaveOut = -1);

/** How well @p model predicts views it was not calibrated on: the intrinsics calibrated without
each used view in turn, that view's pose fitted to its own corners (its 6 unknowns alone:
cv::solvePnP, then Levenberg-Marquardt), and its corners' mean squared reprojection error. A
coefficient the views do not determine fits the calibration's views better and the held-out ones
worse. Pinhole variants only (OpenCV has no pose solver for its fisheye model); throws
std::runtime_error as calibrate does. */
struct HeldOutError
{
    double rms = 0;   //!< over all held-out corners, px
    double mse = 0;   //!< the mean over the views of their mean squared error, px^2
    double mseSe = 0; //!< its standard error over the views
    std::vector<TruthSet> leftOut; //!< the calibrations without each used view, in order (truthSpread reuses them)
};
HeldOutError heldOutError(const TruthSet& views, cv::Size pattern, CameraModel model);

/** The variant of pinhole3, pinhole4, pinhole5 and rational (simplest first) that the views
support: the simplest whose held-out error (mse) is within one standard error of the lowest
(Breiman's one-standard-error rule: among models that predict equally well within the noise of
the comparison, the one with the fewest coefficients extrapolates least). @p report, when given,
receives each variant's figures in that order. */
CameraModel chooseCameraModel(const TruthSet& views, cv::Size pattern, std::vector<HeldOutError>* report = nullptr);

/** How far a set's truth is determined by its own views: the truth made again from its corners
with its model (which should reproduce it: `recalibrated`, px), then once without each used view
(leave-one-out), each against the full recalibration. The jackknife standard error of the
correction, sqrt((n - 1) / n * sum d_i^2), is in the unit of the whole-image error: an estimate
closer to the truth than about twice it cannot be told from the truth. @p leftOut, when given, are
those leave-one-out calibrations already made (heldOutError's, for the truth's own model and views). */
struct TruthSpread
{
    std::string model;         //!< the variant recalibrated
    double recalibrated = 0;   //!< the recalibration against gt.json's own truth, px
    int views = 0;             //!< leave-one-out calibrations that succeeded
    double medianPx = 0;       //!< their median difference from the full recalibration
    double worstPx = 0;        //!< the largest
    std::string worstView;     //!< the view whose absence moves the truth most
    double jackknifePx = 0;    //!< the jackknife standard error
};
TruthSpread truthSpread(const TruthSet& truth, const std::vector<TruthSet>* leftOut = nullptr);

} // namespace ld_realgt

#endif
