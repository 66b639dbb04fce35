#ifndef OPENCV_LD_REFINEMENT_HPP
#define OPENCV_LD_REFINEMENT_HPP

#include <opencv2/core.hpp>
#include <opencv2/ld/division_model.hpp>
#include <opencv2/ld/hough.hpp>
#include <opencv2/ld/params.hpp>

namespace cv {
namespace ld {

//! @addtogroup ld
//! @{

//! Outcome of one refinement of the distortion model.
struct CV_EXPORTS_W_SIMPLE RefinementResult
{
    CV_WRAP RefinementResult() : p(0), error0(0), error(0), iterations(0), timeMs(0), converged(false) {}
    CV_PROP_RW DivisionModel model; //!< the refined model
    CV_PROP_RW double p;            //!< its normalised parameter
    CV_PROP_RW double error0;       //!< E at the starting model, px^2
    CV_PROP_RW double error;        //!< E at the refined model, px^2
    CV_PROP_RW int iterations;      //!< outer iterations of the solver
    CV_PROP_RW double timeMs;       //!< wall time of the refinement
    CV_PROP_RW bool converged;      //!< the tolerance was reached before maxIterations
};

/** @brief E of Equation 11: the mean, over all points of all lines, of the squared distance of
the corrected points to the straight line that best fits them (Equation 10, closed form).
In px^2. Lines with fewer than 2 points contribute nothing. */
CV_EXPORTS double straightnessError(const std::vector<DetectedLine>& lines, const DivisionModel& model);

/** @brief Stage 3 (§4, Algorithm 2): damped Newton on E(p), starting from @p p0, with the
centre fixed at @p center and r_max = @p rMax. Derivatives are central finite differences of
step params.newtonStep; iterations stop when |p_new - p| <= params.newtonTolerance. Each
accepted step lowers E, so E(result) <= E(p0). */
CV_EXPORTS RefinementResult refineDivisionNewton(const std::vector<DetectedLine>& lines, double p0,
                                                 Point2d center, double rMax,
                                                 const EstimationParams& params = EstimationParams());

//! @}

} // namespace ld
} // namespace cv

#endif
