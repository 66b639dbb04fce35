/*
 * libFuzzer harness of ld's C API: random bytes become image views (sizes, strides, channels,
 * depths, pixels), estimation parameters, models, undistortion options and point arrays, and go
 * through every entry point. Any crash, sanitizer report or leak is a bug of the library: the C
 * API promises that no input a caller can describe truthfully brings it down.
 *
 * The harness is truthful where a real caller must be (ld_image.size never exceeds the memory
 * behind data, capacities never exceed the buffers) and bounds the work of inputs that are valid
 * but merely slow or huge (tens of thousands of Hough slices, gigapixel outputs), which would
 * stall fuzzing without revealing a defect.
 *
 * Build and run: capi/fuzz/run_fuzz.sh SECONDS.
 */
#include <ld/ld.h>

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct reader {
    const uint8_t* p;
    size_t n;
} reader;

static uint8_t u8(reader* r)
{
    uint8_t v = 0;
    if (r->n) {
        v = *r->p++;
        r->n--;
    }
    return v;
}

static uint16_t u16(reader* r) { return (uint16_t)(u8(r) | (u8(r) << 8)); }

static uint32_t u32(reader* r) { return (uint32_t)u16(r) | ((uint32_t)u16(r) << 16); }

static double raw_double(reader* r)
{
    uint64_t bits = (uint64_t)u32(r) | ((uint64_t)u32(r) << 32);
    double d;
    memcpy(&d, &bits, sizeof d);
    return d;
}

/* A double that is often special (NaN, inf, 0, extremes), otherwise in [lo, hi]. */
static double fuzz_double(reader* r, double lo, double hi)
{
    uint8_t kind = u8(r);
    switch (kind % 16) {
    case 0: return raw_double(r);
    case 1: return NAN;
    case 2: return (kind & 16) ? INFINITY : -INFINITY;
    case 3: return 0.0;
    case 4: return (kind & 16) ? DBL_MAX : -DBL_MAX;
    case 5: return (kind & 16) ? DBL_MIN : -1e-300;
    default: return lo + (hi - lo) * (u16(r) / 65535.0);
    }
}

/* A dimension: usually 1..96, sometimes zero, negative or absurd. */
static int fuzz_dim(reader* r)
{
    uint8_t kind = u8(r);
    switch (kind % 12) {
    case 0: return 0;
    case 1: return -(int)(u8(r) + 1);
    case 2: return INT_MAX;
    case 3: return INT_MIN;
    case 4: return 1 << 21;
    default: return 1 + u8(r) % 96;
    }
}

static int sample_bytes(int depth) { return depth == LD_DEPTH_16U ? 2 : depth == LD_DEPTH_32F ? 4 : 1; }

/* Memory of an image view; the view never claims more than it holds. */
typedef struct buffer {
    unsigned char* base;
    size_t size;
} buffer;

static ld_image fuzz_image(reader* r, buffer* mem, int want_w, int want_h)
{
    ld_image v;
    uint8_t mode = u8(r);
    size_t row, needed, i;
    memset(&v, 0, sizeof v);
    v.struct_size = (mode % 32 == 0) ? (size_t)u8(r) : sizeof v;
    if (mode & 1) {
        /* consistent view: the library must get past validation and do real work */
        static const int chans[3] = { 1, 3, 4 };
        v.width = want_w > 0 ? want_w : 8 + u8(r) % 89;
        v.height = want_h > 0 ? want_h : 8 + u8(r) % 89;
        v.channels = chans[u8(r) % 3];
        v.depth = u8(r) % 3;
        row = (size_t)v.width * (size_t)v.channels * (size_t)sample_bytes(v.depth);
        v.stride = (ptrdiff_t)(row + (size_t)sample_bytes(v.depth) * (u8(r) % 4));
        needed = (size_t)v.stride * (size_t)(v.height - 1) + row;
    } else {
        v.width = want_w > 0 && (mode & 2) ? want_w : fuzz_dim(r);
        v.height = want_h > 0 && (mode & 2) ? want_h : fuzz_dim(r);
        v.channels = (int)(int8_t)u8(r);
        v.depth = (int)(int8_t)u8(r);
        v.stride = (ptrdiff_t)(int32_t)u32(r);
        needed = (size_t)u16(r);
    }
    /* pixels: the rest of the input, tiled to fill the view (plus slack for misalignment) */
    mem->size = needed + 8;
    mem->base = (unsigned char*)malloc(mem->size);
    if (!mem->base) {
        mem->size = 0;
        v.data = NULL;
        return v;
    }
    for (i = 0; i < mem->size; ++i)
        mem->base[i] = r->n ? r->p[i % r->n] : (unsigned char)(i * 31);
    if (v.depth == LD_DEPTH_32F && (mode & 4)) {
        /* mostly sane floats, so that estimation runs on float images too */
        float* f = (float*)(void*)mem->base;
        for (i = 0; i < mem->size / sizeof(float); ++i)
            f[i] = (float)(mem->base[i] & 0xff) / 255.0f;
    }
    {
        size_t shift = (mode & 8) ? (size_t)(u8(r) % 4) : 0; /* sometimes misaligned */
        v.data = (mode % 64 == 63) ? NULL : mem->base + shift;
        v.size = needed <= mem->size - shift ? needed : mem->size - shift;
        if (mode & 16)
            v.size = v.size ? v.size - (u8(r) % 2) : 0; /* one byte short, sometimes */
    }
    return v;
}

static void fuzz_params(reader* r, ld_params* p)
{
    uint8_t mode = u8(r), n, k;
    p->struct_size = sizeof *p;
    ld_params_init(p);
    if (mode % 4 == 0)
        return;
    n = (uint8_t)(u8(r) % 8);
    for (k = 0; k < n; ++k) {
        switch (u8(r) % 22) {
        case 0: p->canny_sigma = fuzz_double(r, 0.1, 8); break;
        case 1: p->canny_low = fuzz_double(r, 0, 1); break;
        case 2: p->canny_high = fuzz_double(r, 0, 1); break;
        case 3: p->max_distance = fuzz_double(r, 0.1, 20); break;
        case 4: p->max_angle = fuzz_double(r, 0.1, 45); break;
        case 5: p->max_lines = (int)(int16_t)u16(r); break;
        case 6: p->angle_step = fuzz_double(r, 0.05, 10); break;
        case 7: p->distance_step = fuzz_double(r, 0.1, 10); break;
        case 8: p->p_min = fuzz_double(r, -0.6, 3); break;
        case 9: p->p_max = fuzz_double(r, -0.6, 5); break;
        case 10: p->p_step = fuzz_double(r, 0.01, 1); break;
        case 11: p->min_length = (int)(int16_t)u16(r); break;
        case 12: p->min_angle_sep = fuzz_double(r, 0, 90); break;
        case 13: p->min_distance_sep = fuzz_double(r, 0, 200); break;
        case 14: p->fast_search = (int)(int8_t)u8(r); break;
        case 15: p->refine_method = (int)(int8_t)u8(r); break;
        case 16: p->model = (int)(int8_t)u8(r); break;
        case 17: p->newton_step = fuzz_double(r, 1e-8, 0.1); break;
        case 18: p->newton_tolerance = fuzz_double(r, 0, 1e-2); break;
        case 19: p->max_iterations = (int)(int16_t)u16(r); break;
        case 20: p->cross_check_tolerance = fuzz_double(r, 0, 1); break;
        default: p->struct_size = (size_t)u16(r); break;
        }
    }
    /* Bound the work of valid settings: at most ~64 slices of p, 0.05 deg, 0.1 px, 500 iterations. */
    if (isfinite(p->p_min) && isfinite(p->p_max) && isfinite(p->p_step) && p->p_step > 0 &&
        p->p_max > p->p_min && (p->p_max - p->p_min) / p->p_step > 64)
        p->p_step = (p->p_max - p->p_min) / 64;
    if (isfinite(p->angle_step) && p->angle_step > 0 && p->angle_step < 0.05)
        p->angle_step = 0.05;
    if (isfinite(p->distance_step) && p->distance_step > 0 && p->distance_step < 0.1)
        p->distance_step = 0.1;
    if (p->max_iterations > 500)
        p->max_iterations = 500;
}

static void fuzz_model(reader* r, ld_model* m, int w, int h)
{
    uint8_t mode = u8(r);
    m->struct_size = (mode % 32 == 1) ? (size_t)u8(r) : sizeof *m;
    m->k1 = fuzz_double(r, -1e-4, 1e-4);
    m->k2 = (mode & 2) ? fuzz_double(r, -1e-9, 1e-9) : 0.0;
    m->cx = (mode & 4) ? fuzz_double(r, -50, 150) : ((double)w - 1) / 2.0;
    m->cy = (mode & 8) ? fuzz_double(r, -50, 150) : ((double)h - 1) / 2.0;
    m->p = raw_double(r);
}

static void fuzz_options(reader* r, ld_undistort_options* o)
{
    uint8_t mode = u8(r);
    o->struct_size = sizeof *o;
    ld_undistort_options_init(o);
    if (mode & 1)
        o->alpha = fuzz_double(r, -1, 1.2);
    if (mode & 2) {
        /* outputs of up to 128 x 128, or nonsense sizes */
        o->output_width = (mode & 16) ? fuzz_dim(r) : u8(r) % 129;
        o->output_height = (mode & 16) ? fuzz_dim(r) : u8(r) % 129;
        if (o->output_width > 128 && o->output_width < (1 << 20))
            o->output_width = 128;
        if (o->output_height > 128 && o->output_height < (1 << 20))
            o->output_height = 128;
    }
    if (mode & 4)
        o->interpolation = (int)(int8_t)u8(r);
    if (mode & 8)
        o->border_value = fuzz_double(r, 0, 300);
    if (mode % 64 == 32)
        o->struct_size = (size_t)u8(r);
}

static volatile double sink;

static void use_result(reader* r, const ld_result* res)
{
    size_t n = 0, np = 0, i, cap, k;
    double a, d, v;
    const float* xy = NULL;
    const double* pv = NULL;
    const double* sc = NULL;
    const char* text = NULL;
    ld_model m;
    ld_report rep;
    double* buf;
    m.struct_size = sizeof m;
    rep.struct_size = sizeof rep;
    ld_result_model(res, &m);
    ld_result_report(res, &rep);
    ld_result_line_count(res, &n);
    for (i = 0; i < n + 2; ++i) {
        if (ld_result_line(res, i, &a, &d, &v, &np) == LD_OK)
            sink += a + d + v;
        if (ld_result_line_points_ptr(res, i, &xy, &np) == LD_OK)
            for (k = 0; k < 2 * np; ++k)
                sink += xy[k];
        cap = u8(r);
        buf = (double*)malloc(2 * sizeof(double) * (cap + 1));
        if (buf && ld_result_line_points(res, i, buf, cap, &np) == LD_OK)
            for (k = 0; k < 2 * np; ++k)
                sink += buf[k];
        free(buf);
    }
    ld_result_line(res, (size_t)-1, NULL, NULL, NULL, NULL);
    if (ld_result_scores_ptr(res, &pv, &sc, &n) == LD_OK)
        for (k = 0; k < n; ++k)
            sink += pv[k] + sc[k];
    cap = u8(r);
    buf = (double*)malloc(sizeof(double) * (cap + 1));
    if (buf)
        ld_result_scores(res, buf, (u8(r) & 1) ? buf : NULL, cap, &n);
    free(buf);
    ld_result_warning_count(res, &n);
    for (i = 0; i <= n; ++i)
        if (ld_result_warning(res, i, &text) == LD_OK)
            sink += (double)strlen(text);
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    reader r;
    uint8_t ops;
    ld_params params;
    ld_model model;
    ld_report report;
    ld_result* result = NULL;
    ld_undistort_options options;
    ld_undistorter* u = NULL;
    buffer src_mem = { NULL, 0 }, dst_mem = { NULL, 0 }, pts_mem = { NULL, 0 };
    ld_image src, dst;
    int ow, oh;
    ld_status s;

    r.p = data;
    r.n = size;
    ops = u8(&r);
    fuzz_params(&r, &params);
    src = fuzz_image(&r, &src_mem, 0, 0);
    model.struct_size = sizeof model;
    report.struct_size = (ops & 64) ? (size_t)u8(&r) : sizeof report;

    if (ops & 1) {
        s = ld_estimate(&src, (ops & 2) ? &params : NULL, &model, &report, (ops & 4) ? &result : NULL);
        (void)ld_status_string(s);
        sink += (double)strlen(ld_last_error_message());
        if (s == LD_OK && result)
            use_result(&r, result);
        ld_result_destroy(result);
        result = NULL;
    }
    if (ops & 8) {
        /* undistortion: one-shot and through an undistorter, same options */
        fuzz_model(&r, &model, src.width, src.height);
        fuzz_options(&r, &options);
        ow = options.output_width > 0 ? options.output_width : src.width;
        oh = options.output_height > 0 ? options.output_height : src.height;
        if (ow > 128 || oh > 128)
            ow = oh = 0; /* let the view be nonsense instead of huge */
        dst = fuzz_image(&r, &dst_mem, ow, oh);
        if (u8(&r) & 1) {
            dst.channels = src.channels;
            dst.depth = src.depth;
        }
        ld_undistort(&src, &dst, &model, (ops & 16) ? &options : NULL);
        ld_undistort(&src, &src, &model, (ops & 16) ? &options : NULL);
        if (src.width <= 128 && src.height <= 128 &&
            ld_undistorter_create(&model, src.width, src.height, (ops & 16) ? &options : NULL, &u) == LD_OK) {
            ld_undistorter_size(u, &ow, &oh, NULL, NULL);
            ld_undistorter_apply(u, &src, &dst);
            ld_undistorter_apply(u, &dst, &dst);
        }
        ld_undistorter_destroy(u);
        u = NULL;
    }
    if (ops & 32) {
        /* points: the remaining bytes as doubles, in place or not */
        size_t count = r.n / 16, i;
        double* pts;
        fuzz_model(&r, &model, 64, 48);
        pts_mem.size = count * 2 * sizeof(double) + sizeof(double);
        pts_mem.base = (unsigned char*)malloc(pts_mem.size);
        pts = (double*)(void*)pts_mem.base;
        if (pts) {
            for (i = 0; i < 2 * count; ++i)
                pts[i] = raw_double(&r);
            ld_undistort_points(&model, pts, pts, count);
            ld_distort_points(&model, pts, pts, count);
            ld_model_from_p(pts[0], fuzz_dim(&r), fuzz_dim(&r), &model);
        }
    }
    if (ops & 128) {
        options.struct_size = (size_t)u8(&r);
        ld_undistort_options_init(&options);
        params.struct_size = (size_t)u16(&r);
        ld_params_init(&params);
    }
    free(src_mem.base);
    free(dst_mem.base);
    free(pts_mem.base);
    return 0;
}
