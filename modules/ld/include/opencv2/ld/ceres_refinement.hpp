#ifndef OPENCV_LD_CERES_REFINEMENT_HPP
#define OPENCV_LD_CERES_REFINEMENT_HPP

#include <opencv2/core.hpp>
#include <opencv2/ld/division_model.hpp>
#include <opencv2/ld/hough.hpp>
#include <opencv2/ld/params.hpp>
#include <opencv2/ld/refinement.hpp>

namespace cv {
namespace ld {

//! @addtogroup ld
//! @{

/** @brief True when this build of ld has the Ceres refinement (REFINE_CERES, REFINE_BOTH) and
the extended models (MODEL_K1_CENTER, MODEL_K1K2_CENTER, MODEL_K1K2).

Without it (a build configured with -DLD_WITH_CERES=OFF, or without libceres-dev), the functions
of this header, and estimateDivisionModel() asked for any of those options, throw
cv::Error::StsNotImplemented with a message saying how to enable them. */
CV_EXPORTS_W bool haveCeresRefinement();

/** @brief Stage 3 with Ceres, one-parameter model about a fixed centre: the cross-check of
refineDivisionNewton(), with the same arguments and the same cost.

The cost is E of Equation 11 (straightnessError()) on the same lines and points: the residuals are
the distances of the corrected points to the best straight line through them, the line of each
set being eliminated in closed form (Equation 10), so that the cost Ceres sees at every iterate is
exactly N * E / 2 (N the number of points). Derivatives are automatic (dual numbers), the solver
is Levenberg-Marquardt. As in refineDivisionNewton(), p stays above -0.5 (Equation 8): a step
past it is rejected.

Stops on Ceres's criteria: relative parameter change below max(params.refineTolerance, 1e-14)
(the parameter is k1 r_max^2, of order 1 like p), relative cost change below 1e-14, or
params.maxIterations iterations.

@throws cv::Exception StsOutOfRange for p0 <= -0.5 or a bad rMax, StsNotImplemented in a build
without Ceres, StsError if Ceres fails.
*/
CV_EXPORTS RefinementResult refineDivisionCeres(const std::vector<DetectedLine>& lines, double p0,
                                                Point2d center, double rMax,
                                                const EstimationParams& params = EstimationParams());

/** @brief Stage 3 with Ceres for any DistortionModelKind: k1 (fixed centre), k1 and the centre,
k1, k2 and the centre, or k1 and k2 (fixed centre), on fixed lines and points.

The cost is E of Equation 11 as in refineDivisionCeres(). The solve is in normalised units, so
that all unknowns are of order 1 whatever the image size: k1 R^2, k2 R^4 and the centre offset
(c - c0) / R, with c0 = initial.center and R = maxRadius(imageSize, c0).

With MODEL_K1 the centre stays at initial.center and initial.k2 is kept (normally 0); with
MODEL_K1_CENTER, k2 is kept at initial.k2 and the centre moves; with MODEL_K1K2_CENTER all move;
with MODEL_K1K2, k1 and k2 move about the fixed centre initial.center.

The refined model must be one-to-one on the image: its radial map increasing on [0, r_max], r_max
measured from the refined centre (DivisionModel::isOneToOne(maxRadius(imageSize, centre))).
Otherwise the function throws StsBadArg, with a message saying that the model would fold the
image, rather than return a model that maps two image points to one.

The returned RefinementResult::p is model.pForImage(imageSize) (r_max from the refined centre).

@param lines the lines and their (distorted) points, e.g. from associateEdgePoints().
@param initial the starting model (e.g. the Hough p0 about the image centre).
@param imageSize size of the image the points come from.
@param modelKind a DistortionModelKind.
@param params params.maxIterations and params.refineTolerance bound the solve, as in
refineDivisionCeres().

@throws cv::Exception StsBadArg when the refined model would fold the image, or initial is not
one-to-one; StsOutOfRange for an unknown modelKind; StsNotImplemented in a build without Ceres;
StsError if Ceres fails.
*/
CV_EXPORTS RefinementResult refineDivisionModelCeres(const std::vector<DetectedLine>& lines,
                                                     const DivisionModel& initial, Size imageSize,
                                                     int modelKind,
                                                     const EstimationParams& params = EstimationParams());

/** @brief How far two refinements of the same lines are apart (the cross-check of
REFINE_BOTH): b minus a. */
struct CV_EXPORTS_W_SIMPLE RefinementComparison
{
    CV_WRAP RefinementComparison() : dp(0), dk1(0), dError(0), relativeErrorDifference(0), agree(true) {}
    CV_PROP_RW double dp;                      //!< b.p - a.p
    CV_PROP_RW double dk1;                     //!< b.model.k1 - a.model.k1
    CV_PROP_RW double dError;                  //!< b.error - a.error, px^2
    CV_PROP_RW double relativeErrorDifference; //!< |dError| / max(a.error, b.error); 0 when both are 0
    CV_PROP_RW bool agree;                     //!< |dp| <= the tolerance
};

/** @brief Compares two refinements, e.g. report.newton and report.ceres: they agree when their p
differ by at most @p tolerance (params.crossCheckTolerance in estimateDivisionModel()). */
CV_EXPORTS_W RefinementComparison compareRefinements(const RefinementResult& a, const RefinementResult& b,
                                                     double tolerance);

//! @}

} // namespace ld
} // namespace cv

#endif
