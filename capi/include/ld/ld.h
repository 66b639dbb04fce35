/*
 * ld.h - the flat C API of ld: automatic radial lens distortion correction from one photograph
 * (one-parameter division model; Aleman-Flores, Alvarez, Gomez, Santana-Cedres, IPOL 2014).
 *
 * C99, usable from C++ and from any language with a C foreign-function interface. No C++ type and
 * no exception crosses this interface.
 *
 * ------------------------------------------------------------------------------------------------
 * ABI RULES
 * ------------------------------------------------------------------------------------------------
 *  1. The shared library is libld_c.so.N with N = LD_VERSION_MAJOR. Within one N, no function is
 *     removed or changes signature, no enumerator changes value, no struct field moves or changes
 *     type. A program built against version N.a runs with any library N.b, b >= a; a program that
 *     needs something new checks ld_version() at run time.
 *  2. Every struct the caller passes carries `struct_size`, set by the caller to sizeof(that struct)
 *     as its header declares it, before any call (also for structs the library fills). Structs only
 *     grow, by fields appended at the end. The library accepts any size from the first released
 *     layout up to its own; fields past the caller's struct_size take their defaults on input and
 *     are not written on output. A size outside that range fails with LD_ERROR_STRUCT_SIZE.
 *  3. Handles (ld_result, ld_undistorter) are opaque: their layout is never part of the ABI.
 *  4. New status codes may be added: treat any code other than LD_OK as a failure.
 *
 * ------------------------------------------------------------------------------------------------
 * OWNERSHIP
 * ------------------------------------------------------------------------------------------------
 *  - Image memory always belongs to the caller. ld_image is a view (no copy is made); the library
 *    reads or writes it only during the call it is passed to and keeps no pointer to it.
 *  - A handle returned through `T** out` belongs to the caller, who releases it with the matching
 *    ld_*_destroy (NULL-safe). On failure *out is set to NULL and nothing needs releasing.
 *  - Pointers returned by accessors (ld_result_line_points_ptr, ld_result_scores_ptr,
 *    ld_result_warning) point into the handle: valid while the handle lives, never freed by the
 *    caller.
 *  - Copying accessors write into caller buffers of a stated capacity; *count always receives the
 *    number of elements available, so a call with NULL buffers asks the size.
 *  - ld_last_error_message() and ld_status_string() return library-owned strings.
 *
 * ------------------------------------------------------------------------------------------------
 * THREAD SAFETY
 * ------------------------------------------------------------------------------------------------
 *  - Every function may be called from any thread. Concurrent calls on different handles, or with
 *    no handle, are safe.
 *  - A handle is never modified after its creation, so concurrent calls with the same handle are
 *    also safe, except ld_*_destroy, which must not run while another call uses that handle.
 *  - Estimates may use worker threads internally (OpenCV's parallel_for_).
 *
 * ------------------------------------------------------------------------------------------------
 * ERRORS
 * ------------------------------------------------------------------------------------------------
 *  - Every function that can fail returns an ld_status; LD_OK is 0.
 *  - ld_last_error_message() gives the detail of the last call on the calling thread that returned
 *    a status: it names the function and the offending argument (e.g. "ld_estimate: image->stride
 *    (10) is smaller than a row (16 bytes)"), and is "" after a success.
 *  - On failure, output structs are left with their defaults (zeros) and handles set to NULL,
 *    except where a function says otherwise.
 *
 * Conventions of ld: pixel centres are at integer coordinates; the default distortion centre is
 * the image centre ((w-1)/2, (h-1)/2); the model maps a distorted point x to the corrected point
 * c + (x - c) / (1 + k1 r^2 + k2 r^4); p = -k1 rmax^2 / (1 + k1 rmax^2) with rmax the distance
 * from the centre to the farthest image corner; angles are in degrees except where stated.
 */
#ifndef LD_LD_H
#define LD_LD_H

#include <stddef.h>

/* ---- version ------------------------------------------------------------------------------ */

#define LD_VERSION_MAJOR 0
#define LD_VERSION_MINOR 1
#define LD_VERSION_PATCH 0
/** Encodes a version as one integer, MAJOR * 10000 + MINOR * 100 + PATCH. */
#define LD_MAKE_VERSION(major, minor, patch) ((major) * 10000 + (minor) * 100 + (patch))
/** The version of this header. Compare with ld_version(), the version of the library. */
#define LD_VERSION LD_MAKE_VERSION(LD_VERSION_MAJOR, LD_VERSION_MINOR, LD_VERSION_PATCH)

#if defined(_WIN32) && defined(LD_C_SHARED)
#  if defined(LD_C_BUILDING)
#    define LD_API __declspec(dllexport)
#  else
#    define LD_API __declspec(dllimport)
#  endif
#elif defined(__GNUC__) && defined(LD_C_BUILDING)
#  define LD_API __attribute__((visibility("default")))
#else
#  define LD_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- status ------------------------------------------------------------------------------- */

/** Result of every call that can fail. Values are stable (ABI rule 1). */
typedef enum ld_status {
    LD_OK = 0,
    LD_ERROR_NULL_ARGUMENT = 1,      /**< a required pointer is NULL */
    LD_ERROR_INVALID_ARGUMENT = 2,   /**< a value is NaN/infinite, inconsistent, misaligned, ... */
    LD_ERROR_OUT_OF_RANGE = 3,       /**< a value is outside its domain (parameter, index, p) */
    LD_ERROR_BAD_SIZE = 4,           /**< an image size or stride is impossible or does not match */
    LD_ERROR_UNSUPPORTED_FORMAT = 5, /**< channels or depth ld does not handle */
    LD_ERROR_NO_LINES = 6,           /**< the image holds no usable straight line */
    LD_ERROR_NOT_IMPLEMENTED = 7,    /**< a feature missing from this build (e.g. Ceres) */
    LD_ERROR_STRUCT_SIZE = 8,        /**< a struct_size this library does not know */
    LD_ERROR_BUFFER_TOO_SMALL = 9,   /**< an output buffer or image is smaller than needed */
    LD_ERROR_OUT_OF_MEMORY = 10,     /**< an allocation failed */
    LD_ERROR_INTERNAL = 11           /**< anything else; the message says what */
} ld_status;

/** The name of a status, e.g. "LD_ERROR_NO_LINES"; "LD_STATUS_UNKNOWN" for other values. Never
 * NULL; static storage. */
LD_API const char* ld_status_string(ld_status status);

/** Detail of the last call on this thread that returned an ld_status ("" after a success). Never
 * NULL. Valid until the next ld_* call on this thread. */
LD_API const char* ld_last_error_message(void);

/** The library's version, as LD_MAKE_VERSION makes it (LD_VERSION of the header it was built
 * from). */
LD_API int ld_version(void);

/* ---- images ------------------------------------------------------------------------------- */

/** Depth of one sample of an image. */
typedef enum ld_depth {
    LD_DEPTH_8U = 0,  /**< unsigned 8-bit */
    LD_DEPTH_16U = 1, /**< unsigned 16-bit, native endianness */
    LD_DEPTH_32F = 2  /**< 32-bit float, native endianness; for estimation every sample must be
                           finite with |v| <= 1e18 (any scale works: edges are found by percentiles) */
} ld_depth;

/** A view of caller memory holding an image; nothing is copied.
 *
 * Pixel (x, y), channel c, is at data + y * stride + (x * channels + c) * bytes_per_sample.
 * Rows are stored top to bottom; channels are interleaved (1: gray, 3: BGR, 4: BGRA). */
typedef struct ld_image {
    size_t struct_size; /**< sizeof(ld_image) */
    void* data;         /**< first pixel; aligned to bytes_per_sample. Read-only for inputs. */
    size_t size;        /**< bytes available at data: at least stride * (height - 1) + a row */
    int width;          /**< pixels, > 0 */
    int height;         /**< pixels, > 0 */
    ptrdiff_t stride;   /**< bytes from one row to the next: >= a row, a multiple of the sample size */
    int channels;       /**< 1, 3 or 4 */
    int depth;          /**< an ld_depth */
} ld_image;

/* ---- estimation parameters ---------------------------------------------------------------- */

/** Refinement of stage 3. */
typedef enum ld_refine_method {
    LD_REFINE_NEWTON = 0, /**< damped Newton on E(p), the paper's Algorithm 2 */
    LD_REFINE_CERES = 1,  /**< Ceres on the same cost (builds with Ceres) */
    LD_REFINE_BOTH = 2    /**< Newton, cross-checked by Ceres */
} ld_refine_method;

/** Model fitted in stage 3. */
typedef enum ld_model_kind {
    LD_MODEL_K1 = 0,          /**< one-parameter division model about the image centre (paper) */
    LD_MODEL_K1_CENTER = 1,   /**< k1 and the distortion centre */
    LD_MODEL_K1K2_CENTER = 2, /**< k1, k2 and the distortion centre */
    LD_MODEL_K1K2 = 3         /**< k1 and k2 about the image centre */
} ld_model_kind;

/** Every parameter of the estimation. ld_params_init sets the paper's defaults (Tables 2 and 3,
 * given in brackets); the library validates all of them and names the first bad one
 * ("params->field: ..."). ld_param_describe() describes each field (range, default, help). */
typedef struct ld_params {
    size_t struct_size;           /**< sizeof(ld_params), set before ld_params_init */
    /* stage 1: Canny edges */
    double canny_sigma;           /**< Gaussian standard deviation, px (2.0) */
    double canny_low;             /**< low hysteresis threshold, percentile of the gradient (0.7) */
    double canny_high;            /**< high threshold, percentile in [canny_low, 1) (0.8) */
    /* stage 2: improved Hough transform */
    double max_distance;          /**< point-to-line distance for association, px (3.0) */
    double max_angle;             /**< point/line orientation difference, degrees (2.0) */
    int max_lines;                /**< number of most voted lines N (30) */
    double angle_step;            /**< Hough angle resolution, degrees (0.1) */
    double distance_step;         /**< Hough distance resolution, px (1.0) */
    double p_min;                 /**< smallest p of the Hough grid, > -0.5 (0.0) */
    double p_max;                 /**< largest p, >= p_min (3.0) */
    double p_step;                /**< step of p, > 0 (0.1) */
    int min_length;               /**< fewest points of a kept line (5) */
    double min_angle_sep;         /**< orientation separation of two lines, degrees (2.0) */
    double min_distance_sep;      /**< distance separation of two lines, px (20.0) */
    int fast_search;              /**< 1: coarse to fine (1); 0: every p of the grid (paper) */
    /* stage 3: refinement */
    int refine_method;            /**< an ld_refine_method (LD_REFINE_NEWTON) */
    int model;                    /**< an ld_model_kind (LD_MODEL_K1) */
    double newton_step;           /**< finite-difference step of E(p) (1e-4) */
    double newton_tolerance;      /**< stop when |p_new - p| <= this (1e-8) */
    int max_iterations;           /**< cap on refinement iterations (100) */
    double cross_check_tolerance; /**< LD_REFINE_BOTH warns past this |p_newton - p_ceres| (1e-4) */
    /* Appended after the first layout (ABI rule 2: a caller whose struct_size ends at
     * cross_check_tolerance still works; the fields below then keep their defaults). */
    int subpixel_edges;           /**< stage 1: 1: sub-pixel edge points (1); 0: pixel centres (paper) */
    double refine_tolerance;      /**< stage 3: Ceres stops when the relative change of p is at most
                                       this (1e-8; newton_tolerance is Newton's) */
    /* Appended after refine_tolerance (ABI rule 2: a caller whose struct_size ends there keeps its
     * default). */
    int extend_strong_lenses;     /**< stage 3, with model LD_MODEL_K1: 1: a strong barrel lens
                                       (kappa <= -0.4) is also fitted with k2 and the centre, and
                                       any other lens with k2 about the image centre, kept where
                                       the lines determine it and it predicts held-out lines
                                       (photos) better, in one photo significantly so (1; needs
                                       Ceres); 0: the one-parameter model for every lens (paper) */
    /* Appended after extend_strong_lenses (ABI rule 2). */
    int reduce_large_images;      /**< 1: a photo whose diagonal exceeds 1621 px is estimated
                                       halved (by 2, 4, ...) until it does not, the model and the
                                       report in the photo's pixels; the pixel parameters are then
                                       in the reduced photo's pixels (1); 0: at full size */
} ld_params;

/** Sets every field of *params to its default. params->struct_size must be set first:
 *     ld_params params; params.struct_size = sizeof params; ld_params_init(&params); */
LD_API ld_status ld_params_init(ld_params* params);

/* ---- the model ---------------------------------------------------------------------------- */

/** A division model: x_corrected = c + (x - c) / (1 + k1 r^2 + k2 r^4), r = |x - c|. */
typedef struct ld_model {
    size_t struct_size; /**< sizeof(ld_model) */
    double k1;          /**< px^-2 */
    double k2;          /**< px^-4; 0 for the one-parameter model */
    double cx, cy;      /**< distortion centre, px */
    double p;           /**< normalised parameter for the image it was made for (output only: the
                             library never reads it) */
} ld_model;

/** The one-parameter model of normalised parameter p for a width x height image, centred on the
 * image centre. p must be > -0.5 (Equation 8 of the paper). */
LD_API ld_status ld_model_from_p(double p, int width, int height, ld_model* model);

/* ---- estimation --------------------------------------------------------------------------- */

/** The figures of an estimate. */
typedef struct ld_report {
    size_t struct_size;          /**< sizeof(ld_report) */
    int width, height;           /**< image size */
    int lines_found;             /**< 1 on success; 0 when the estimate found no line */
    double r_max;                /**< distance from the centre to the farthest corner, px */
    double p0;                   /**< best p of the Hough grid */
    double p;                    /**< refined p */
    double k1;                   /**< refined k1 */
    double cx, cy;               /**< distortion centre */
    double error0;               /**< E(p0), px^2 (Equation 11) */
    double error;                /**< E(p), px^2 */
    int num_edge_points;         /**< edge points of stage 1 */
    int num_lines;               /**< lines kept */
    int num_points;              /**< edge points on those lines */
    int iterations;              /**< refinement iterations */
    int converged;               /**< 1 when the refinement reached its tolerance */
    double time_edges_ms;        /**< stage 1 */
    double time_hough_ms;        /**< stage 2, voting */
    double time_association_ms;  /**< stage 2, points to lines */
    double time_refine_ms;       /**< stage 3 */
    double time_total_ms;        /**< the whole estimate */
    /* Appended after the first layout (ABI rule 2: a caller whose struct_size ends at
     * time_total_ms still works and gets the fields above only). How far to trust the estimate
     * (doc/confidence.md): */
    int refined_by;              /**< the ld_refine_method whose solver produced the model (NEWTON or
                                      CERES); iterations and converged are that solver's */
    int fitted_model;            /**< the ld_model_kind of the model returned (LD_MODEL_K1 when an
                                      extended model could not be fitted: see the warnings) */
    double p_std;                /**< standard deviation of p */
    double corner_px;            /**< what one p_std moves the farthest corner by, px (zoom removed) */
    double reach;                /**< how far the lines' points reach, fraction of r_max (90th pct.) */
    double line_agreement;       /**< sqrt of the reduced chi-square of each line's own p (1: agree) */
    double line_spread_p;        /**< spread of the p each line alone prefers */
    double peak_prominence;      /**< relief of the Hough score curve, 1 - lowest / best */
    double p_searched_min;       /**< the range of p the Hough stage searched (it grows while the */
    double p_searched_max;       /**< best p is at one of its ends) */
    int at_range_end;            /**< 1: the best p of the grid is still at an end of that range */
    int reliable;                /**< 1: no reason to doubt the model; 0: see the "unreliable: "
                                      warnings (ld_result_warning) */
    double center_std_x;         /**< standard deviation of the centre, px (extended models; 0 for k1) */
    double center_std_y;
    double k2_std;               /**< standard deviation of k2 (LD_MODEL_K1K2_CENTER, LD_MODEL_K1K2; 0
                                      otherwise) */
    /* Appended (ABI rule 2). A circular fisheye: its singular circle lies inside the frame, so it
     * has no p (p and p_std are NaN) and kappa describes it; p0 and the Hough curve are then p
     * about search_radius, the disc of the image circle the estimate used. */
    double kappa;                /**< k1 r_max^2 (p = -kappa / (1 + kappa) where kappa > -1) */
    double kappa_std;            /**< standard deviation of kappa */
    double image_circle_radius;  /**< a circular fisheye's image circle, px about the centre; 0: none */
    double search_radius;        /**< the radius p0 and the Hough curve's p are about (r_max, or the disc) */
    /* Appended (ABI rule 2). */
    double image_px;             /**< what one standard deviation of the model moves the photo's pixels
                                      by, RMS over the frame, px (zoom removed); a strong lens's extended
                                      model is judged by it (doc/confidence.md) */
    /* Appended (ABI rule 2). */
    int working_width;           /**< the size the estimate worked at: the photo's, or a photo whose */
    int working_height;          /**< diagonal exceeds 1621 px halved until it does not
                                      (reduce_large_images); every figure in px is the photo's */
} ld_report;

/** Opaque, immutable outcome of an estimate: the report, the lines and their points, the Hough
 * score curve. Release with ld_result_destroy. */
typedef struct ld_result ld_result;

/** Estimates the division model of a photograph (stages 1-3 of the paper).
 *
 * @param image  the photograph (1, 3 or 4 channels of 8U, 16U or 32F), at least 8x8.
 * @param params NULL for the defaults.
 * @param model  optional (NULL): receives the model and its p; its centre is the image centre
 *               unless params->model estimates the centre too.
 * @param report optional: receives the figures. On LD_ERROR_NO_LINES it is filled as far as the
 *               estimate went (lines_found = 0, num_edge_points, p0, ...).
 * @param result optional: receives a handle with the lines and the score curve; NULL on failure.
 * @return LD_OK; LD_ERROR_NO_LINES when the image holds no usable line (uniform, noise, ...); an
 *         error naming the bad argument otherwise. */
LD_API ld_status ld_estimate(const ld_image* image, const ld_params* params, ld_model* model,
                             ld_report* report, ld_result** result);

/** Releases a result; NULL does nothing. */
LD_API void ld_result_destroy(ld_result* result);

/** The model and the report of an estimate. */
LD_API ld_status ld_result_model(const ld_result* result, ld_model* model);
LD_API ld_status ld_result_report(const ld_result* result, ld_report* report);

/** Number of lines kept by the estimate. */
LD_API ld_status ld_result_line_count(const ld_result* result, size_t* count);

/** Line `index` (< count): cos(angle) x + sin(angle) y + distance = 0 in corrected coordinates,
 * angle in RADIANS in [0, pi), distance in px; its Hough votes and its number of points. Each
 * output pointer is optional. */
LD_API ld_status ld_result_line(const ld_result* result, size_t index, double* angle, double* distance,
                                double* votes, size_t* num_points);

/** Copies the edge points of line `index` (distorted image coordinates) into xy as interleaved
 * x, y doubles. capacity is in points. *count (required) receives the number of points; xy may be
 * NULL to ask it. LD_ERROR_BUFFER_TOO_SMALL when xy is given and capacity < *count. */
LD_API ld_status ld_result_line_points(const ld_result* result, size_t index, double* xy, size_t capacity,
                                       size_t* count);

/** The points of line `index` without a copy: *xy points to *count interleaved x, y floats
 * owned by the result. */
LD_API ld_status ld_result_line_points_ptr(const ld_result* result, size_t index, const float** xy,
                                           size_t* count);

/** The Hough score curve (Figure 1 of the paper): for each p of the grid, the summed votes of its
 * best lines (NaN where a fast search skipped p). Either buffer may be NULL; capacity is in
 * elements; *count (required) receives the length. */
LD_API ld_status ld_result_scores(const ld_result* result, double* p_values, double* scores, size_t capacity,
                                  size_t* count);

/** The same without a copy: arrays of *count doubles owned by the result. */
LD_API ld_status ld_result_scores_ptr(const ld_result* result, const double** p_values, const double** scores,
                                      size_t* count);

/** Warnings of the estimate (e.g. Newton and Ceres disagree). */
LD_API ld_status ld_result_warning_count(const ld_result* result, size_t* count);
LD_API ld_status ld_result_warning(const ld_result* result, size_t index, const char** text);

/* ---- undistortion ------------------------------------------------------------------------- */

/** Interpolation of the corrected image (values are OpenCV's). */
typedef enum ld_interpolation {
    LD_INTERP_NEAREST = 0,
    LD_INTERP_LINEAR = 1,
    LD_INTERP_CUBIC = 2,
    LD_INTERP_LANCZOS4 = 4
} ld_interpolation;

/** How the corrected image is made. */
typedef struct ld_undistort_options {
    size_t struct_size; /**< sizeof(ld_undistort_options), set before ld_undistort_options_init */
    double alpha;       /**< framing: < 0 keeps the model's coordinates (the paper's, -1); 0 shows
                             only valid pixels; 1 shows every input pixel; between interpolates */
    int output_width;   /**< 0: the input's */
    int output_height;  /**< 0: the input's */
    int interpolation;  /**< an ld_interpolation (LD_INTERP_LINEAR) */
    double border_value; /**< value of every channel where no input pixel maps (0) */
    /* Appended (ABI rule 2): */
    double fov_deg;     /**< a model whose singular circle lies inside the frame (a circular fisheye,
                             kappa <= -1) is framed to this field of view across the output's
                             diagonal, in (0, 180) degrees; 0 (as a zeroed struct has it) means the
                             default, 120; alpha then does not apply */
} ld_undistort_options;

/** Sets the defaults; options->struct_size must be set first. */
LD_API ld_status ld_undistort_options_init(ld_undistort_options* options);

/** Corrects src into the caller's dst (stage 4 of the paper). dst must have src's channels and
 * depth and the output size (options' output_width x output_height, or src's size); src and dst
 * may be the same buffer. options may be NULL (defaults). The model must be one-to-one on src. */
LD_API ld_status ld_undistort(const ld_image* src, const ld_image* dst, const ld_model* model,
                              const ld_undistort_options* options);

/** Opaque, immutable maps that correct width x height frames with one model. */
typedef struct ld_undistorter ld_undistorter;

/** Computes the maps once, for any number of ld_undistorter_apply calls. */
LD_API ld_status ld_undistorter_create(const ld_model* model, int width, int height,
                                       const ld_undistort_options* options, ld_undistorter** undistorter);

/** Corrects one frame; src is width x height (as created), dst the output size, same channels and
 * depth. Same result as ld_undistort with the same model and options. */
LD_API ld_status ld_undistorter_apply(const ld_undistorter* undistorter, const ld_image* src,
                                      const ld_image* dst);

/** The input and output sizes of an undistorter; each pointer optional. */
LD_API ld_status ld_undistorter_size(const ld_undistorter* undistorter, int* width, int* height,
                                     int* output_width, int* output_height);

/** Releases an undistorter; NULL does nothing. */
LD_API void ld_undistorter_destroy(ld_undistorter* undistorter);

/* ---- points ------------------------------------------------------------------------------- */

/** Corrects `count` points (interleaved x, y doubles): dst = model applied to src. dst may equal
 * src. NULL arrays are allowed only when count is 0. */
LD_API ld_status ld_undistort_points(const ld_model* model, const double* src, double* dst, size_t count);

/** The inverse: distorted positions of corrected points; NaN for points with none (beyond the
 * fold of a pincushion model). */
LD_API ld_status ld_distort_points(const ld_model* model, const double* src, double* dst, size_t count);

/* ---- joint estimates, model files, OpenCV's camera models (capi/src/ld_c_io.cpp) ----------- */

/** Opaque, immutable outcome of ld_estimate_joint: the joint estimate and each image's share in
 * it, all readable through the ld_result accessors. Release with ld_joint_result_destroy. */
typedef struct ld_joint_result ld_joint_result;

/** Estimates one division model from several images of one camera and lens (same size, same
 * distortion): the lines of every image feed one estimate (cv::ld::estimateDivisionModelJoint).
 * The p grid is always searched in full (params->fast_search is ignored). With LD_MODEL_K1 and two
 * images or more, a strong barrel lens (kappa = k1 r_max^2 <= -0.4) is fitted with k2 and the
 * centre too, and any other lens with k2 about the image centre (LD_MODEL_K1K2), kept where the
 * lines determine them and predict the other photos' lines better (report->fitted_model says which
 * model was returned); LD_MODEL_K1_CENTER, LD_MODEL_K1K2_CENTER and LD_MODEL_K1K2 fit that model
 * (they need Ceres: else LD_ERROR_NOT_IMPLEMENTED). One image gives the model ld_estimate gives.
 *
 * @param images array of `count` (>= 1) pointers to images of one size, each as ld_estimate takes.
 * @param params NULL for the defaults.
 * @param model, report optional, as ld_estimate's: the joint model, and the joint figures (p0
 *               maximises the score summed over the images; num_* are totals). On
 *               LD_ERROR_NO_LINES (no image has a usable line) the report is filled as far as the
 *               estimate went.
 * @param result optional: receives the handle; NULL on failure.
 * @return LD_OK; LD_ERROR_BAD_SIZE when the images differ in size (the message names the first
 *         that differs); the errors of ld_estimate, naming the image (images[i]) at fault. */
LD_API ld_status ld_estimate_joint(const ld_image* const* images, size_t count, const ld_params* params,
                                   ld_model* model, ld_report* report, ld_joint_result** result);

/** Releases a joint result and every ld_result it holds; NULL does nothing. */
LD_API void ld_joint_result_destroy(ld_joint_result* result);

/** The joint estimate as an ld_result owned by `result` (valid while it lives; never passed to
 * ld_result_destroy): its model, report, lines (those of every image, in image order), score curve
 * (the sum over the images) and warnings. */
LD_API ld_status ld_joint_result_joint(const ld_joint_result* result, const ld_result** joint);

/** The number of images of the estimate. */
LD_API ld_status ld_joint_result_image_count(const ld_joint_result* result, size_t* count);

/** Image `index`'s share, as an ld_result owned by `result`: the joint model; a report whose p0 and
 * score curve are the image's own, error0 / error are E of the image's lines at the joint p0 / p,
 * num_* are the image's (lines_found = 0 when it contributed no line); the image's lines. */
LD_API ld_status ld_joint_result_image(const ld_joint_result* result, size_t index, const ld_result** image);

/** The image (index into the images of ld_estimate_joint) that line `line_index` of the joint
 * result was found in. */
LD_API ld_status ld_joint_result_line_image(const ld_joint_result* result, size_t line_index, size_t* image);

/** Writes a model to `path` as the C++ library does (cv::FileStorage, `fs << "model" << model`:
 * a map "model" with type, k1, k2, cx, cy), in the format of the file name's extension: .yml /
 * .yaml (YAML), .json, .xml, each optionally followed by .gz. With width and height > 0 it also
 * writes image_width, image_height and the model's p for that size, as `ld_correct --save-model`
 * does; with both 0 the model alone. LD_ERROR_INVALID_ARGUMENT when the file cannot be written or
 * the extension is none of these. */
LD_API ld_status ld_model_save(const ld_model* model, int width, int height, const char* path);

/** Reads a model that ld_model_save, `ld_correct --save-model` or C++'s `fs << "model" << model`
 * wrote (YAML, JSON or XML, found from the content). model->p is the model's p for the stored image
 * size, NaN when the file has none; width and height (each optional) receive that size, 0 when the
 * file has none. LD_ERROR_INVALID_ARGUMENT when the file cannot be read, has no "model" entry or a
 * malformed one (the message says which). */
LD_API ld_status ld_model_load(const char* path, ld_model* model, int* width, int* height);

/** Which of OpenCV's camera models an ld_opencv_camera holds (cv::ld::OpenCVCameraModel). */
typedef enum ld_opencv_model {
    LD_OPENCV_RATIONAL = 0, /**< calib3d's pinhole model with CALIB_RATIONAL_MODEL: 8 coefficients */
    LD_OPENCV_FISHEYE = 1   /**< cv::fisheye (equidistant, Kannala-Brandt): 4 coefficients */
} ld_opencv_model;

/** A division model re-expressed as an OpenCV camera model (cv::ld::OpenCVCameraExport): fitted,
 * so not exact, with the measured error of the fit. Use camera_matrix as K and as the new camera
 * matrix of cv::undistort / cv::initUndistortRectifyMap (or cv::fisheye's) to get ld's default
 * framing; pass undistort_points_iterations to cv::undistortPoints' TermCriteria. */
typedef struct ld_opencv_camera {
    size_t struct_size;              /**< sizeof(ld_opencv_camera) */
    int model;                       /**< an ld_opencv_model */
    int image_width, image_height;   /**< size of the distorted image */
    double camera_matrix[9];         /**< K, row-major: f 0 cx / 0 f cy / 0 0 1 */
    int num_coeffs;                  /**< 8 (rational) or 4 (fisheye) */
    double dist_coeffs[8];           /**< rational: k1 k2 p1 p2 k3 k4 k5 k6 (p1 = p2 = 0), OpenCV's
                                          order; fisheye: k1 k2 k3 k4, then zeros */
    double fit_radius;               /**< largest corrected radius of the fit, px */
    double max_error;                /**< largest error of the OpenCV map, px (distorted image) */
    double rms_error;                /**< its root mean square, px */
    double max_point_error;          /**< largest error of the undistorted points, px (corrected) */
    int undistort_points_iterations; /**< iterations cv::undistortPoints needs (-1: it does not get
                                          within 0.01 px everywhere) */
} ld_opencv_camera;

/** Fits OpenCV's rational (LD_OPENCV_RATIONAL, cv::ld::exportRationalModel) or fisheye
 * (LD_OPENCV_FISHEYE, cv::ld::exportFisheyeModel) model to a division model for a width x height
 * image. LD_ERROR_OUT_OF_RANGE for a model not one-to-one on the image; LD_ERROR_INTERNAL when no
 * fit is one-to-one. */
LD_API ld_status ld_export_opencv(const ld_model* model, int width, int height, int kind,
                                  ld_opencv_camera* camera);

/** Writes both exports to `path` as `ld_correct --export-opencv` does (cv::FileStorage maps
 * "rational" and "fisheye" with the keys of OpenCV's calibration sample: distortion_model,
 * image_width, image_height, camera_matrix, distortion_coefficients, then fit_radius_px,
 * max_error_px, rms_error_px, max_point_error_px, undistort_points_iterations). Extensions as
 * ld_model_save. */
LD_API ld_status ld_export_opencv_save(const ld_model* model, int width, int height, const char* path);

/* ---- the parameters described (capi/src/ld_c_params.cpp) --------------------------------- */

/** How a parameter is stored in ld_params. */
typedef enum ld_param_type {
    LD_PARAM_DOUBLE = 0, /**< a double */
    LD_PARAM_INT = 1,    /**< an int */
    LD_PARAM_BOOL = 2,   /**< an int, 0 or 1 */
    LD_PARAM_ENUM = 3    /**< an int of values 0, 1, ... named by ld_param_info.choices */
} ld_param_type;

/** The stage of the estimation a parameter belongs to. */
typedef enum ld_param_stage {
    LD_STAGE_EDGES = 0,     /**< stage 1, Canny edges */
    LD_STAGE_HOUGH = 1,     /**< stage 2, improved Hough transform and line association */
    LD_STAGE_REFINEMENT = 2 /**< stage 3, refinement */
} ld_param_stage;

/** One field of ld_params, as the library's table of parameters describes it (the same table
 * the C++ library and ld_correct use), so that a binding can check itself against the library.
 * Strings are static, owned by the library. */
typedef struct ld_param_info {
    size_t struct_size;   /**< sizeof(ld_param_info), set by the caller */
    const char* name;     /**< the field of ld_params, e.g. "canny_sigma" */
    const char* cli_flag; /**< ld_correct's option without "--", e.g. "canny-sigma"; for a bool, the
                               switch that turns it off (e.g. "pixel-edges") */
    const char* cxx_name; /**< the field of cv::ld::EstimationParams and its cv::FileStorage key */
    size_t offset;        /**< offsetof(ld_params, name) */
    int type;             /**< an ld_param_type */
    int stage;            /**< an ld_param_stage */
    double default_value; /**< what ld_params_init sets */
    double min_value;     /**< the valid range (-HUGE_VAL / HUGE_VAL: no bound on that side); */
    double max_value;     /**< rules between fields (canny_low <= canny_high, ...) come on top */
    int min_exclusive;    /**< 1: min_value itself is invalid */
    int max_exclusive;    /**< 1: max_value itself is invalid */
    const char* choices;  /**< LD_PARAM_ENUM: names of the values 0, 1, ... separated by '|'; else "" */
    const char* help;     /**< one line */
} ld_param_info;

/** The number of fields of ld_params that ld_param_describe describes (struct_size aside). */
LD_API size_t ld_param_count(void);

/** Describes field `index` (< ld_param_count()) of ld_params. LD_ERROR_OUT_OF_RANGE past the
 * last field. */
LD_API ld_status ld_param_describe(size_t index, ld_param_info* info);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* LD_LD_H */
