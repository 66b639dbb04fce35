// Stage 1 of the method (§2 of the paper): Canny edge points with their orientation.
#include "precomp.hpp"
#include <opencv2/core/hal/intrin.hpp>

namespace cv {
namespace ld {

namespace detail {

Mat pictureLevels(InputArray image)
{
    const Mat src = image.getMat();
    if (src.depth() != CV_32F || src.empty() || src.dims != 2)
        return src;  // not a float image, or one stage 1 refuses with its own message
    /* A float image is often an 8- or 16-bit picture converted (x / 255 or x / 65535 into
    OpenCV's [0, 1], or the whole numbers themselves, as numpy's astype gives). Read as float its
    grey levels differ from the integer picture's in the last bits (cvtColor rounds a 16-bit sum,
    not a float one), and those bits move a few of 20000 edge points across the percentile
    thresholds and non-maximum suppression's ties: enough to change which of two nearly tied
    Hough values is p0 (webcam960 left5: p = -0.006 as 8-bit, -0.104 as float). Such an image is
    read as the 16-bit picture it holds, so that it gives the integer picture's answer bit for bit.
    The test is exact enough that no other image passes it: k / 255 and k / 65535 in float lie
    within 0.004 of a step of 1 / 65535 (float's 24 bits), while a value that is not a picture's
    level lies within 0.01 of one with probability 0.02, and every value must. */
    const Mat values = src.reshape(1);  // a view: rows stay, so a view into a larger image is fine
    const int n = values.cols;
    auto levels = [&](double gain, double top) {
        for (int y = 0; y < values.rows; ++y)
        {
            const float* v = values.ptr<float>(y);
            for (int i = 0; i < n; ++i)
            {
                const double x = (double)v[i] * gain;
                if (!(x >= 0.0 && x <= top && std::abs(x - std::nearbyint(x)) <= 0.01))
                    return false;
            }
        }
        return true;
    };
    double gain = 0;
    if (levels(65535.0, 65535.0))
        gain = 65535.0;  // [0, 1] in steps of a 16-bit (or an 8-bit: k / 255 = 257 k / 65535) level
    else if (levels(1.0, 65535.0))
    {   // whole numbers: an 8-bit picture when none exceeds 255 (widened as stage 1 widens 8 bits)
        double hi = 0;
        minMaxLoc(values, nullptr, &hi);
        gain = hi <= 255.0 ? 257.0 : 1.0;
    }
    if (gain == 0)
        return src;
    Mat picture;
    src.convertTo(picture, CV_16U, gain);  // saturate_cast rounds to the nearest level
    return picture;
}

namespace {

/** The single-channel image of an image ld accepts (a view of it when it is gray, else its
conversion to gray), and in @p scale the factor its values take when converted to CV_32F;
throws a clear error for anything else. */
Mat toGray(InputArray image, const char* argName, double& scale)
{
    Mat src = image.getMat();
    if (src.empty())
        CV_Error_(Error::StsBadArg, ("%s is empty", argName));
    if (src.dims != 2)
        CV_Error_(Error::StsBadArg, ("%s must be a 2-D image, got %d dimensions", argName, src.dims));
    const int cn = src.channels();
    if (cn != 1 && cn != 3 && cn != 4)
        CV_Error_(Error::StsUnsupportedFormat, ("%s has %d channels; ld takes 1 (gray), 3 (BGR) or 4 (BGRA)", argName, cn));
    int depth = src.depth();
    if (depth != CV_8U && depth != CV_16U && depth != CV_32F)
        CV_Error_(Error::StsUnsupportedFormat, ("%s has depth %s; ld takes CV_8U, CV_16U or CV_32F", argName,
                                                depthToString(depth)));
    checkImageSize(src.size(), argName);
    if (depth == CV_32F && !checkRange(src, true))
        CV_Error_(Error::StsBadArg, ("%s contains NaN or infinite values", argName));
    if (depth == CV_32F)
    {   // an 8- or 16-bit picture stored as float is read as that picture
        src = pictureLevels(src);
        depth = src.depth();
    }
    Mat gray;
    gray.allocator = largeBufferAllocator();
    /* Colour to grey without rounding to 8 bits: an 8-bit colour image is widened to 16 bits
    (x * 257, exact) first, so that its grey levels are those of the same picture stored as 16-bit
    or float. Rounding the weighted sum to 8 bits moves edge points across the percentile
    thresholds and non-maximum suppression's ties: the same photo gave p = 2.613 as 8-bit BGR and
    2.650 as 16-bit (building.png), 2.56 and 2.18 (a fisheye). */
    if (cn > 1)
    {
        /* In stripes of rows side by side: both steps act on each pixel alone, so the grey image
        is the one of converting the whole image at once, bit for bit, and a stripe's widened
        rows stay in the cache. Done whole and serially, the conversion was 1.4 ms of the 8.6 ms
        of building.png's stage 1. */
        gray.create(src.size(), CV_MAKETYPE(depth == CV_8U ? CV_16U : depth, 1));
        const int code = cn == 3 ? COLOR_BGR2GRAY : COLOR_BGRA2GRAY;
        const int stripeRows = 64;
        const int stripes = (src.rows + stripeRows - 1) / stripeRows;
        parallel_for_(Range(0, stripes), [&](const Range& r) {
            Mat wide; // one stripe's colour widened to 16 bits, reused by the stripes of this range
            for (int t = r.start; t < r.end; ++t)
            {
                const int y0 = t * stripeRows, y1 = std::min(src.rows, y0 + stripeRows);
                Mat colour = src.rowRange(y0, y1);
                if (depth == CV_8U)
                {
                    colour.convertTo(wide, CV_16U, 257.0);
                    colour = wide;
                }
                Mat out = gray.rowRange(y0, y1); // the right size and type: cvtColor writes into it
                cvtColor(colour, out, code);
            }
        });
    }
    else
        gray = src;
    // 8-bit grey is read as the 16-bit picture x * 257 (exact in float), as 8-bit colour is: the
    // float arithmetic of the filters then sees the same values for both (fisheye640's 10-59-57
    // in grey gave p = 6.136 as 8 bits, 6.128 as the same picture in 16 bits).
    scale = gray.depth() == CV_8U ? 257.0 : 1.0;
    if (depth == CV_32F)
    {
        // Percentile thresholds and orientations do not depend on the scale of the grey levels,
        // but finite values near FLT_MAX overflow the gradient; bring them to [-1, 1] first.
        double lo = 0, hi = 0;
        minMaxLoc(gray, &lo, &hi);
        const double peak = std::max(std::abs(lo), std::abs(hi));
        scale = peak > 1.0 ? 1.0 / peak : 1.0;
    }
    return gray;
}

} // namespace

} // namespace detail

namespace {

const int kHistogramBins = 65536;

/** Fine histogram of the gradient norm for the percentiles: bin cvRound(v * scale). O(N) where
sorting is O(N log N); its resolution (max/65536) is far below any meaningful change of a Canny
threshold. One histogram serves both thresholds; stripes of rows count in parallel into their
own histograms, summed at the end (integer counts: the same histogram whatever the split). */
std::vector<int> normHistogram(const Mat& norm, float scale)
{
    const int stripes = std::max(1, std::min(getNumThreads(), norm.rows / 64));
    std::vector<std::vector<int>> partial(stripes);
    parallel_for_(Range(0, stripes), [&](const Range& r) {
        for (int t = r.start; t < r.end; ++t)
        {
            std::vector<int>& hist = partial[t];
            hist.assign(kHistogramBins, 0);
            const int y0 = (int)((int64)norm.rows * t / stripes), y1 = (int)((int64)norm.rows * (t + 1) / stripes);
            alignas(16) int idx[4];
            for (int y = y0; y < y1; ++y)
            {
                const float* row = norm.ptr<float>(y);
                int x = 0;
#if CV_SIMD128
                const v_float32x4 vscale = v_setall_f32(scale);
                for (; x + 4 <= norm.cols; x += 4)
                {
                    // cvtps2dq rounds as cvRound's cvtss2si does (to nearest even).
                    v_store_aligned(idx, v_round(v_load(row + x) * vscale));
                    ++hist[idx[0]];
                    ++hist[idx[1]];
                    ++hist[idx[2]];
                    ++hist[idx[3]];
                }
#endif
                for (; x < norm.cols; ++x)
                    ++hist[cvRound(row[x] * scale)];
            }
        }
    }, (double)stripes);
    std::vector<int> hist = std::move(partial[0]);
    for (int t = 1; t < stripes; ++t)
        for (int b = 0; b < kHistogramBins; ++b)
            hist[b] += partial[t][b];
    return hist;
}

//! Value below which a fraction q of the samples fall, from the histogram of normHistogram.
float percentile(const std::vector<int>& hist, size_t total, double q, float scale, float maxValue)
{
    const double target = q * (double)total;
    double cumulative = 0.0;
    for (int b = 0; b < kHistogramBins; ++b)
    {
        if (cumulative + hist[b] >= target)
        {
            // interpolate inside the bin, whose samples are spread over [b - 0.5, b + 0.5)
            const double frac = hist[b] > 0 ? (target - cumulative) / hist[b] : 0.0;
            return (float)(std::max(0.0, b - 0.5 + frac) / scale);
        }
        cumulative += hist[b];
    }
    return maxValue;
}

//! Bilinear sample of a CV_32F image at (x, y), clamped to the image.
inline float sampleBilinear(const Mat& img, float x, float y)
{
    x = std::min(std::max(x, 0.f), img.cols - 1.f);
    y = std::min(std::max(y, 0.f), img.rows - 1.f);
    const int x0 = std::min((int)x, img.cols - 2), y0 = std::min((int)y, img.rows - 2);
    const float fx = x - x0, fy = y - y0;
    const float* r0 = img.ptr<float>(y0);
    const float* r1 = img.ptr<float>(y0 + 1);
    return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

#if CV_SIMD128
/** sampleBilinear at four points, with the same float operations in the same order, so the same
values (the clamps see the same operands; max(-0, 0) may give +0 where std::max gives -0, which
no later operation distinguishes). @p img must be continuous. */
inline v_float32x4 sampleBilinear4(const Mat& img, v_float32x4 x, v_float32x4 y)
{
    const v_float32x4 zero = v_setzero_f32(), one = v_setall_f32(1.f);
    x = v_min(v_max(x, zero), v_setall_f32(img.cols - 1.f));
    y = v_min(v_max(y, zero), v_setall_f32(img.rows - 1.f));
    const v_int32x4 x0 = v_min(v_trunc(x), v_setall_s32(img.cols - 2));
    const v_int32x4 y0 = v_min(v_trunc(y), v_setall_s32(img.rows - 2));
    const v_float32x4 fx = x - v_cvt_f32(x0), fy = y - v_cvt_f32(y0);
    const int stride = (int)(img.step1());
    alignas(16) int i0[4], i1[4];
    const v_int32x4 base = y0 * v_setall_s32(stride) + x0;
    v_store_aligned(i0, base);
    v_store_aligned(i1, base + v_setall_s32(stride));
    const float* p = img.ptr<float>();
    const v_float32x4 a(p[i0[0]], p[i0[1]], p[i0[2]], p[i0[3]]);
    const v_float32x4 b(p[i0[0] + 1], p[i0[1] + 1], p[i0[2] + 1], p[i0[3] + 1]);
    const v_float32x4 c(p[i1[0]], p[i1[1]], p[i1[2]], p[i1[3]]);
    const v_float32x4 d(p[i1[0] + 1], p[i1[1] + 1], p[i1[2] + 1], p[i1[3] + 1]);
    return (one - fy) * ((one - fx) * a + fx * b) + fy * ((one - fx) * c + fx * d);
}

/** The 4x4 neighbourhoods of pixels (x .. x + 3, y): columns x - 1 ... x + 5 of rows y - 1 ...
y + 2, loaded once for the samples ahead of and behind the four pixels. A sample one pixel away
along a unit gradient has its bilinear corners among them, so sample() picks them by comparisons
instead of sixteen scalar loads (a third of non-maximum suppression's time at 24 MP went to those
gathers). The clamps, the corners and the arithmetic are sampleBilinear4's, so are the values.
Only for 1 <= y <= rows - 3 and 1 <= x, x + 5 <= cols - 1, where every corner is inside. */
struct Neighbourhood4
{
    Neighbourhood4(const Mat& img, int x, int y) : cols(img.cols), rows(img.rows), x0(x), y0(y)
    {
        for (int r = 0; r < 4; ++r)
        {
            const float* p = img.ptr<float>(y - 1 + r) + x - 1;
            for (int c = 0; c < 4; ++c)
                v[r][c] = v_load(p + c);
        }
    }

    v_float32x4 sample(v_float32x4 x, v_float32x4 y) const
    {
        const v_float32x4 zero = v_setzero_f32(), one = v_setall_f32(1.f);
        x = v_min(v_max(x, zero), v_setall_f32(cols - 1.f));
        y = v_min(v_max(y, zero), v_setall_f32(rows - 1.f));
        const v_int32x4 xi = v_min(v_trunc(x), v_setall_s32(cols - 2));
        const v_int32x4 yi = v_min(v_trunc(y), v_setall_s32(rows - 2));
        const v_float32x4 fx = x - v_cvt_f32(xi), fy = y - v_cvt_f32(yi);
        // Offsets of the top-left corner from the pixel: -1, 0 or 1 in each direction.
        const v_int32x4 dx = xi - (v_setall_s32(x0) + v_int32x4(0, 1, 2, 3)), dy = yi - v_setall_s32(y0);
        const v_int32x4 minusOne = v_setall_s32(-1), zeroOffset = v_setzero_s32();
        const v_float32x4 xm = v_reinterpret_as_f32(dx == minusOne), x0m = v_reinterpret_as_f32(dx == zeroOffset);
        const v_float32x4 ym = v_reinterpret_as_f32(dy == minusOne), y0m = v_reinterpret_as_f32(dy == zeroOffset);
        // Per row of the neighbourhood, its left (column offset dx) and right (dx + 1) corners.
        v_float32x4 left[4], right[4];
        for (int r = 0; r < 4; ++r)
        {
            left[r] = v_select(xm, v[r][0], v_select(x0m, v[r][1], v[r][2]));
            right[r] = v_select(xm, v[r][1], v_select(x0m, v[r][2], v[r][3]));
        }
        auto pickRow = [&](const v_float32x4* col, int below) {
            return v_select(ym, col[below], v_select(y0m, col[1 + below], col[2 + below]));
        };
        const v_float32x4 a = pickRow(left, 0), b = pickRow(right, 0), c = pickRow(left, 1), d = pickRow(right, 1);
        return (one - fy) * ((one - fx) * a + fx * b) + fy * ((one - fx) * c + fx * d);
    }

    int cols, rows, x0, y0;
    v_float32x4 v[4][4];
};
#endif

//! Sub-pixel position of the peak of the gradient norm along the gradient, from the norms one
//! pixel behind, at and one pixel ahead: the vertex of the parabola through them, in [-0.5, 0.5].
inline float parabolaVertex(float behind, float m, float ahead)
{
    const float curvature = behind - 2.f * m + ahead;
    return curvature < 0.f ? std::min(0.5f, std::max(-0.5f, 0.5f * (behind - ahead) / curvature)) : 0.f;
}

enum : uchar { NOT_EDGE = 0, CANDIDATE = 1, EDGE = 2 };

/* The image-sized buffers of one call: the gradient, its norm and the pixel states. A thread keeps
them for its next call when they take at most kKeptScratchBytes (13 bytes a pixel: images up to
2.5 MP, 1920x1080 included), so that estimating frame after frame, or a batch of photographs of
one size, reuses memory already mapped: freed, glibc returns buffers of this size to the system,
and mapping them again (page faults, pages cleared by the kernel) cost building.png's stage 1
2.5 ms of its 10.4 inside an estimate. Larger images release theirs at the end of the call, so a
thread holds 32 MiB at most. */
const size_t kKeptScratchBytes = size_t(32) << 20;

struct EdgeScratch
{
    Mat gx, gy, norm, state;
    void create(Size size)
    {
        for (Mat* m : { &gx, &gy, &norm })
            if (m->size() != size)
                *m = detail::largeBuffer(size, CV_32F);
        if (state.size() != size)
            state = detail::largeBuffer(size, CV_8U);
    }
};

thread_local EdgeScratch keptScratch;

} // namespace

void detectOrientedEdges(InputArray image, OutputArray points, OutputArray orientations, double sigma,
                         double lowPercentile, double highPercentile, OutputArray edgeMap, bool subpixel)
{
    if (!std::isfinite(sigma) || sigma <= 0.0 || sigma > 100.0)
        CV_Error_(Error::StsOutOfRange, ("sigma must be in (0, 100], got %g", sigma));
    if (!std::isfinite(lowPercentile) || !std::isfinite(highPercentile) || lowPercentile < 0.0 ||
        highPercentile >= 1.0 || lowPercentile > highPercentile)
        CV_Error_(Error::StsOutOfRange, ("percentiles must satisfy 0 <= low <= high < 1, got low %g, high %g",
                                         lowPercentile, highPercentile));
    double scale = 1.0;
    const Mat gray = detail::toGray(image, "image", scale);
    const int h = gray.rows, w = gray.cols;

    /* Smoothing and gradient in one pass over stripes of rows, in parallel: each stripe converts
    the grey rows it needs to float, smooths them into a buffer of its own and takes the gradient
    of that, so the float image and the smoothed one never exist whole (at 24 MP they were 96 MB
    each, written and read again from memory). Every filter runs on a view whose parent buffer
    holds the rows around it that the whole image has (the kernel's reach), or ends where the
    image ends: OpenCV's filters read the rows around a view from its parent and apply the border
    only at the parent's edges, so the result is the same bit for bit as filtering the whole
    image at once.

    The paper uses a recursive approximation of the Gaussian for speed; OpenCV's separable kernel
    is exact to 3 sigma and fast enough, so accuracy wins here. The masks of §2 are separable:
    0.5 * [a b a]^T x [-1 0 1] with a = (2 - sqrt 2)/2, b = sqrt 2 - 1; their gradient norm is
    invariant under 45-degree rotations. */
    const int radius = std::max(1, (int)std::ceil(3.0 * sigma));
    const float a = (float)((2.0 - std::sqrt(2.0)) / 2.0), b = (float)(std::sqrt(2.0) - 1.0);
    const Matx13f smoothing(a, b, a);
    const Matx13f difference(-0.5f, 0.f, 0.5f);
    const bool keep = (size_t)gray.total() * (3 * sizeof(float) + 1) <= kKeptScratchBytes;
    EdgeScratch localScratch;
    if (!keep)
        keptScratch = EdgeScratch();  // a large image: the kept buffers would only add to its memory
    EdgeScratch& scratch = keep ? keptScratch : localScratch;
    scratch.create(gray.size());
    Mat gx = scratch.gx, gy = scratch.gy, norm = scratch.norm;
    // Stripes of 64 rows keep a stripe's float rows and smoothed rows (with their margins) in the
    // last-level cache at 6000 pixels a row.
    const int filterRows = 64;
    const int filterStripes = (h + filterRows - 1) / filterRows;
    std::vector<double> stripeMax(filterStripes, 0.0);
    parallel_for_(Range(0, filterStripes), [&](const Range& r) {
        Mat grayRows, smoothRows;  // reused by the stripes of this range
        for (int t = r.start; t < r.end; ++t)
        {
            const int y0 = t * filterRows, y1 = std::min(h, y0 + filterRows);
            // The gradient of rows y0 .. y1 - 1 reads the smoothed rows s0 .. s1 - 1, and their
            // smoothing the grey rows g0 .. g1 - 1.
            const int s0 = std::max(0, y0 - 1), s1 = std::min(h, y1 + 1);
            const int g0 = std::max(0, s0 - radius), g1 = std::min(h, s1 + radius);
            gray.rowRange(g0, g1).convertTo(grayRows, CV_32F, scale);
            smoothRows.create(s1 - s0, w, CV_32F);
            GaussianBlur(grayRows.rowRange(s0 - g0, s1 - g0), smoothRows, Size(2 * radius + 1, 2 * radius + 1), sigma,
                         sigma, BORDER_REFLECT);
            const Mat smoothed = smoothRows.rowRange(y0 - s0, y1 - s0);
            Mat sx = gx.rowRange(y0, y1), sy = gy.rowRange(y0, y1), sn = norm.rowRange(y0, y1);
            sepFilter2D(smoothed, sx, CV_32F, difference, smoothing, Point(-1, -1), 0, BORDER_REFLECT);
            sepFilter2D(smoothed, sy, CV_32F, smoothing, difference, Point(-1, -1), 0, BORDER_REFLECT);
            magnitude(sx, sy, sn);
            minMaxLoc(sn, nullptr, &stripeMax[t]);
        }
    }, (double)std::min(filterStripes, 4 * getNumThreads()));
    CV_Assert(norm.isContinuous());
    const double maxNorm = *std::max_element(stripeMax.begin(), stripeMax.end());

    float high = 0.f, low = 0.f;
    if (maxNorm > 0)
    {
        const float binScale = (kHistogramBins - 1) / (float)maxNorm;
        const std::vector<int> hist = normHistogram(norm, binScale);
        high = percentile(hist, norm.total(), highPercentile, binScale, (float)maxNorm);
        low = percentile(hist, norm.total(), lowPercentile, binScale, (float)maxNorm);
    }

    // Non-maximum suppression along the gradient, with the two neighbours interpolated at one
    // pixel distance (finer than the usual 4-sector quantisation). The > / >= pair keeps exactly
    // one pixel on a two-pixel plateau. The strong pixels found seed the hysteresis, in stripes
    // of rows so that no pass over the whole image is needed to find them.
    Mat state = scratch.state;
    state.setTo(Scalar(NOT_EDGE));
    const int stripes = std::max(1, std::min(getNumThreads() * 4, (h - 2) / 16));
    std::vector<std::vector<Point>> seeds(stripes);
    parallel_for_(Range(0, stripes), [&](const Range& range) {
        for (int t = range.start; t < range.end; ++t)
        {
            const int y0 = 1 + (int)((int64)(h - 2) * t / stripes), y1 = 1 + (int)((int64)(h - 2) * (t + 1) / stripes);
            std::vector<Point>& strong = seeds[t];
            for (int y = y0; y < y1; ++y)
            {
                const float* n = norm.ptr<float>(y);
                const float* dx = gx.ptr<float>(y);
                const float* dy = gy.ptr<float>(y);
                uchar* s = state.ptr<uchar>(y);
                auto classify = [&](int x, float m, float ahead, float behind) {
                    if (m > ahead && m >= behind)
                    {
                        s[x] = m > high ? EDGE : CANDIDATE;
                        if (s[x] == EDGE)
                            strong.emplace_back(x, y);
                    }
                };
                int x = 1;
#if CV_SIMD128
                // Most pixels are below the low threshold: four are tested at once, and the
                // bilinear samples are taken only when one of them passes.
                const v_float32x4 vlow = v_setall_f32(low), zero = v_setzero_f32();
                const v_float32x4 vy = v_setall_f32((float)y);
                const v_float32x4 lane(0.f, 1.f, 2.f, 3.f);
                alignas(16) float ahead[4], behind[4];
                for (; x + 4 <= w - 1; x += 4)
                {
                    const v_float32x4 m = v_load(n + x);
                    const v_float32x4 pass = (m > vlow) & (m > zero);
                    if (!v_check_any(pass))
                        continue;
                    const v_float32x4 ux = v_load(dx + x) / m, uy = v_load(dy + x) / m;
                    const v_float32x4 vx = v_setall_f32((float)x) + lane;
                    if (y <= h - 3 && x + 5 <= w - 1)
                    {
                        const Neighbourhood4 around(norm, x, y);
                        v_store_aligned(ahead, around.sample(vx + ux, vy + uy));
                        v_store_aligned(behind, around.sample(vx - ux, vy - uy));
                    }
                    else
                    {
                        v_store_aligned(ahead, sampleBilinear4(norm, vx + ux, vy + uy));
                        v_store_aligned(behind, sampleBilinear4(norm, vx - ux, vy - uy));
                    }
                    int bits = v_signmask(pass);
                    while (bits)
                    {
                        const int j = trailingZeros32((unsigned)bits);
                        bits &= bits - 1;
                        classify(x + j, n[x + j], ahead[j], behind[j]);
                    }
                }
#endif
                for (; x < w - 1; ++x)
                {
                    const float m = n[x];
                    if (m <= low || m <= 0.f)
                        continue;
                    const float ux = dx[x] / m, uy = dy[x] / m;
                    classify(x, m, sampleBilinear(norm, x + ux, y + uy), sampleBilinear(norm, x - ux, y - uy));
                }
            }
        }
    }, (double)stripes);

    // Hysteresis: grow from the strong pixels through 8-connected candidates (an explicit stack
    // instead of the paper's recursion, which can overflow the call stack on large images). The
    // order of the growth does not change which pixels it reaches.
    std::vector<Point> stack;
    size_t seedCount = 0;
    for (const std::vector<Point>& v : seeds)
        seedCount += v.size();
    stack.reserve(seedCount);
    for (std::vector<Point>& v : seeds)
    {
        stack.insert(stack.end(), v.begin(), v.end());
        std::vector<Point>().swap(v);
    }
    while (!stack.empty())
    {
        const Point q = stack.back();
        stack.pop_back();
        for (int oy = -1; oy <= 1; ++oy)
        {
            uchar* s = state.ptr<uchar>(q.y + oy);
            for (int ox = -1; ox <= 1; ++ox)
                if (s[q.x + ox] == CANDIDATE)
                {
                    s[q.x + ox] = EDGE;
                    stack.emplace_back(q.x + ox, q.y + oy);
                }
        }
    }

    // The edge pixels in raster order, in stripes that are concatenated in order. The sub-pixel
    // shift is recomputed here for the few edge pixels rather than stored for every candidate.
    std::vector<std::vector<Point2f>> stripePts(stripes);
    std::vector<std::vector<float>> stripeAngles(stripes);
    parallel_for_(Range(0, stripes), [&](const Range& range) {
        for (int t = range.start; t < range.end; ++t)
        {
            const int y0 = 1 + (int)((int64)(h - 2) * t / stripes), y1 = 1 + (int)((int64)(h - 2) * (t + 1) / stripes);
            std::vector<Point2f>& pts = stripePts[t];
            std::vector<float>& angles = stripeAngles[t];
            for (int y = y0; y < y1; ++y)
            {
                const uchar* s = state.ptr<uchar>(y);
                const float* dx = gx.ptr<float>(y);
                const float* dy = gy.ptr<float>(y);
                const float* n = norm.ptr<float>(y);
                auto emit = [&](int x) {
                    float shift = 0.f;
                    if (subpixel)
                    {
                        const float m = n[x];
                        const float ux = dx[x] / m, uy = dy[x] / m;
                        const float ahead = sampleBilinear(norm, x + ux, y + uy);
                        const float behind = sampleBilinear(norm, x - ux, y - uy);
                        shift = parabolaVertex(behind, m, ahead) / m;
                    }
                    pts.emplace_back(x + shift * dx[x], y + shift * dy[x]);
                    angles.push_back(std::atan2(dy[x], dx[x]));
                };
                int x = 1;
#if CV_SIMD128
                const v_uint8x16 edge = v_setall_u8(EDGE);
                for (; x + 16 <= w - 1; x += 16)
                {
                    int bits = v_signmask(v_load(s + x) == edge);
                    while (bits)
                    {
                        const int j = trailingZeros32((unsigned)bits);
                        bits &= bits - 1;
                        emit(x + j);
                    }
                }
#endif
                for (; x < w - 1; ++x)
                    if (s[x] == EDGE)
                        emit(x);
            }
        }
    }, (double)stripes);
    std::vector<Point2f> pts;
    std::vector<float> angles;
    size_t total = 0;
    for (const std::vector<Point2f>& v : stripePts)
        total += v.size();
    pts.reserve(total);
    angles.reserve(total);
    for (int t = 0; t < stripes; ++t)
    {
        pts.insert(pts.end(), stripePts[t].begin(), stripePts[t].end());
        angles.insert(angles.end(), stripeAngles[t].begin(), stripeAngles[t].end());
    }
    Mat(pts).copyTo(points);
    Mat(angles).copyTo(orientations);
    if (edgeMap.needed())
    {
        Mat edges = (state == EDGE);
        edges.copyTo(edgeMap);
    }
}

} // namespace ld
} // namespace cv
