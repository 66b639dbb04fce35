// A room seen through an equidistant fisheye (r = f theta): test scaffolding for lenses that no
// division model of p > -0.5 expresses, such as circular fisheyes whose image circle (and the
// division model's singular circle) lies inside the frame. Unlike renderDistortedScene, the lens
// here is not a division model, so an estimate is judged as on a real lens: against the
// projection, with the figures of shared/data/realgt's README (writeFisheyeRoomSet writes a set
// in that format).
#ifndef LD_SYNTHETIC_FISHEYE_ROOM_HPP
#define LD_SYNTHETIC_FISHEYE_ROOM_HPP

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace cv {
namespace ld {

//! What renderFisheyeRoom() draws and through which lens.
struct FisheyeRoomParams
{
    Size size = Size(1000, 750);
    //! Half the lens's field of view: the image circle is at f * halfFovDeg (in radians).
    double halfFovDeg = 95.0;
    //! Radius of the image circle as a fraction of r_max (the half diagonal). Below
    //! min(w, h) / 2 / r_max the whole circle is in the frame (a circular fisheye); above it the
    //! circle is cut by the frame's top and bottom (a "full-height" fisheye).
    double circleFraction = 0.72;
    //! The lens's axis (principal point) relative to the image centre, px: a lens is rarely
    //! centred on the sensor to the pixel.
    Point2d principalOffset = Point2d(0, 0);
    //! Grey level of the surround beyond the image circle (black with a sensor's offset).
    double surround = 6.0;
    int seed = 0;
    double noiseSigma = 2.0;
    int jpegQuality = 92; //!< 0: no JPEG round trip
};

//! One rendered photo and where the chessboard's inner corners are in it.
struct FisheyeRoomPhoto
{
    Mat image;                       //!< 8-bit BGR
    std::vector<Point2d> corners;    //!< inner corners, row by row
    int cols = 0, rows = 0;          //!< inner corners per row, rows
    double focal = 0;                //!< f of r = f theta, pixels
    Point2d principal;               //!< the image centre ((w-1)/2, (h-1)/2) plus principalOffset
};

/** @brief A box room (tiled walls, doors and windows, lit differently on each face) with a
chessboard in it, seen from a camera pose drawn from @p params.seed, through an equidistant
fisheye whose axis is params.principalOffset from the image centre. Pixels beyond the image circle
are params.surround. Each pixel is
the average of 4x4 rays; then Gaussian noise and optionally JPEG. Deterministic for a seed. */
FisheyeRoomPhoto renderFisheyeRoom(const FisheyeRoomParams& params);

/** @brief Writes @p count photos (seeds 0 .. count-1 of @p params) and a gt.json describing the
truth (model "fisheye", dist 0: the equidistant projection) into @p folder, in the format of
shared/data/realgt. The coverage fraction keeps the points within 80 degrees of the axis, where
the pinhole image the truth undistorts to is still of a sensible size. */
void writeFisheyeRoomSet(const std::string& folder, FisheyeRoomParams params, int count);

} // namespace ld
} // namespace cv

#endif
