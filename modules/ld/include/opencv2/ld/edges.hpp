#ifndef OPENCV_LD_EDGES_HPP
#define OPENCV_LD_EDGES_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace ld {

//! @addtogroup ld
//! @{

/** @brief Stage 1 (§2 of the paper): Canny edge points with their gradient orientation.

Gaussian smoothing of standard deviation @p sigma, the 3x3 gradient masks of §2 (whose gradient
norm is invariant under 45° rotations), thresholds taken as percentiles of the gradient norm over
the whole image, non-maximum suppression along the gradient, and hysteresis.

@param image 1, 3 or 4 channels (gray, BGR, BGRA), CV_8U, CV_16U or CV_32F; at least 8x8. An
       8-bit image and the same picture in 16 bits (x 257) or in float holding its levels (x/255,
       x/65535 or the whole numbers) give the same points bit for bit.
@param points output std::vector<Point2f> (or Nx1 CV_32FC2) of edge points: the edge pixels, or
       with @p subpixel the peak of the gradient norm along the gradient near each of them.
@param orientations output std::vector<float> (Nx1 CV_32F): the gradient direction
       atan2(gy, gx) in radians, in (-pi, pi]; it is the normal of the edge.
@param sigma Gaussian standard deviation in pixels (> 0, <= 100).
@param lowPercentile, highPercentile hysteresis thresholds as fractions of pixels whose gradient
       norm falls below them, 0 <= low <= high < 1.
@param edgeMap optional CV_8U image, 255 on edge pixels.
@param subpixel true: each point moves, along its gradient, to the vertex of the parabola through
       the gradient norms at -1, 0, +1 pixel (at most half a pixel). The paper keeps pixel
       positions; sub-pixel positions cut the straightness error of a clean edge several times
       and make p far more precise on short or few lines. false gives the paper's pixel centres.
Pixels of zero gradient never become edges, so a uniform image has none.
*/
CV_EXPORTS_W void detectOrientedEdges(InputArray image, OutputArray points, OutputArray orientations,
                                      double sigma = 2.0, double lowPercentile = 0.7,
                                      double highPercentile = 0.8, OutputArray edgeMap = noArray(),
                                      bool subpixel = true);

//! @}

} // namespace ld
} // namespace cv

#endif
