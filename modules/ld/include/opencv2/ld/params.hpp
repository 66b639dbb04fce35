#ifndef OPENCV_LD_PARAMS_HPP
#define OPENCV_LD_PARAMS_HPP

#include <opencv2/core.hpp>

namespace cv {
namespace ld {

//! @addtogroup ld
//! @{

//! How stage 3 refines p0 (issue: Ceres cross-check).
enum RefineMethod
{
    REFINE_NEWTON = 0, //!< damped Newton on E(p), the paper's Algorithm 2
    REFINE_CERES  = 1, //!< Ceres on the same cost (needs a build with Ceres)
    REFINE_BOTH   = 2  //!< both; Newton's result is used, Ceres cross-checks it (one-parameter model;
                       //!< the extended models are always refined by Ceres)
};

//! Which distortion model stage 3 fits (models past k1 need Ceres).
enum DistortionModelKind
{
    MODEL_K1          = 0, //!< one-parameter division model about the image centre (the paper)
    MODEL_K1_CENTER   = 1, //!< k1 and the distortion centre
    MODEL_K1K2_CENTER = 2  //!< k1, k2 and the distortion centre
};

/** @brief Every parameter of the estimation, initialised to the paper's defaults
(Tables 2 and 3 of Alemán-Flores et al., IPOL 2014). Angles are in degrees, distances in pixels.
*/
struct CV_EXPORTS_W_SIMPLE EstimationParams
{
    CV_WRAP EstimationParams();

    // Stage 1: Canny edges (Table 2)
    CV_PROP_RW double cannySigma;      //!< standard deviation of the Gaussian (2.0)
    CV_PROP_RW double cannyLow;        //!< low threshold, percentile of the gradient norm (0.7)
    CV_PROP_RW double cannyHigh;       //!< high threshold, percentile of the gradient norm (0.8)
    /** Sub-pixel edge positions (true; see detectOrientedEdges). false keeps the pixel centres
    of the paper's Canny. */
    CV_PROP_RW bool   subpixelEdges;

    // Stage 2: improved Hough transform (Table 3)
    CV_PROP_RW double maxDistance;     //!< max_d, point-to-line distance for association (3.0)
    CV_PROP_RW double maxAngle;        //!< delta_alpha, point/line orientation difference (2.0 deg)
    CV_PROP_RW int    maxLines;        //!< N, number of most voted lines (30)
    CV_PROP_RW double angleStep;       //!< Hough angle resolution (0.1 deg)
    CV_PROP_RW double distanceStep;    //!< Hough distance resolution (1.0 px)
    CV_PROP_RW double pMin;            //!< smallest normalised distortion p (0.0); > -0.5
    CV_PROP_RW double pMax;            //!< largest p (3.0)
    CV_PROP_RW double pStep;           //!< delta_p, step of p in the Hough space (0.1)
    CV_PROP_RW int    minLength;       //!< min_length, fewest points a kept line may have (5)
    CV_PROP_RW double minAngleSep;     //!< min_dif_o, orientation separation of two lines (2 deg)
    CV_PROP_RW double minDistanceSep;  //!< min_dif_d, distance separation of two lines (20 px)
    /** Search of p in the Hough space. true (default): a coarse-to-fine search that ranks the
    coarse values of p (0.5 apart) by the votes of a quarter of the edge points (down to an eighth
    on large images), then scores about 7 of the 31 values of the default grid in full (the others
    are NaN in HoughResult::scores) and finds the p0 the exhaustive search finds, at a third to a
    half of its cost. Images where a coarse pass cannot be trusted (fewer than 25000 edge points,
    or a coarse score curve flatter than 15 %) are voted at every p. Tested against the exhaustive
    search, the oracle: same p0 and lines on 760 synthetic scenes (whole and cropped, 320x240 to
    3840x2160) and building.png.
    false: every p of the grid is voted, as the paper's Algorithm 1 does, and the scores are the
    whole curve of Figure 1 (ld_correct --exhaustive-search). */
    CV_PROP_RW bool   fastSearch;

    // Stage 3: refinement (Algorithm 2; the paper gives no values for these)
    CV_PROP_RW int    refineMethod;    //!< a RefineMethod (REFINE_NEWTON)
    CV_PROP_RW int    model;           //!< a DistortionModelKind (MODEL_K1)
    CV_PROP_RW double newtonStep;      //!< h of the finite differences of E(p) (1e-4)
    CV_PROP_RW double newtonTolerance; //!< TOL, stop when |p_new - p| <= TOL (1e-8)
    CV_PROP_RW int    maxIterations;   //!< cap on Newton / Ceres iterations (100)
    CV_PROP_RW double crossCheckTolerance; //!< REFINE_BOTH warns when |p_newton - p_ceres| exceeds it (1e-4)

    /** @brief Throws cv::Exception naming the first invalid parameter: StsBadArg for NaN or
    infinite values and inconsistent pairs, StsOutOfRange for values outside their domain. */
    CV_WRAP void validate() const;
};

//! @}

} // namespace ld
} // namespace cv

#endif
