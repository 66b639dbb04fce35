/*
 * Bad input through the C API, compiled as C99: each call must return its exact status and a
 * message naming the offending argument, and leave its outputs cleared. Prints "N passed, N failed".
 */
#include "capi_test_util.h"

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { W = 160, H = 120 };

/* Dark rectangles on a light background: straight edges, no distortion (p = 0). */
static void draw_scene(unsigned char* px)
{
    int x, y;
    for (y = 0; y < H; ++y)
        for (x = 0; x < W; ++x) {
            int inside = (x % 40 >= 8 && x % 40 < 30) && (y % 30 >= 6 && y % 30 < 22);
            px[y * W + x] = (unsigned char)(inside ? 40 : 200);
        }
}

static void test_status_strings(void)
{
    int s;
    for (s = LD_OK; s <= LD_ERROR_INTERNAL; ++s)
        EXPECT_TRUE(strncmp(ld_status_string((ld_status)s), "LD_", 3) == 0 &&
                    strcmp(ld_status_string((ld_status)s), "LD_STATUS_UNKNOWN") != 0);
    EXPECT_TRUE(strcmp(ld_status_string(LD_ERROR_NO_LINES), "LD_ERROR_NO_LINES") == 0);
    EXPECT_TRUE(strcmp(ld_status_string((ld_status)99), "LD_STATUS_UNKNOWN") == 0);
    EXPECT_TRUE(strcmp(ld_status_string((ld_status)-1), "LD_STATUS_UNKNOWN") == 0);
    EXPECT_TRUE(ld_version() == LD_VERSION);
    EXPECT_TRUE(LD_VERSION == LD_MAKE_VERSION(LD_VERSION_MAJOR, LD_VERSION_MINOR, LD_VERSION_PATCH));
}

static void test_params(void)
{
    ld_params p;
    EXPECT(ld_params_init(NULL), LD_ERROR_NULL_ARGUMENT, "ld_params_init: params is NULL");
    p.struct_size = 0;
    EXPECT(ld_params_init(&p), LD_ERROR_STRUCT_SIZE, "params->struct_size is 0");
    p.struct_size = sizeof p + 8;
    EXPECT(ld_params_init(&p), LD_ERROR_STRUCT_SIZE, "params->struct_size");
    /* below the first layout (ABI rule 2: it ends at cross_check_tolerance) */
    p.struct_size = offsetof(ld_params, cross_check_tolerance);
    EXPECT(ld_params_init(&p), LD_ERROR_STRUCT_SIZE, "params->struct_size");
    p.struct_size = sizeof p;
    EXPECT_OK(ld_params_init(&p));
    EXPECT_TRUE(ld_last_error_message()[0] == '\0');
    /* the paper's defaults, Tables 2 and 3 */
    EXPECT_TRUE(p.canny_sigma == 2.0 && p.canny_low == 0.7 && p.canny_high == 0.8);
    EXPECT_TRUE(p.max_distance == 3.0 && p.max_angle == 2.0 && p.max_lines == 30);
    EXPECT_TRUE(p.angle_step == 0.1 && p.distance_step == 1.0);
    EXPECT_TRUE(p.p_min == 0.0 && p.p_max == 3.0 && p.p_step == 0.1 && p.min_length == 5);
    EXPECT_TRUE(p.min_angle_sep == 2.0 && p.min_distance_sep == 20.0 && p.fast_search == 1);
    EXPECT_TRUE(p.refine_method == LD_REFINE_NEWTON && p.model == LD_MODEL_K1);
    EXPECT_TRUE(p.newton_tolerance == 1e-8 && p.refine_tolerance == 1e-8 && p.subpixel_edges == 1);
    EXPECT_TRUE(p.extend_strong_lenses == 1);
    EXPECT_TRUE(p.struct_size == sizeof p);
}

/* Runs ld_estimate with one parameter spoiled; checks the status, the message and the outputs. */
static void estimate_with(int line, const ld_params* p, ld_status want, const char* substring)
{
    static unsigned char px[W * H];
    ld_image img = gray_view(px, W, H);
    ld_model model;
    ld_report report;
    ld_result* result = (ld_result*)&report; /* must come back NULL */
    draw_scene(px);
    model.struct_size = sizeof model;
    model.k1 = 42;
    report.struct_size = sizeof report;
    report.p = 42;
    check(line, "ld_estimate(spoiled params)", ld_estimate(&img, p, &model, &report, &result), want, substring);
    check_true(line, "outputs cleared", result == NULL && model.k1 == 0 && report.p == 0 &&
                                           model.struct_size == sizeof model);
}

static void test_bad_params(void)
{
    ld_params d, p;
    d.struct_size = sizeof d;
    ld_params_init(&d);

#define SPOIL(field, value, status, substring)              \
    do {                                                     \
        p = d;                                               \
        p.field = value;                                     \
        estimate_with(__LINE__, &p, status, substring);      \
    } while (0)

    SPOIL(canny_sigma, NAN, LD_ERROR_INVALID_ARGUMENT, "params->canny_sigma");
    SPOIL(canny_sigma, -1.0, LD_ERROR_OUT_OF_RANGE, "params->canny_sigma");
    SPOIL(canny_low, INFINITY, LD_ERROR_INVALID_ARGUMENT, "params->canny_low");
    SPOIL(canny_low, 0.9, LD_ERROR_INVALID_ARGUMENT, "params->canny_low");
    SPOIL(canny_high, 1.0, LD_ERROR_OUT_OF_RANGE, "params->canny_high");
    SPOIL(max_distance, -INFINITY, LD_ERROR_INVALID_ARGUMENT, "params->max_distance");
    SPOIL(max_distance, 0.0, LD_ERROR_OUT_OF_RANGE, "params->max_distance");
    SPOIL(max_angle, NAN, LD_ERROR_INVALID_ARGUMENT, "params->max_angle");
    SPOIL(max_angle, 90.0, LD_ERROR_OUT_OF_RANGE, "params->max_angle");
    SPOIL(max_lines, 0, LD_ERROR_OUT_OF_RANGE, "params->max_lines");
    SPOIL(max_lines, -7, LD_ERROR_OUT_OF_RANGE, "params->max_lines");
    SPOIL(angle_step, 0.0, LD_ERROR_OUT_OF_RANGE, "params->angle_step");
    SPOIL(distance_step, NAN, LD_ERROR_INVALID_ARGUMENT, "params->distance_step");
    SPOIL(p_min, -0.5, LD_ERROR_OUT_OF_RANGE, "params->p_min");
    SPOIL(p_min, NAN, LD_ERROR_INVALID_ARGUMENT, "params->p_min");
    SPOIL(p_max, -0.1, LD_ERROR_INVALID_ARGUMENT, "params->p_max"); /* p_max < p_min */
    SPOIL(p_max, INFINITY, LD_ERROR_INVALID_ARGUMENT, "params->p_max");
    SPOIL(p_step, 0.0, LD_ERROR_OUT_OF_RANGE, "params->p_step");
    SPOIL(p_step, -0.1, LD_ERROR_OUT_OF_RANGE, "params->p_step");
    SPOIL(p_step, 1e-9, LD_ERROR_OUT_OF_RANGE, "params->p_step"); /* far too many values of p */
    SPOIL(p_step, NAN, LD_ERROR_INVALID_ARGUMENT, "params->p_step");
    SPOIL(min_length, 1, LD_ERROR_OUT_OF_RANGE, "params->min_length");
    SPOIL(min_angle_sep, NAN, LD_ERROR_INVALID_ARGUMENT, "params->min_angle_sep");
    SPOIL(min_distance_sep, -1.0, LD_ERROR_OUT_OF_RANGE, "params->min_distance_sep");
    SPOIL(fast_search, 2, LD_ERROR_INVALID_ARGUMENT, "params->fast_search");
    SPOIL(refine_method, 9, LD_ERROR_OUT_OF_RANGE, "params->refine_method");
    SPOIL(model, -1, LD_ERROR_OUT_OF_RANGE, "params->model");
    SPOIL(newton_step, NAN, LD_ERROR_INVALID_ARGUMENT, "params->newton_step");
    SPOIL(newton_tolerance, -1.0, LD_ERROR_OUT_OF_RANGE, "params->newton_tolerance");
    SPOIL(max_iterations, 0, LD_ERROR_OUT_OF_RANGE, "params->max_iterations");
    SPOIL(cross_check_tolerance, INFINITY, LD_ERROR_INVALID_ARGUMENT, "params->cross_check_tolerance");
    SPOIL(subpixel_edges, -1, LD_ERROR_INVALID_ARGUMENT, "params->subpixel_edges");
    SPOIL(refine_tolerance, -1.0, LD_ERROR_OUT_OF_RANGE, "params->refine_tolerance");
    SPOIL(extend_strong_lenses, 2, LD_ERROR_INVALID_ARGUMENT, "params->extend_strong_lenses must be 0 or 1, got 2");
    SPOIL(extend_strong_lenses, -1, LD_ERROR_INVALID_ARGUMENT, "params->extend_strong_lenses must be 0 or 1");
    SPOIL(struct_size, 3, LD_ERROR_STRUCT_SIZE, "params->struct_size is 3");
    SPOIL(struct_size, sizeof(ld_params) * 2, LD_ERROR_STRUCT_SIZE, "params->struct_size");
#undef SPOIL
}

static void test_bad_images(void)
{
    static unsigned char px[W * H + 64];
    ld_image good = gray_view(px, W, H), img;
    ld_model model;
    ld_report report;
    ld_result* result = NULL;
    model.struct_size = sizeof model;
    report.struct_size = sizeof report;
    draw_scene(px);

    EXPECT(ld_estimate(NULL, NULL, NULL, NULL, NULL), LD_ERROR_NULL_ARGUMENT, "ld_estimate: image is NULL");

#define BAD(field, value, status, substring)                                            \
    do {                                                                                \
        img = good;                                                                     \
        img.field = value;                                                              \
        EXPECT(ld_estimate(&img, NULL, &model, &report, &result), status, substring);   \
        EXPECT_TRUE(result == NULL);                                                    \
    } while (0)

    BAD(struct_size, 0, LD_ERROR_STRUCT_SIZE, "image->struct_size is 0");
    BAD(width, 0, LD_ERROR_BAD_SIZE, "image->width must be > 0, got 0");
    BAD(width, -3, LD_ERROR_BAD_SIZE, "image->width must be > 0, got -3");
    BAD(height, 0, LD_ERROR_BAD_SIZE, "image->height must be > 0, got 0");
    BAD(height, -100000, LD_ERROR_BAD_SIZE, "image->height");
    BAD(width, 1 << 21, LD_ERROR_BAD_SIZE, "exceeds the limits");
    BAD(channels, 2, LD_ERROR_UNSUPPORTED_FORMAT, "image->channels must be 1 (gray), 3 (BGR) or 4 (BGRA), got 2");
    BAD(channels, 0, LD_ERROR_UNSUPPORTED_FORMAT, "image->channels");
    BAD(channels, -1, LD_ERROR_UNSUPPORTED_FORMAT, "image->channels");
    BAD(channels, 5, LD_ERROR_UNSUPPORTED_FORMAT, "image->channels");
    BAD(depth, 3, LD_ERROR_UNSUPPORTED_FORMAT, "image->depth");
    BAD(depth, -1, LD_ERROR_UNSUPPORTED_FORMAT, "image->depth");
    BAD(data, NULL, LD_ERROR_NULL_ARGUMENT, "image->data is NULL");
    BAD(stride, W - 1, LD_ERROR_BAD_SIZE, "image->stride (159 bytes) is smaller than a row");
    BAD(stride, 0, LD_ERROR_BAD_SIZE, "image->stride (0 bytes) is smaller than a row");
    BAD(stride, -W, LD_ERROR_BAD_SIZE, "image->stride must not be negative");
    BAD(size, (size_t)W * H - 1, LD_ERROR_BUFFER_TOO_SMALL, "image->size");
    BAD(size, 0, LD_ERROR_BUFFER_TOO_SMALL, "image->size (0 bytes)");
    BAD(stride, PTRDIFF_MAX, LD_ERROR_BAD_SIZE, "overflows");

    /* 3 channels of 160 pixels need 480 bytes per row */
    img = good;
    img.channels = 3;
    EXPECT(ld_estimate(&img, NULL, NULL, NULL, NULL), LD_ERROR_BAD_SIZE, "smaller than a row (160 pixels x 3 channels");
    /* 16-bit: stride must be even, data 2-aligned */
    img = good;
    img.depth = LD_DEPTH_16U;
    img.width = (W - 2) / 2;
    img.stride = W - 1;
    EXPECT(ld_estimate(&img, NULL, NULL, NULL, NULL), LD_ERROR_BAD_SIZE, "multiple of the sample size (2 bytes)");
    img = good;
    img.width = W / 2 - 1;
    img.depth = LD_DEPTH_16U;
    img.data = px + ((uintptr_t)px % 2 == 0 ? 1 : 0);
    EXPECT(ld_estimate(&img, NULL, NULL, NULL, NULL), LD_ERROR_INVALID_ARGUMENT, "image->data must be aligned");
    /* too small for the method */
    img = good;
    img.width = 4;
    img.height = 4;
    EXPECT(ld_estimate(&img, NULL, NULL, NULL, NULL), LD_ERROR_BAD_SIZE, "8x8");
    /* wrong sizes of the output structs */
    model.struct_size = 1;
    EXPECT(ld_estimate(&good, NULL, &model, NULL, NULL), LD_ERROR_STRUCT_SIZE, "model->struct_size is 1");
    model.struct_size = sizeof model;
    report.struct_size = sizeof report + 1;
    EXPECT(ld_estimate(&good, NULL, NULL, &report, NULL), LD_ERROR_STRUCT_SIZE, "report->struct_size");
    report.struct_size = sizeof report;
#undef BAD
}

static void test_float_and_no_lines(void)
{
    static float f[W * H];
    static unsigned char flat[W * H];
    ld_image img;
    ld_report report;
    ld_result* result = NULL;
    int i;
    for (i = 0; i < W * H; ++i)
        f[i] = (float)(i % W > W / 2 ? 1.0 : 0.0);
    f[W * 10 + 10] = NAN;
    img.struct_size = sizeof img;
    img.data = f;
    img.width = W;
    img.height = H;
    img.channels = 1;
    img.depth = LD_DEPTH_32F;
    img.stride = (ptrdiff_t)(W * sizeof(float));
    img.size = sizeof f;
    EXPECT(ld_estimate(&img, NULL, NULL, NULL, NULL), LD_ERROR_INVALID_ARGUMENT, "NaN");
    f[W * 10 + 10] = INFINITY;
    EXPECT(ld_estimate(&img, NULL, NULL, NULL, NULL), LD_ERROR_INVALID_ARGUMENT, "NaN or infinite");
    /* finite but huge samples overflow the gradient (a crash of the core's edge detector, found
       by fuzzing): refused up front */
    f[W * 10 + 10] = 3e38f;
    EXPECT(ld_estimate(&img, NULL, NULL, NULL, NULL), LD_ERROR_INVALID_ARGUMENT, "magnitude above 1e+18");
    f[W * 10 + 10] = -2e18f;
    EXPECT(ld_estimate(&img, NULL, NULL, NULL, NULL), LD_ERROR_INVALID_ARGUMENT, "magnitude above");
    f[W * 10 + 10] = 0.5f;

    /* a uniform image has no line: its own status, the report filled as far as it went */
    memset(flat, 128, sizeof flat);
    img = gray_view(flat, W, H);
    report.struct_size = sizeof report;
    EXPECT(ld_estimate(&img, NULL, NULL, &report, &result), LD_ERROR_NO_LINES, "no lines found");
    EXPECT_TRUE(result == NULL);
    EXPECT_TRUE(report.lines_found == 0 && report.width == W && report.height == H && report.num_lines == 0);
}

static void test_result_accessors(void)
{
    static unsigned char px[W * H];
    ld_image img = gray_view(px, W, H);
    ld_params params;
    ld_result* result = NULL;
    ld_model model;
    ld_report report;
    size_t n = 0, npts = 0, nscores = 0;
    double buf[4], angle = -1;
    const float* pts = NULL;
    const double* pv = NULL;
    const char* text = NULL;
    draw_scene(px);
    params.struct_size = sizeof params;
    ld_params_init(&params);
    params.p_max = 0.5; /* the scene is straight: keep the test fast */

    EXPECT_OK(ld_estimate(&img, &params, NULL, NULL, &result));
    EXPECT_TRUE(result != NULL);
    if (!result)
        return;
    EXPECT_OK(ld_result_line_count(result, &n));
    EXPECT_TRUE(n > 0);
    EXPECT(ld_result_line_count(NULL, &n), LD_ERROR_NULL_ARGUMENT, "ld_result_line_count: result is NULL");
    EXPECT_TRUE(n == 0);
    EXPECT(ld_result_line_count(result, NULL), LD_ERROR_NULL_ARGUMENT, "count is NULL");
    ld_result_line_count(result, &n);

    EXPECT_OK(ld_result_line(result, 0, &angle, NULL, NULL, &npts));
    EXPECT_TRUE(angle >= 0 && angle < 3.1416 && npts >= 5);
    EXPECT(ld_result_line(result, n, NULL, NULL, NULL, NULL), LD_ERROR_OUT_OF_RANGE, "index");
    EXPECT(ld_result_line(result, (size_t)-1, NULL, NULL, NULL, NULL), LD_ERROR_OUT_OF_RANGE, "out of range");
    EXPECT(ld_result_line(NULL, 0, NULL, NULL, NULL, NULL), LD_ERROR_NULL_ARGUMENT, "result is NULL");

    EXPECT_OK(ld_result_line_points(result, 0, NULL, 0, &n));
    EXPECT_TRUE(n == npts);
    EXPECT(ld_result_line_points(result, 0, buf, 2, &n), LD_ERROR_BUFFER_TOO_SMALL, "capacity (2 points)");
    EXPECT_TRUE(n == npts); /* the size needed */
    EXPECT(ld_result_line_points(result, 0, buf, 2, NULL), LD_ERROR_NULL_ARGUMENT, "count is NULL");
    EXPECT(ld_result_line_points(result, 12345, NULL, 0, &n), LD_ERROR_OUT_OF_RANGE, "index 12345");
    EXPECT(ld_result_line_points_ptr(result, 0, NULL, &n), LD_ERROR_NULL_ARGUMENT, "xy is NULL");
    EXPECT_OK(ld_result_line_points_ptr(result, 0, &pts, &n));
    EXPECT_TRUE(pts != NULL && n == npts);

    EXPECT_OK(ld_result_scores(result, NULL, NULL, 0, &nscores));
    EXPECT_TRUE(nscores == 6); /* p = 0, 0.1, ..., 0.5 */
    EXPECT(ld_result_scores(result, buf, NULL, 4, &n), LD_ERROR_BUFFER_TOO_SMALL, "capacity (4)");
    EXPECT(ld_result_scores(result, NULL, NULL, 0, NULL), LD_ERROR_NULL_ARGUMENT, "count is NULL");
    EXPECT_OK(ld_result_scores_ptr(result, &pv, NULL, &n));
    EXPECT_TRUE(pv != NULL && n == nscores && fabs(pv[5] - 0.5) < 1e-12);

    EXPECT_OK(ld_result_warning_count(result, &n));
    EXPECT(ld_result_warning(result, n, &text), LD_ERROR_OUT_OF_RANGE, "warnings");
    EXPECT_TRUE(text == NULL);
    EXPECT(ld_result_warning(result, 0, NULL), LD_ERROR_NULL_ARGUMENT, "text is NULL");

    model.struct_size = sizeof model;
    report.struct_size = sizeof report;
    EXPECT(ld_result_model(NULL, &model), LD_ERROR_NULL_ARGUMENT, "result is NULL");
    EXPECT(ld_result_model(result, NULL), LD_ERROR_NULL_ARGUMENT, "model is NULL");
    EXPECT_OK(ld_result_model(result, &model));
    EXPECT_TRUE(fabs(model.p) < 0.05 && model.cx == (W - 1) / 2.0 && model.cy == (H - 1) / 2.0);
    report.struct_size = 0;
    EXPECT(ld_result_report(result, &report), LD_ERROR_STRUCT_SIZE, "report->struct_size is 0");
    report.struct_size = sizeof report;
    EXPECT_OK(ld_result_report(result, &report));
    EXPECT_TRUE(report.lines_found == 1 && report.num_lines > 0 && report.width == W);
    ld_result_destroy(result);
    ld_result_destroy(NULL);
}

static void test_undistort(void)
{
    static unsigned char src_px[W * H], dst_px[W * H], rgb[W * H * 3];
    ld_image src = gray_view(src_px, W, H), dst = gray_view(dst_px, W, H), img;
    ld_model model, bad;
    ld_undistort_options o, d;
    ld_undistorter* u = (ld_undistorter*)&o; /* must come back NULL */
    int w = 0, h = 0, ow = 0, oh = 0;
    draw_scene(src_px);
    model.struct_size = sizeof model;
    EXPECT_OK(ld_model_from_p(0.5, W, H, &model));
    d.struct_size = sizeof d;
    EXPECT_OK(ld_undistort_options_init(&d));
    EXPECT_TRUE(d.alpha < 0 && d.interpolation == LD_INTERP_LINEAR && d.output_width == 0);

    EXPECT_OK(ld_undistort(&src, &dst, &model, NULL));
    EXPECT_OK(ld_undistort(&src, &src, &model, &d)); /* in place */
    EXPECT(ld_undistort(NULL, &dst, &model, NULL), LD_ERROR_NULL_ARGUMENT, "ld_undistort: src is NULL");
    EXPECT(ld_undistort(&src, NULL, &model, NULL), LD_ERROR_NULL_ARGUMENT, "dst is NULL");
    EXPECT(ld_undistort(&src, &dst, NULL, NULL), LD_ERROR_NULL_ARGUMENT, "model is NULL");
    bad = model;
    bad.k1 = NAN;
    EXPECT(ld_undistort(&src, &dst, &bad, NULL), LD_ERROR_INVALID_ARGUMENT, "model->k1 must be finite");
    bad = model;
    bad.cy = -INFINITY;
    EXPECT(ld_undistort(&src, &dst, &bad, NULL), LD_ERROR_INVALID_ARGUMENT, "model->cy");
    bad = model;
    bad.struct_size = 8;
    EXPECT(ld_undistort(&src, &dst, &bad, NULL), LD_ERROR_STRUCT_SIZE, "model->struct_size is 8");
    bad = model;
    bad.k1 = 1e-3; /* pincushion that folds inside the image */
    EXPECT(ld_undistort(&src, &dst, &bad, NULL), LD_ERROR_INVALID_ARGUMENT, "one-to-one");

    img = dst;
    img.width = W - 1;
    EXPECT(ld_undistort(&src, &img, &model, NULL), LD_ERROR_BAD_SIZE, "dst is 159 x 120 but the output is 160 x 120");
    img = dst;
    img.size = W * H - 1;
    EXPECT(ld_undistort(&src, &img, &model, NULL), LD_ERROR_BUFFER_TOO_SMALL, "dst->size");
    img = dst;
    img.stride = W - 1;
    EXPECT(ld_undistort(&src, &img, &model, NULL), LD_ERROR_BAD_SIZE, "dst->stride");
    img = gray_view(rgb, W, H);
    img.channels = 3;
    img.stride = 3 * W;
    img.size = sizeof rgb;
    EXPECT(ld_undistort(&src, &img, &model, NULL), LD_ERROR_UNSUPPORTED_FORMAT, "format of src");

    o = d;
    o.alpha = NAN;
    EXPECT(ld_undistort(&src, &dst, &model, &o), LD_ERROR_INVALID_ARGUMENT, "options->alpha");
    o.alpha = 1.5;
    EXPECT(ld_undistort(&src, &dst, &model, &o), LD_ERROR_OUT_OF_RANGE, "options->alpha");
    o = d;
    o.interpolation = 3;
    EXPECT(ld_undistort(&src, &dst, &model, &o), LD_ERROR_INVALID_ARGUMENT, "options->interpolation");
    o = d;
    o.output_width = -1;
    EXPECT(ld_undistort(&src, &dst, &model, &o), LD_ERROR_BAD_SIZE, "options->output_width");
    o = d;
    o.output_width = 80;
    EXPECT(ld_undistort(&src, &dst, &model, &o), LD_ERROR_BAD_SIZE, "dst is 160 x 120 but the output is 80 x 120");
    o = d;
    o.border_value = NAN;
    EXPECT(ld_undistort(&src, &dst, &model, &o), LD_ERROR_INVALID_ARGUMENT, "options->border_value");
    o = d;
    o.struct_size = sizeof o + 16;
    EXPECT(ld_undistort(&src, &dst, &model, &o), LD_ERROR_STRUCT_SIZE, "options->struct_size");
    EXPECT(ld_undistort_options_init(NULL), LD_ERROR_NULL_ARGUMENT, "options is NULL");

    EXPECT(ld_undistorter_create(&model, W, H, NULL, NULL), LD_ERROR_NULL_ARGUMENT, "undistorter is NULL");
    EXPECT(ld_undistorter_create(&model, 0, H, NULL, &u), LD_ERROR_BAD_SIZE, "width must be > 0");
    EXPECT_TRUE(u == NULL);
    EXPECT(ld_undistorter_create(&model, W, -1, NULL, &u), LD_ERROR_BAD_SIZE, "height must be > 0");
    EXPECT(ld_undistorter_create(NULL, W, H, NULL, &u), LD_ERROR_NULL_ARGUMENT, "model is NULL");
    EXPECT(ld_undistorter_create(&bad, W, H, NULL, &u), LD_ERROR_INVALID_ARGUMENT, "one-to-one");
    EXPECT_TRUE(u == NULL);
    EXPECT(ld_undistorter_apply(NULL, &src, &dst), LD_ERROR_NULL_ARGUMENT, "undistorter is NULL");
    EXPECT(ld_undistorter_size(NULL, &w, &h, &ow, &oh), LD_ERROR_NULL_ARGUMENT, "undistorter is NULL");
    o = d;
    o.output_width = W / 2;
    o.output_height = H / 2;
    EXPECT_OK(ld_undistorter_create(&model, W, H, &o, &u));
    EXPECT_OK(ld_undistorter_size(u, &w, &h, &ow, &oh));
    EXPECT_TRUE(w == W && h == H && ow == W / 2 && oh == H / 2);
    EXPECT(ld_undistorter_apply(u, &src, &dst), LD_ERROR_BAD_SIZE, "dst is 160 x 120 but the output is 80 x 60");
    img = dst;
    img.width = W / 2;
    img.height = H / 2;
    img.stride = W / 2;
    EXPECT_OK(ld_undistorter_apply(u, &src, &img));
    EXPECT(ld_undistorter_apply(u, &img, &img), LD_ERROR_BAD_SIZE, "src is 80 x 60 but the undistorter was made for");
    EXPECT(ld_undistorter_apply(u, NULL, &img), LD_ERROR_NULL_ARGUMENT, "src is NULL");
    ld_undistorter_destroy(u);
    ld_undistorter_destroy(NULL);
}

static void test_points_and_models(void)
{
    ld_model model, bad;
    double xy[6] = { 0, 0, 100, 50, NAN, 1 }, out[6];
    model.struct_size = sizeof model;
    EXPECT(ld_model_from_p(-0.5, W, H, &model), LD_ERROR_OUT_OF_RANGE, "p must be > -0.5");
    EXPECT_TRUE(model.k1 == 0 && model.p == 0);
    EXPECT(ld_model_from_p(NAN, W, H, &model), LD_ERROR_INVALID_ARGUMENT, "p must be finite");
    EXPECT(ld_model_from_p(1.0, 0, H, &model), LD_ERROR_BAD_SIZE, "width must be > 0, got 0");
    EXPECT(ld_model_from_p(1.0, W, -2, &model), LD_ERROR_BAD_SIZE, "height must be > 0, got -2");
    EXPECT(ld_model_from_p(1.0, W, H, NULL), LD_ERROR_NULL_ARGUMENT, "ld_model_from_p: model is NULL");
    EXPECT_OK(ld_model_from_p(1.0, W, H, &model));
    EXPECT_TRUE(model.p == 1.0 && model.k1 < 0 && model.k2 == 0);

    EXPECT_OK(ld_undistort_points(&model, xy, out, 3));
    EXPECT_TRUE(isnan(out[4]));
    EXPECT_OK(ld_distort_points(&model, out, out, 2)); /* in place, back to the start */
    EXPECT_TRUE(fabs(out[2] - 100) < 1e-9 && fabs(out[3] - 50) < 1e-9);
    EXPECT_OK(ld_undistort_points(&model, NULL, NULL, 0));
    EXPECT(ld_undistort_points(&model, NULL, out, 1), LD_ERROR_NULL_ARGUMENT, "ld_undistort_points: src is NULL");
    EXPECT(ld_distort_points(&model, xy, NULL, 1), LD_ERROR_NULL_ARGUMENT, "ld_distort_points: dst is NULL");
    EXPECT(ld_distort_points(NULL, xy, out, 1), LD_ERROR_NULL_ARGUMENT, "model is NULL");
    bad = model;
    bad.k2 = INFINITY;
    EXPECT(ld_distort_points(&bad, xy, out, 1), LD_ERROR_INVALID_ARGUMENT, "model->k2");
    EXPECT(ld_undistort_points(&model, xy, out, (size_t)-1), LD_ERROR_OUT_OF_RANGE, "count");
    /* a successful call clears the message of the failed one before it */
    EXPECT_OK(ld_undistort_points(&model, xy, out, 1));
    EXPECT_TRUE(ld_last_error_message()[0] == '\0');
}

int main(void)
{
    test_status_strings();
    test_params();
    test_bad_params();
    test_bad_images();
    test_float_and_no_lines();
    test_result_accessors();
    test_undistort();
    test_points_and_models();
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
