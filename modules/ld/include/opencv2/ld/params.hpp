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
    /** one-parameter division model about the image centre (the paper); a circular fisheye (its
    image circle inside the frame), which the paper's method does not cover, is fitted as
    MODEL_K1K2_CENTER when Ceres is there (one parameter cannot follow a fisheye's projection to
    its rim): EstimationReport::fittedModel says which */
    MODEL_K1          = 0,
    MODEL_K1_CENTER   = 1, //!< k1 and the distortion centre
    MODEL_K1K2_CENTER = 2, //!< k1, k2 and the distortion centre
    MODEL_K1K2        = 3  //!< k1 and k2 about the image centre (a lens whose centre is known)
};

//! The name of a DistortionModelKind as ld_correct's --model and JSON write it ("k1", "k1-center",
//! "k1k2-center", "k1k2"); "unknown" for any other value.
CV_EXPORTS_W String distortionModelName(int kind);

/** @brief Every parameter of the estimation, initialised to the paper's defaults
(Tables 2 and 3 of Alemán-Flores et al., IPOL 2014). Angles are in degrees, distances in pixels.

The fields are grouped by the stage that uses them. One table (src/params_table.hpp) holds, for
each, its stage, type, default, valid range, ld_correct option, C API field and help; the
constructor, validate() and the cv::FileStorage support are generated from it, and paramInfo()
describes it at run time.
*/
struct CV_EXPORTS_W_SIMPLE EstimationParams
{
    CV_WRAP EstimationParams();

    // ---- Stage 1: Canny edges (Table 2) -------------------------------------------------------
    CV_PROP_RW double cannySigma;      //!< standard deviation of the Gaussian (2.0)
    CV_PROP_RW double cannyLow;        //!< low threshold, percentile of the gradient norm (0.7)
    CV_PROP_RW double cannyHigh;       //!< high threshold, percentile of the gradient norm (0.8)
    /** Sub-pixel edge positions (true; see detectOrientedEdges). false keeps the pixel centres
    of the paper's Canny. */
    CV_PROP_RW bool   subpixelEdges;
    /** A photo whose diagonal exceeds 1621 px is estimated halved (by 2, 4, ...) until it does not,
    and the model and the report are carried back to its pixels (true): the method's constants in
    pixels (cannySigma, maxDistance, minDistanceSep, distanceStep, and the bounds on a model's
    uncertainty) are for photos of about a megapixel (src/working_scale.cpp). The pixel parameters
    above and below are then in pixels of the reduced photo. false: at the photo's own size. */
    CV_PROP_RW bool   reduceLargeImages;

    // ---- Stage 2: improved Hough transform (Table 3) ------------------------------------------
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

    // ---- Stage 3: refinement (Algorithm 2; the paper gives no values for these) --------------
    CV_PROP_RW int    refineMethod;    //!< a RefineMethod (REFINE_NEWTON)
    CV_PROP_RW int    model;           //!< a DistortionModelKind (MODEL_K1)
    /** With model = MODEL_K1 (the paper's one-parameter model): a strong barrel lens (kappa =
    k1 r_max^2 <= -0.4, where one parameter cannot follow a fisheye or action camera's projection
    to the corners) is also fitted with k2 and the centre (MODEL_K1K2_CENTER); and any other lens
    with k2 about the image centre (MODEL_K1K2: a rectilinear lens's polynomial distortion is no
    one-parameter division model). That model is kept only where the lines determine it (one
    standard deviation moves no corner by more than 1 px), it predicts lines it was not fitted to
    better than one parameter does (two-fold cross-validation: over the lines of one photo, over
    the photos of a joint estimate; a signed-rank statistic, above 0, or for k2 about the centre
    in one photo above 1.96, since there the two halves share the scene's own curved things) and
    it does not run off; EstimationReport::fittedModel says which model was returned. Needs Ceres
    (without it the rule does not run). true by default.
    false (ld_correct --one-parameter): the paper's one-parameter model is returned for every lens
    (as for exports to tools that take one coefficient). It does not affect a circular fisheye's
    disc (always MODEL_K1K2_CENTER) nor an explicit model = MODEL_K1_CENTER, MODEL_K1K2_CENTER or
    MODEL_K1K2. */
    CV_PROP_RW bool   extendStrongLenses;
    CV_PROP_RW double newtonStep;      //!< Newton: h of the finite differences of E(p) (1e-4)
    CV_PROP_RW double newtonTolerance; //!< Newton: TOL, stop when |p_new - p| <= TOL (1e-8)
    /** Ceres (REFINE_CERES, REFINE_BOTH's cross-check, the extended models): stop when the
    relative change of the unknowns is at most this (1e-8, as newtonTolerance; at least 1e-14). */
    CV_PROP_RW double refineTolerance;
    CV_PROP_RW int    maxIterations;   //!< cap on Newton / Ceres iterations (100)
    CV_PROP_RW double crossCheckTolerance; //!< REFINE_BOTH warns when |p_newton - p_ceres| exceeds it (1e-4)

    /** @brief Throws cv::Exception naming the first invalid parameter by its ld_correct option
    (ParamInfo::flag): StsBadArg for NaN or infinite values and inconsistent pairs, StsOutOfRange
    for values outside their domain. validateParams() says the same without throwing. */
    CV_WRAP void validate() const;

    //! Writes every parameter, keyed by its field name, into the FileStorage map being written;
    //! the free function write(fs, name, params) wraps them in a map.
    void write(FileStorage& fs) const;
    /** @brief Reads what write() wrote. A missing key keeps the field's current value; a value
    of the wrong type (StsParseError) or an invalid one (validate()'s code) throws naming the key,
    leaving *this unchanged. Keys it does not know are ignored. */
    void read(const FileNode& node);
};

//! FileStorage support: `fs << "params" << params;` and `fs["params"] >> params;` (a missing
//! "params" node gives @p defaultValue; a missing key, @p defaultValue's value of that field).
CV_EXPORTS void write(FileStorage& fs, const String& name, const EstimationParams& params);
CV_EXPORTS void read(const FileNode& node, EstimationParams& params,
                     const EstimationParams& defaultValue = EstimationParams());

//! The stage of the estimation a parameter belongs to.
enum ParamStage
{
    PARAM_STAGE_EDGES = 0,     //!< stage 1, Canny edges
    PARAM_STAGE_HOUGH = 1,     //!< stage 2, improved Hough transform and line association
    PARAM_STAGE_REFINEMENT = 2 //!< stage 3, refinement
};

//! How a parameter is stored in EstimationParams.
enum ParamType
{
    PARAM_TYPE_DOUBLE = 0,
    PARAM_TYPE_INT = 1,
    PARAM_TYPE_BOOL = 2,
    PARAM_TYPE_ENUM = 3 //!< an int of values 0, 1, ... named by ParamInfo::choices
};

/** @brief One estimation parameter as the table describes it. The strings are static. */
struct CV_EXPORTS ParamInfo
{
    const char* name;    //!< the field of EstimationParams and its cv::FileStorage key ("cannySigma")
    const char* flag;    //!< ld_correct's option without "--" ("canny-sigma"), the name in validate()'s
                         //!< messages; for a bool, the switch that turns it off ("pixel-edges")
    const char* cName;   //!< the field of the C API's ld_params ("canny_sigma")
    int stage;           //!< a ParamStage
    int type;            //!< a ParamType
    double defaultValue; //!< bool: 0 or 1
    double minValue;     //!< valid range: -infinity / +infinity where unbounded; rules between
    double maxValue;     //!< parameters (cannyLow <= cannyHigh, pMin <= pMax, ...) are validate()'s
    bool minExclusive;   //!< (minValue, ...: minValue itself is invalid
    bool maxExclusive;   //!< ..., maxValue): maxValue itself is invalid
    const char* choices; //!< PARAM_TYPE_ENUM: the names of the values 0, 1, ... separated by '|'; else ""
    const char* help;    //!< one line
};

//! The number of estimation parameters (the fields of EstimationParams).
CV_EXPORTS size_t paramCount();
//! Parameter @p index (< paramCount()), in the order of the fields of EstimationParams.
CV_EXPORTS const ParamInfo& paramInfo(size_t index);
//! The index of the parameter whose field name, ld_correct option or C field is @p name; -1 if none.
CV_EXPORTS int findParam(const String& name);
//! The value of parameter @p index of @p params as a double (bool: 0 or 1).
CV_EXPORTS double getParam(const EstimationParams& params, size_t index);
//! Sets parameter @p index (an int field takes (int)value, a bool value != 0); validates nothing.
CV_EXPORTS void setParam(EstimationParams& params, size_t index, double value);

/** @brief Checks @p params as EstimationParams::validate() does, without throwing.
@return true when every parameter is valid. Otherwise false, with the first invalid parameter's
field name (ParamInfo::name; findParam() gives its index) in *badName, validate()'s message in
*message and its cv::Error code in *errorCode (each optional). */
CV_EXPORTS bool validateParams(const EstimationParams& params, String* badName = 0, String* message = 0,
                               int* errorCode = 0);

//! @}

} // namespace ld
} // namespace cv

#endif
