/*
 * The last section of ld.h, compiled as C99: joint estimates, model files, OpenCV camera models.
 * Each call must give its result or its exact status with a message naming the argument, and
 * leave its outputs cleared on failure. Prints "N passed, N failed".
 *   ld_capi_test_io WORKDIR   (model files are written there)
 */
#include "capi_test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char* workdir = ".";

enum { W = 320, H = 240 };

static unsigned char scene_a[W * H], scene_b[W * H];

static void test_joint(void)
{
    ld_image a = gray_view(scene_a, W, H), b = gray_view(scene_b, W, H);
    const ld_image* both[2];
    const ld_image* one[1];
    ld_params params;
    ld_model model, single_model;
    ld_report report, single_report, image_report;
    ld_joint_result* jr = NULL;
    const ld_result* joint = NULL;
    const ld_result* image = NULL;
    ld_result* single = NULL;
    size_t n = 0, lines = 0, i, total_lines = 0, image_index = 0, nscores = 0;
    const double* pv = NULL;
    const double* sc = NULL;
    int lines_ok = 1;

    both[0] = &a;
    both[1] = &b;
    one[0] = &a;
    params.struct_size = sizeof params;
    ld_params_init(&params);
    model.struct_size = single_model.struct_size = sizeof model;
    report.struct_size = single_report.struct_size = image_report.struct_size = sizeof report;

    /* one image: the model of ld_estimate (whose default fast search finds the same p0) */
    EXPECT_OK(ld_estimate_joint(one, 1, &params, &model, &report, &jr));
    EXPECT_OK(ld_estimate(&a, &params, &single_model, &single_report, &single));
    EXPECT_TRUE(fabs(model.k1 - single_model.k1) <= 1e-9 * fabs(single_model.k1));
    EXPECT_TRUE(report.p0 == single_report.p0 && report.num_lines == single_report.num_lines);
    ld_result_destroy(single);
    ld_joint_result_destroy(jr);
    jr = NULL;

    /* two images of one camera: one model, every line from one of them */
    EXPECT_OK(ld_estimate_joint(both, 2, NULL, &model, &report, &jr));
    EXPECT_TRUE(fabs(model.p - 1.0) < 0.05 && report.lines_found == 1);
    /* p = 1 is a strong barrel lens (kappa -0.5): two images may keep k2 and the centre as well */
    EXPECT_TRUE(report.width == W);
    if (report.fitted_model == LD_MODEL_K1)
        EXPECT_TRUE(model.cx == (W - 1) / 2.0 && model.cy == (H - 1) / 2.0 && model.k2 == 0);
    else
        EXPECT_TRUE(report.fitted_model == LD_MODEL_K1K2_CENTER && fabs(model.cx - (W - 1) / 2.0) < 0.05 * W &&
                    fabs(model.cy - (H - 1) / 2.0) < 0.05 * H);
    EXPECT_OK(ld_joint_result_joint(jr, &joint));
    EXPECT_OK(ld_result_line_count(joint, &lines));
    EXPECT_TRUE(lines == (size_t)report.num_lines && lines > 0);
    EXPECT_OK(ld_result_scores_ptr(joint, &pv, &sc, &nscores));
    EXPECT_TRUE(nscores == 31 && pv != NULL && sc != NULL);
    for (i = 0; i < nscores; ++i)
        lines_ok = lines_ok && isfinite(sc[i]); /* the joint search is exhaustive */
    EXPECT_TRUE(lines_ok);
    EXPECT_OK(ld_joint_result_image_count(jr, &n));
    EXPECT_TRUE(n == 2);
    for (i = 0; i < n; ++i) {
        size_t image_lines = 0;
        EXPECT_OK(ld_joint_result_image(jr, i, &image));
        EXPECT_OK(ld_result_report(image, &image_report));
        EXPECT_OK(ld_result_line_count(image, &image_lines));
        EXPECT_TRUE(image_report.lines_found == 1 && image_lines == (size_t)image_report.num_lines);
        EXPECT_TRUE(image_report.p == report.p && fabs(image_report.p0 - 1.0) < 0.25);
        total_lines += image_lines;
    }
    EXPECT_TRUE(total_lines == lines);
    lines_ok = 1;
    for (i = 0; i < lines; ++i)
        lines_ok = lines_ok && ld_joint_result_line_image(jr, i, &image_index) == LD_OK && image_index < 2;
    EXPECT_TRUE(lines_ok);
    EXPECT(ld_joint_result_line_image(jr, lines, &image_index), LD_ERROR_OUT_OF_RANGE, "line_index");
    EXPECT(ld_joint_result_image(jr, 2, &image), LD_ERROR_OUT_OF_RANGE, "the estimate has 2 images");
    EXPECT_TRUE(image == NULL);
    EXPECT(ld_joint_result_image(NULL, 0, &image), LD_ERROR_NULL_ARGUMENT, "result is NULL");
    EXPECT(ld_joint_result_image_count(jr, NULL), LD_ERROR_NULL_ARGUMENT, "count is NULL");
    EXPECT(ld_joint_result_joint(NULL, &joint), LD_ERROR_NULL_ARGUMENT, "result is NULL");
    EXPECT_TRUE(joint == NULL);
    ld_joint_result_destroy(jr);
    ld_joint_result_destroy(NULL);

    /* bad input: statuses, the image named, outputs cleared */
    jr = (ld_joint_result*)&report;
    EXPECT(ld_estimate_joint(NULL, 2, NULL, &model, &report, &jr), LD_ERROR_NULL_ARGUMENT, "images is NULL");
    EXPECT_TRUE(jr == NULL && model.k1 == 0 && report.p == 0);
    EXPECT(ld_estimate_joint(both, 0, NULL, NULL, NULL, &jr), LD_ERROR_BAD_SIZE, "count must be >= 1");
    both[1] = NULL;
    EXPECT(ld_estimate_joint(both, 2, NULL, NULL, NULL, &jr), LD_ERROR_NULL_ARGUMENT, "images[1] is NULL");
    b.width = W / 2;
    b.stride = W;
    both[1] = &b;
    EXPECT(ld_estimate_joint(both, 2, NULL, NULL, NULL, &jr), LD_ERROR_BAD_SIZE, "images[1] is 160 x 240");
    b.width = W;
    b.channels = 2;
    EXPECT(ld_estimate_joint(both, 2, NULL, NULL, NULL, &jr), LD_ERROR_UNSUPPORTED_FORMAT, "images[1]->channels");
    b.channels = 1;
    /* the extended models are fitted jointly too (with Ceres; without it, not implemented) */
    params.model = LD_MODEL_K1_CENTER;
    {
        const ld_status st = ld_estimate_joint(both, 2, &params, NULL, &report, &jr);
        EXPECT_TRUE(st == LD_OK || st == LD_ERROR_NOT_IMPLEMENTED);
        if (st == LD_OK)
            EXPECT_TRUE(report.fitted_model == LD_MODEL_K1_CENTER || report.fitted_model == LD_MODEL_K1);
        ld_joint_result_destroy(jr);
        jr = NULL;
    }
    params.model = LD_MODEL_K1;
    params.p_step = 0;
    EXPECT(ld_estimate_joint(both, 2, &params, NULL, NULL, &jr), LD_ERROR_OUT_OF_RANGE, "params->p_step");
    EXPECT_TRUE(jr == NULL);
    {
        static unsigned char flat[W * H];
        ld_image f = gray_view(flat, W, H);
        const ld_image* flats[2];
        memset(flat, 90, sizeof flat);
        flats[0] = flats[1] = &f;
        report.p = 42;
        EXPECT(ld_estimate_joint(flats, 2, NULL, NULL, &report, &jr), LD_ERROR_NO_LINES, "no lines found");
        EXPECT_TRUE(report.lines_found == 0 && report.width == W && jr == NULL);
    }
}

static void path_in(char* out, size_t cap, const char* name)
{
    snprintf(out, cap, "%s/%s", workdir, name);
}

static void test_model_files(void)
{
    const char* names[] = { "model.yml", "model.yaml", "model.json", "model.xml", "model.yml.gz" };
    char path[4096];
    ld_model m, back;
    int w = -1, h = -1;
    size_t i;
    FILE* f;

    m.struct_size = back.struct_size = sizeof m;
    EXPECT_OK(ld_model_from_p(1.25, 640, 480, &m));
    m.k2 = -1e-12;
    m.cx = 321.5;
    for (i = 0; i < sizeof names / sizeof names[0]; ++i) {
        path_in(path, sizeof path, names[i]);
        EXPECT_OK(ld_model_save(&m, 640, 480, path));
        EXPECT_OK(ld_model_load(path, &back, &w, &h));
        EXPECT_TRUE(back.k1 == m.k1 && back.k2 == m.k2 && back.cx == m.cx && back.cy == m.cy);
        EXPECT_TRUE(w == 640 && h == 480 && isfinite(back.p) && back.struct_size == sizeof back);
    }
    /* without a size: the model alone, p unknown */
    path_in(path, sizeof path, "bare.json");
    EXPECT_OK(ld_model_save(&m, 0, 0, path));
    EXPECT_OK(ld_model_load(path, &back, &w, &h));
    EXPECT_TRUE(back.k1 == m.k1 && isnan(back.p) && w == 0 && h == 0);
    EXPECT_OK(ld_model_load(path, &back, NULL, NULL));
    /* what a p of the one-parameter model gives back */
    EXPECT_OK(ld_model_from_p(0.5, 640, 480, &m));
    path_in(path, sizeof path, "p05.yml");
    EXPECT_OK(ld_model_save(&m, 640, 480, path));
    EXPECT_OK(ld_model_load(path, &back, NULL, NULL));
    EXPECT_TRUE(fabs(back.p - 0.5) < 1e-12);

    /* errors */
    EXPECT(ld_model_save(&m, 640, 480, NULL), LD_ERROR_NULL_ARGUMENT, "ld_model_save: path is NULL");
    EXPECT(ld_model_save(NULL, 640, 480, path), LD_ERROR_NULL_ARGUMENT, "model is NULL");
    path_in(path, sizeof path, "model.txt");
    EXPECT(ld_model_save(&m, 640, 480, path), LD_ERROR_INVALID_ARGUMENT, "must end in .yml, .yaml, .json or .xml");
    path_in(path, sizeof path, "no/such/folder/model.yml");
    EXPECT(ld_model_save(&m, 640, 480, path), LD_ERROR_INVALID_ARGUMENT, "cannot");
    path_in(path, sizeof path, "model.yml");
    EXPECT(ld_model_save(&m, 640, 0, path), LD_ERROR_BAD_SIZE, "height must be > 0");
    m.k1 = NAN;
    EXPECT(ld_model_save(&m, 640, 480, path), LD_ERROR_INVALID_ARGUMENT, "model->k1 must be finite");
    back.k1 = 42;
    w = 42;
    path_in(path, sizeof path, "missing.yml");
    EXPECT(ld_model_load(path, &back, &w, NULL), LD_ERROR_INVALID_ARGUMENT, "cannot");
    EXPECT_TRUE(back.k1 == 0 && w == 0);
    EXPECT(ld_model_load(NULL, &back, NULL, NULL), LD_ERROR_NULL_ARGUMENT, "path is NULL");
    EXPECT(ld_model_load(path, NULL, NULL, NULL), LD_ERROR_NULL_ARGUMENT, "model is NULL");
    back.struct_size = 3;
    EXPECT(ld_model_load(path, &back, NULL, NULL), LD_ERROR_STRUCT_SIZE, "model->struct_size is 3");
    back.struct_size = sizeof back;
    path_in(path, sizeof path, "other.yml");
    f = fopen(path, "w");
    fputs("%YAML:1.0\n---\nsomething: 3\n", f);
    fclose(f);
    EXPECT(ld_model_load(path, &back, NULL, NULL), LD_ERROR_INVALID_ARGUMENT, "has no \"model\" entry");
    path_in(path, sizeof path, "bad.yml");
    f = fopen(path, "w");
    fputs("%YAML:1.0\n---\nmodel:\n   type: nonsense\n   k1: [1, 2]\n", f);
    fclose(f);
    EXPECT(ld_model_load(path, &back, NULL, NULL), LD_ERROR_INVALID_ARGUMENT, "malformed");
}

static void test_opencv_export(void)
{
    ld_model m;
    ld_opencv_camera cam;
    char path[4096];
    FILE* f;
    int i, zeros = 1;

    m.struct_size = sizeof m;
    cam.struct_size = sizeof cam;
    EXPECT_OK(ld_model_from_p(0.5, 640, 480, &m));
    EXPECT_OK(ld_export_opencv(&m, 640, 480, LD_OPENCV_RATIONAL, &cam));
    EXPECT_TRUE(cam.model == LD_OPENCV_RATIONAL && cam.num_coeffs == 8 && cam.image_width == 640);
    EXPECT_TRUE(cam.camera_matrix[2] == m.cx && cam.camera_matrix[5] == m.cy && cam.camera_matrix[8] == 1.0);
    EXPECT_TRUE(cam.camera_matrix[0] > 0 && cam.camera_matrix[0] == cam.camera_matrix[4]);
    EXPECT_TRUE(cam.dist_coeffs[2] == 0 && cam.dist_coeffs[3] == 0); /* no tangential terms */
    EXPECT_TRUE(cam.max_error < 0.01 && cam.rms_error <= cam.max_error && cam.fit_radius > 399);
    EXPECT_TRUE(cam.undistort_points_iterations > 0);
    EXPECT_OK(ld_export_opencv(&m, 640, 480, LD_OPENCV_FISHEYE, &cam));
    EXPECT_TRUE(cam.model == LD_OPENCV_FISHEYE && cam.num_coeffs == 4 && cam.max_error < 0.01);
    for (i = 4; i < 8; ++i)
        zeros = zeros && cam.dist_coeffs[i] == 0;
    EXPECT_TRUE(zeros);
    EXPECT(ld_export_opencv(&m, 640, 480, 2, &cam), LD_ERROR_OUT_OF_RANGE, "kind must be");
    EXPECT_TRUE(cam.num_coeffs == 0 && cam.struct_size == sizeof cam);
    EXPECT(ld_export_opencv(&m, 0, 480, 0, &cam), LD_ERROR_BAD_SIZE, "width must be > 0");
    EXPECT(ld_export_opencv(&m, 640, 480, 0, NULL), LD_ERROR_NULL_ARGUMENT, "camera is NULL");
    cam.struct_size = 8;
    EXPECT(ld_export_opencv(&m, 640, 480, 0, &cam), LD_ERROR_STRUCT_SIZE, "camera->struct_size is 8");
    cam.struct_size = sizeof cam;
    m.k1 = 1e-3; /* pincushion far beyond its fold on 640x480 */
    EXPECT(ld_export_opencv(&m, 640, 480, 0, &cam), LD_ERROR_OUT_OF_RANGE, "");

    EXPECT_OK(ld_model_from_p(0.5, 640, 480, &m));
    path_in(path, sizeof path, "camera.yml");
    EXPECT_OK(ld_export_opencv_save(&m, 640, 480, path));
    f = fopen(path, "r");
    EXPECT_TRUE(f != NULL);
    if (f) {
        char text[8192];
        size_t n = fread(text, 1, sizeof text - 1, f);
        text[n] = '\0';
        fclose(f);
        EXPECT_TRUE(strstr(text, "rational:") && strstr(text, "fisheye:") &&
                    strstr(text, "distortion_model: rational_polynomial") && strstr(text, "camera_matrix:"));
    }
    path_in(path, sizeof path, "camera.ini");
    EXPECT(ld_export_opencv_save(&m, 640, 480, path), LD_ERROR_INVALID_ARGUMENT, "must end in");
}

int main(int argc, char** argv)
{
    if (argc > 1)
        workdir = argv[1];
    /* dark windows on 60 % of each pitch; the two scenes differ in pitch and offset */
    render_windows(scene_a, W, H, 1.0, 44, 0.6 * 44, 36, 0.6 * 36, 0.0);
    render_windows(scene_b, W, H, 1.0, 52, 0.6 * 52, 30, 0.6 * 30, 17.0);
    test_joint();
    test_model_files();
    test_opencv_export();
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
