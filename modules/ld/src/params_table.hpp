// The estimation parameters, written once. Everything else about them is generated from this
// list: EstimationParams' constructor, validate() and its cv::FileStorage read/write
// (params.cpp), the public descriptors cv::ld::paramInfo() (so ld_correct's options and --help),
// and the C API's copies between ld_params and EstimationParams and its ld_param_describe()
// (capi/src/ld_c_params.cpp, which fails to compile when ld.h's ld_params lacks a C field
// named here).
// Tests check the rest against it: the fields of params.hpp (a static_assert in params.cpp), the
// Python and Go bindings, ld_correct --help and doc/parameters.md.
//
// Private: not installed. Include it, define LD_PARAM, expand LD_PARAMS_TABLE(LD_PARAM).
//
// X(stage, type, field, flag, cField, def, lo, hi, bounds, choices, help)
//   stage    EDGES, HOUGH or REFINEMENT (cv::ld::ParamStage); the table is in the order of the
//            fields of EstimationParams, which params.hpp groups by stage
//   type     DOUBLE, INT, BOOL or ENUM (cv::ld::ParamType); ENUM is an int of values 0, 1, ...
//   field    the member of cv::ld::EstimationParams, also its cv::FileStorage key
//   flag     ld_correct's option (without "--"), and the name validate()'s messages give; for a
//            BOOL, the switch that turns it off (every boolean is on by default)
//   cField   the member of ld.h's ld_params (appended ones at its end, ABI rule 2)
//   def      the default: the paper's Tables 2 and 3 where it gives one
//   lo, hi   the valid range (LD_PARAM_INF: no bound on that side); rules between parameters are
//            in params.cpp's checkPairs()
//   bounds   CLOSED [lo, hi], OPEN_LO (lo, hi], OPEN_HI [lo, hi)
//   choices  ENUM: the names of the values 0, 1, ... separated by '|' (ld_correct's words); else ""
//   help     one line (ld_correct --help, ld_param_info.help): at most 52 characters
#ifndef LD_PARAMS_TABLE_HPP
#define LD_PARAMS_TABLE_HPP

#include <cmath>

#define LD_PARAM_INF HUGE_VAL

// clang-format off
#define LD_PARAMS_TABLE(X) \
    /* ---- stage 1: Canny edges (Table 2) ---- */ \
    X(EDGES, DOUBLE, cannySigma, "canny-sigma", canny_sigma, 2.0, 1e-3, 100.0, CLOSED, "", \
      "standard deviation of the Gaussian (px)") \
    X(EDGES, DOUBLE, cannyLow, "canny-low", canny_low, 0.7, 0.0, 1.0, CLOSED, "", \
      "low Canny threshold, percentile of |gradient|") \
    X(EDGES, DOUBLE, cannyHigh, "canny-high", canny_high, 0.8, 0.0, 1.0, OPEN_HI, "", \
      "high Canny threshold, percentile of |gradient|") \
    X(EDGES, BOOL, subpixelEdges, "pixel-edges", subpixel_edges, 1, 0, 1, CLOSED, "", \
      "sub-pixel edge points, not pixel centres (paper)") \
    /* working_scale.cpp: the method's constants are in pixels of a photo of about a megapixel */ \
    X(EDGES, BOOL, reduceLargeImages, "full-resolution", reduce_large_images, 1, 0, 1, CLOSED, "", \
      "estimate a large photo halved (diagonal <= 1621)") \
    /* ---- stage 2: improved Hough transform (Table 3) ---- */ \
    X(HOUGH, DOUBLE, maxDistance, "max-distance", max_distance, 3.0, 1e-3, 1000.0, CLOSED, "", \
      "max point-to-line distance max_d (px)") \
    X(HOUGH, DOUBLE, maxAngle, "max-angle", max_angle, 2.0, 1e-3, 45.0, CLOSED, "", \
      "max point/line orientation difference (deg)") \
    X(HOUGH, INT, maxLines, "max-lines", max_lines, 30, 1, 10000, CLOSED, "", \
      "number N of most voted lines") \
    /* the steps bound the work: 1e-3 deg is 180000 angle rows, 0.01 px a 100x finer distance axis */ \
    X(HOUGH, DOUBLE, angleStep, "angle-step", angle_step, 0.1, 1e-3, 10.0, CLOSED, "", \
      "Hough angle resolution (deg)") \
    X(HOUGH, DOUBLE, distanceStep, "distance-step", distance_step, 1.0, 1e-2, 100.0, CLOSED, "", \
      "Hough distance resolution (px)") \
    /* p > -0.5: below, the model is not one-to-one (Equation 8) */ \
    X(HOUGH, DOUBLE, pMin, "p-min", p_min, 0.0, -0.5, LD_PARAM_INF, OPEN_LO, "", \
      "smallest normalised distortion p (> -0.5)") \
    X(HOUGH, DOUBLE, pMax, "p-max", p_max, 3.0, -LD_PARAM_INF, 100.0, CLOSED, "", \
      "largest normalised distortion p") \
    X(HOUGH, DOUBLE, pStep, "p-step", p_step, 0.1, 0.0, LD_PARAM_INF, OPEN_LO, "", \
      "step of p in the Hough space") \
    X(HOUGH, INT, minLength, "min-length", min_length, 5, 2, LD_PARAM_INF, CLOSED, "", \
      "fewest points a kept line may have") \
    X(HOUGH, DOUBLE, minAngleSep, "min-angle-sep", min_angle_sep, 2.0, 0.0, 90.0, CLOSED, "", \
      "min_dif_o: orientation separation of lines (deg)") \
    X(HOUGH, DOUBLE, minDistanceSep, "min-distance-sep", min_distance_sep, 20.0, 0.0, 1e6, CLOSED, "", \
      "min_dif_d: distance separation of lines (px)") \
    X(HOUGH, BOOL, fastSearch, "exhaustive-search", fast_search, 1, 0, 1, CLOSED, "", \
      "coarse-to-fine search of p, not every p (paper)") \
    /* ---- stage 3: refinement (Algorithm 2; the paper gives no values for these) ---- */ \
    X(REFINEMENT, ENUM, refineMethod, "refine", refine_method, 0, 0, 2, CLOSED, "newton|ceres|both", \
      "refinement: newton (Algorithm 2), ceres, or both") \
    X(REFINEMENT, ENUM, model, "model", model, 0, 0, 3, CLOSED, "k1|k1-center|k1k2-center|k1k2", \
      "model fitted (past k1: needs Ceres)") \
    X(REFINEMENT, BOOL, extendStrongLenses, "one-parameter", extend_strong_lenses, 1, 0, 1, CLOSED, "", \
      "k2 (and for strong lenses the centre) if determined") \
    X(REFINEMENT, DOUBLE, newtonStep, "newton-step", newton_step, 1e-4, 1e-12, 0.1, CLOSED, "", \
      "Newton: finite-difference step h of E(p)") \
    X(REFINEMENT, DOUBLE, newtonTolerance, "newton-tolerance", newton_tolerance, 1e-8, 0.0, 1.0, CLOSED, "", \
      "Newton: stop when |p_new - p| <= this") \
    X(REFINEMENT, DOUBLE, refineTolerance, "refine-tolerance", refine_tolerance, 1e-8, 0.0, 1.0, CLOSED, "", \
      "Ceres: stop when the relative change of p <= this") \
    X(REFINEMENT, INT, maxIterations, "max-iterations", max_iterations, 100, 1, 100000, CLOSED, "", \
      "cap on refinement iterations") \
    X(REFINEMENT, DOUBLE, crossCheckTolerance, "cross-check-tolerance", cross_check_tolerance, 1e-4, 0.0, 1e6, \
      CLOSED, "", "refine both: warn past this |p_newton - p_ceres|")
// clang-format on

#endif
