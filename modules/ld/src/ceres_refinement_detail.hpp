// Private interface of the Ceres refinement, for the estimation pipeline.
#ifndef OPENCV_LD_CERES_REFINEMENT_DETAIL_HPP
#define OPENCV_LD_CERES_REFINEMENT_DETAIL_HPP

#include "precomp.hpp"

namespace cv {
namespace ld {
namespace detail {

/** refineDivisionModelCeres() with, when @p robustScale > 0, a Cauchy loss on each line's sum of
squared distances, of scale robustScale px^2 per point: a line whose mean squared distance is far
above it weighs as little as its log. This is no longer E (Equation 11); the pipeline uses it only
to find the model most lines agree on, before it drops the others and minimises E itself.
@p refuseFolding false returns a refined model that folds the image instead of throwing: the
pipeline then falls back to the one-parameter model and says why. @p discRadius > 0: the lines lie
in a circular fisheye's disc of that radius about the image centre (see HoughInput), which then
stands for r_max in the folding test, the scaling of the unknowns and the result's p. */
RefinementResult refineDivisionModelCeres(const std::vector<DetectedLine>& lines, const DivisionModel& initial,
                                          Size imageSize, int modelKind, const EstimationParams& params,
                                          double robustScale, bool refuseFolding = true, double discRadius = 0);

} // namespace detail
} // namespace ld
} // namespace cv

#endif
