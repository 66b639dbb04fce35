/*
 * ld_correct_c: corrects the lens distortion of a PGM/PPM photograph through ld's C API.
 *
 *   ld_correct_c INPUT.pgm|INPUT.ppm [-o OUTPUT] [--alpha A] [--p-min X] [--p-max X] [--p-step X]
 *                [--max-lines N] [--expect-p P --tolerance T]
 *
 * Plain C99 with no image library: binary PNM (P5 gray, P6 colour; 8 or 16 bits) is read and
 * written here. With --expect-p the program fails (exit 3) unless |p - P| <= T, which makes it an
 * end-to-end test of the C API. Exit codes: 0 success, 1 usage or I/O, 2 ld error, 3 mismatch.
 */
#include <ld/ld.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct pnm {
    int width, height, channels, maxval;
    unsigned char* pixels; /* 8-bit samples, or 16-bit ones in native order */
} pnm;

static int pnm_token(FILE* f, long* value)
{
    int c = fgetc(f);
    for (;;) {
        while (c == ' ' || c == '\t' || c == '\r' || c == '\n')
            c = fgetc(f);
        if (c != '#')
            break;
        while (c != '\n' && c != EOF)
            c = fgetc(f);
    }
    if (c < '0' || c > '9')
        return 0;
    *value = 0;
    while (c >= '0' && c <= '9') {
        if (*value > 100000000L)
            return 0;
        *value = *value * 10 + (c - '0');
        c = fgetc(f);
    }
    /* exactly one whitespace byte separates the header from the samples */
    return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

static int pnm_read(const char* path, pnm* img)
{
    FILE* f = fopen(path, "rb");
    char magic[2];
    long w, h, maxval;
    size_t samples, bytes, i;
    if (!f) {
        fprintf(stderr, "ld_correct_c: cannot open %s\n", path);
        return 0;
    }
    if (fread(magic, 1, 2, f) != 2 || magic[0] != 'P' || (magic[1] != '5' && magic[1] != '6') ||
        !pnm_token(f, &w) || !pnm_token(f, &h) || !pnm_token(f, &maxval) || w <= 0 || h <= 0 || maxval <= 0 ||
        maxval > 65535) {
        fprintf(stderr, "ld_correct_c: %s is not a binary PGM/PPM (P5/P6)\n", path);
        fclose(f);
        return 0;
    }
    img->width = (int)w;
    img->height = (int)h;
    img->channels = magic[1] == '5' ? 1 : 3;
    img->maxval = (int)maxval;
    samples = (size_t)w * (size_t)h * (size_t)img->channels;
    bytes = samples * (maxval > 255 ? 2 : 1);
    img->pixels = (unsigned char*)malloc(bytes);
    if (!img->pixels || fread(img->pixels, 1, bytes, f) != bytes) {
        fprintf(stderr, "ld_correct_c: %s is truncated\n", path);
        free(img->pixels);
        fclose(f);
        return 0;
    }
    fclose(f);
    if (maxval > 255) { /* PNM stores 16-bit samples big-endian */
        unsigned short* s = (unsigned short*)(void*)img->pixels;
        for (i = 0; i < samples; ++i)
            s[i] = (unsigned short)((img->pixels[2 * i] << 8) | img->pixels[2 * i + 1]);
    }
    if (img->channels == 3) { /* PPM is RGB, ld's colour images are BGR */
        for (i = 0; i < (size_t)w * (size_t)h; ++i) {
            if (maxval > 255) {
                unsigned short* s = (unsigned short*)(void*)img->pixels + 3 * i;
                unsigned short t = s[0];
                s[0] = s[2];
                s[2] = t;
            } else {
                unsigned char* s = img->pixels + 3 * i;
                unsigned char t = s[0];
                s[0] = s[2];
                s[2] = t;
            }
        }
    }
    return 1;
}

static int pnm_write(const char* path, const pnm* img)
{
    FILE* f = fopen(path, "wb");
    size_t n = (size_t)img->width * (size_t)img->height, i;
    int c, ok = 1;
    if (!f) {
        fprintf(stderr, "ld_correct_c: cannot write %s\n", path);
        return 0;
    }
    fprintf(f, "P%c\n%d %d\n%d\n", img->channels == 1 ? '5' : '6', img->width, img->height, img->maxval);
    for (i = 0; i < n && ok; ++i) {
        for (c = 0; c < img->channels; ++c) {
            /* back from BGR to the file's RGB */
            size_t k = 3 * i + (size_t)(img->channels == 3 ? 2 - c : c);
            if (img->channels == 1)
                k = i;
            if (img->maxval > 255) {
                unsigned short v = ((const unsigned short*)(const void*)img->pixels)[k];
                ok = fputc(v >> 8, f) != EOF && fputc(v & 255, f) != EOF;
            } else {
                ok = fputc(img->pixels[k], f) != EOF;
            }
        }
    }
    if (fclose(f) != 0)
        ok = 0;
    if (!ok)
        fprintf(stderr, "ld_correct_c: error writing %s\n", path);
    return ok;
}

static ld_image view_of(const pnm* img)
{
    ld_image v;
    size_t sample = img->maxval > 255 ? 2 : 1;
    v.struct_size = sizeof v;
    v.data = img->pixels;
    v.width = img->width;
    v.height = img->height;
    v.channels = img->channels;
    v.depth = img->maxval > 255 ? LD_DEPTH_16U : LD_DEPTH_8U;
    v.stride = (ptrdiff_t)((size_t)img->width * (size_t)img->channels * sample);
    v.size = (size_t)v.stride * (size_t)img->height;
    return v;
}

static int ld_failed(const char* what, ld_status s)
{
    fprintf(stderr, "ld_correct_c: %s failed: %s: %s\n", what, ld_status_string(s), ld_last_error_message());
    return 2;
}

static int parse_double(const char* s, double* out)
{
    char* end;
    *out = strtod(s, &end);
    return end != s && *end == '\0';
}

int main(int argc, char** argv)
{
    const char* input = NULL;
    const char* output = NULL;
    double expect_p = NAN, tolerance = 0.05, value;
    ld_params params;
    ld_undistort_options options;
    ld_model model;
    ld_report report;
    ld_result* result = NULL;
    ld_status s;
    pnm in, out;
    ld_image src, dst;
    size_t nlines = 0, npoints = 0, nscores = 0;
    int i, rc = 0;

    params.struct_size = sizeof params;
    options.struct_size = sizeof options;
    model.struct_size = sizeof model;
    report.struct_size = sizeof report;
    if (ld_params_init(&params) != LD_OK || ld_undistort_options_init(&options) != LD_OK)
        return ld_failed("initialisation", LD_ERROR_INTERNAL);
    if (ld_version() / 10000 != LD_VERSION_MAJOR) {
        fprintf(stderr, "ld_correct_c: built for ld %d.x, the library is %d\n", LD_VERSION_MAJOR, ld_version());
        return 1;
    }

    for (i = 1; i < argc; ++i) {
        const char* a = argv[i];
        int has = i + 1 < argc;
        if (!strcmp(a, "-o") && has)
            output = argv[++i];
        else if (!strcmp(a, "--alpha") && has && parse_double(argv[++i], &value))
            options.alpha = value;
        else if (!strcmp(a, "--p-min") && has && parse_double(argv[++i], &value))
            params.p_min = value;
        else if (!strcmp(a, "--p-max") && has && parse_double(argv[++i], &value))
            params.p_max = value;
        else if (!strcmp(a, "--p-step") && has && parse_double(argv[++i], &value))
            params.p_step = value;
        else if (!strcmp(a, "--max-lines") && has && parse_double(argv[++i], &value))
            params.max_lines = (int)value;
        else if (!strcmp(a, "--expect-p") && has && parse_double(argv[++i], &value))
            expect_p = value;
        else if (!strcmp(a, "--tolerance") && has && parse_double(argv[++i], &value))
            tolerance = value;
        else if (a[0] != '-' && !input)
            input = a;
        else {
            fprintf(stderr, "usage: ld_correct_c INPUT.pgm|ppm [-o OUTPUT] [--alpha A] [--p-min X] [--p-max X] "
                            "[--p-step X] [--max-lines N] [--expect-p P --tolerance T]\n");
            return 1;
        }
    }
    if (!input) {
        fprintf(stderr, "ld_correct_c: no input (try --help)\n");
        return 1;
    }
    if (!pnm_read(input, &in))
        return 1;

    src = view_of(&in);
    s = ld_estimate(&src, &params, &model, &report, &result);
    if (s != LD_OK) {
        free(in.pixels);
        return ld_failed("ld_estimate", s);
    }
    ld_result_line_count(result, &nlines);
    ld_result_scores(result, NULL, NULL, 0, &nscores);
    if (nlines > 0)
        ld_result_line(result, 0, NULL, NULL, NULL, &npoints);
    printf("{\"image\": \"%s\", \"width\": %d, \"height\": %d, \"model\": {\"k1\": %.10g, \"k2\": %.10g, "
           "\"cx\": %.6f, \"cy\": %.6f, \"p\": %.6f}, \"p0\": %.4f, \"error0\": %.6f, \"error\": %.6f, "
           "\"num_lines\": %d, \"num_points\": %d, \"first_line_points\": %lu, \"hough_p_values\": %lu, "
           "\"timings_ms\": {\"edges\": %.1f, \"hough\": %.1f, \"refine\": %.1f, \"total\": %.1f}}\n",
           input, report.width, report.height, model.k1, model.k2, model.cx, model.cy, model.p, report.p0,
           report.error0, report.error, report.num_lines, report.num_points, (unsigned long)npoints,
           (unsigned long)nscores, report.time_edges_ms, report.time_hough_ms, report.time_refine_ms,
           report.time_total_ms);
    ld_result_destroy(result);

    if (output) {
        out = in;
        out.pixels = (unsigned char*)malloc(src.size);
        if (!out.pixels) {
            free(in.pixels);
            return 1;
        }
        dst = view_of(&out);
        s = ld_undistort(&src, &dst, &model, &options);
        if (s != LD_OK)
            rc = ld_failed("ld_undistort", s);
        else if (!pnm_write(output, &out))
            rc = 1;
        free(out.pixels);
    }
    free(in.pixels);

    if (rc == 0 && !isnan(expect_p)) {
        if (fabs(model.p - expect_p) > tolerance) {
            fprintf(stderr, "ld_correct_c: p = %.4f, expected %.4f +- %.4f\n", model.p, expect_p, tolerance);
            rc = 3;
        } else {
            fprintf(stderr, "ld_correct_c: p = %.4f matches the expected %.4f +- %.4f\n", model.p, expect_p,
                    tolerance);
        }
    }
    return rc;
}
