// A calibrated set seen through another lens: every photo remapped, through its calibrated truth,
// into a pinhole camera with the radial distortion the user chooses, and the new set's truth in
// the realgt format.
//
// The project's real sets are one action camera, one fisheye and one webcam; a null lens, a mild
// barrel such as a car camera's or a pincushion are lenses it has no photographs of. Re-lensed, the
// action camera's photos show those lenses with real content (texture, blur, JPEG noise, curved
// things, bent sheets), and their truth is exact by construction, up to the source calibration's
// own error (0.3 px RMS for gopro_hero3), which the floor figure of the new set shows.
// Used by ld_make_relensed_set (doc/accuracy.md) and by the real-lens accuracy tests.
#ifndef LD_RELENS_HPP
#define LD_RELENS_HPP

#include "realgt_eval.hpp"

#include <string>

namespace ld_realgt {

//! The lens of the new set: OpenCV's pinhole model with radial terms only, x_d = x_u (1 + k1 r^2 +
//! k2 r^4) in normalised coordinates, its principal point at the image centre, square pixels.
struct TargetLens
{
    double k1 = 0, k2 = 0;
    //! Field of view across the diagonal, degrees; 0: the widest the source photos cover (less 2 %
    //! of the focal length, so that no output pixel comes from the source's last row or column).
    double diagonalFovDeg = 0;
};

//! The new set: its truth (pinhole, K, dist = k1 k2 0 0 0, the photos' corners mapped) and the maps
//! that make its photos from the source's (cv::remap: output pixel -> source pixel).
struct Relensing
{
    TruthSet truth;
    cv::Mat mapX, mapY;
    double diagonalFovDeg = 0; //!< the field of view it has
};

/** The source set @p source seen through @p lens, at the source's image size. Throws
std::invalid_argument when the lens folds its own frame (1 + 3 k1 r^2 + 5 k2 r^4 <= 0 before the
corner) or asks for more field of view than the source photos cover, saying which. A photo whose
corners do not all land inside the new frame keeps no corners (its pattern figures are skipped). */
Relensing relens(const TruthSet& source, const TargetLens& lens);

//! One source photo through the new lens (bicubic).
cv::Mat relensPhoto(const Relensing& r, const cv::Mat& photo);

} // namespace ld_realgt

#endif
