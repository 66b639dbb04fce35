// Stage 1 of the method (§2 of the paper): Canny edge points with their orientation.
#include "precomp.hpp"

namespace cv {
namespace ld {

namespace detail {

//! Gray CV_32F copy of an image ld accepts; throws a clear error for anything else.
Mat toGrayFloat(InputArray image, const char* argName)
{
    Mat src = image.getMat();
    if (src.empty())
        CV_Error_(Error::StsBadArg, ("%s is empty", argName));
    if (src.dims != 2)
        CV_Error_(Error::StsBadArg, ("%s must be a 2-D image, got %d dimensions", argName, src.dims));
    const int cn = src.channels();
    if (cn != 1 && cn != 3 && cn != 4)
        CV_Error_(Error::StsUnsupportedFormat, ("%s has %d channels; ld takes 1 (gray), 3 (BGR) or 4 (BGRA)", argName, cn));
    const int depth = src.depth();
    if (depth != CV_8U && depth != CV_16U && depth != CV_32F)
        CV_Error_(Error::StsUnsupportedFormat, ("%s has depth %s; ld takes CV_8U, CV_16U or CV_32F", argName,
                                                depthToString(depth)));
    checkImageSize(src.size(), argName);
    if (depth == CV_32F && !checkRange(src, true))
        CV_Error_(Error::StsBadArg, ("%s contains NaN or infinite values", argName));
    Mat gray;
    if (cn == 3)
        cvtColor(src, gray, COLOR_BGR2GRAY);
    else if (cn == 4)
        cvtColor(src, gray, COLOR_BGRA2GRAY);
    else
        gray = src;
    Mat out;
    gray.convertTo(out, CV_32F);
    return out;
}

} // namespace detail

namespace {

/** Value below which a fraction q of the samples fall, from a fine histogram. The histogram is
O(N) where sorting is O(N log N); its resolution (max/65536) is far below any meaningful change of
a Canny threshold. */
float percentile(const Mat& norm, double q, float maxValue)
{
    if (maxValue <= 0.f)
        return 0.f;
    const int bins = 65536;
    std::vector<int> hist(bins, 0);
    const float scale = (bins - 1) / maxValue;
    for (int y = 0; y < norm.rows; ++y)
    {
        const float* row = norm.ptr<float>(y);
        for (int x = 0; x < norm.cols; ++x)
            ++hist[cvRound(row[x] * scale)];
    }
    const double target = q * (double)norm.total();
    double cumulative = 0.0;
    for (int b = 0; b < bins; ++b)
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

enum : uchar { NOT_EDGE = 0, CANDIDATE = 1, EDGE = 2 };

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
    Mat gray = detail::toGrayFloat(image, "image");

    // The paper uses a recursive approximation of the Gaussian for speed; OpenCV's separable
    // kernel is exact to 3 sigma and fast enough, so accuracy wins here.
    Mat smooth;
    const int radius = std::max(1, (int)std::ceil(3.0 * sigma));
    GaussianBlur(gray, smooth, Size(2 * radius + 1, 2 * radius + 1), sigma, sigma, BORDER_REFLECT);

    // The masks of §2 are separable: 0.5 * [a b a]^T x [-1 0 1] with a = (2 - sqrt 2)/2,
    // b = sqrt 2 - 1; their gradient norm is invariant under 45-degree rotations.
    const float a = (float)((2.0 - std::sqrt(2.0)) / 2.0), b = (float)(std::sqrt(2.0) - 1.0);
    const Matx13f smoothing(a, b, a);
    const Matx13f difference(-0.5f, 0.f, 0.5f);
    Mat gx, gy;
    sepFilter2D(smooth, gx, CV_32F, difference, smoothing, Point(-1, -1), 0, BORDER_REFLECT);
    sepFilter2D(smooth, gy, CV_32F, smoothing, difference, Point(-1, -1), 0, BORDER_REFLECT);
    Mat norm;
    magnitude(gx, gy, norm);
    double maxNorm = 0;
    minMaxLoc(norm, nullptr, &maxNorm);

    const float high = percentile(norm, highPercentile, (float)maxNorm);
    const float low = percentile(norm, lowPercentile, (float)maxNorm);

    // Non-maximum suppression along the gradient, with the two neighbours interpolated at one
    // pixel distance (finer than the usual 4-sector quantisation). The > / >= pair keeps exactly
    // one pixel on a two-pixel plateau.
    const int w = gray.cols, h = gray.rows;
    Mat state(h, w, CV_8U, Scalar(NOT_EDGE));
    Mat offset(h, w, CV_32F, Scalar(0));
    parallel_for_(Range(1, h - 1), [&](const Range& rows) {
        for (int y = rows.start; y < rows.end; ++y)
        {
            const float* n = norm.ptr<float>(y);
            const float* dx = gx.ptr<float>(y);
            const float* dy = gy.ptr<float>(y);
            uchar* s = state.ptr<uchar>(y);
            float* o = offset.ptr<float>(y);
            for (int x = 1; x < w - 1; ++x)
            {
                const float m = n[x];
                if (m <= low || m <= 0.f)
                    continue;
                const float ux = dx[x] / m, uy = dy[x] / m;
                const float ahead = sampleBilinear(norm, x + ux, y + uy);
                const float behind = sampleBilinear(norm, x - ux, y - uy);
                if (m > ahead && m >= behind)
                {
                    s[x] = m > high ? EDGE : CANDIDATE;
                    // Vertex of the parabola through (behind, m, ahead): where the gradient
                    // norm peaks between the pixels, along the gradient.
                    const float curvature = behind - 2.f * m + ahead;
                    o[x] = curvature < 0.f ? std::min(0.5f, std::max(-0.5f, 0.5f * (behind - ahead) / curvature)) : 0.f;
                }
            }
        }
    });

    // Hysteresis: grow from the strong pixels through 8-connected candidates (an explicit stack
    // instead of the paper's recursion, which can overflow the call stack on large images).
    std::vector<Point> stack;
    for (int y = 1; y < h - 1; ++y)
    {
        const uchar* s = state.ptr<uchar>(y);
        for (int x = 1; x < w - 1; ++x)
            if (s[x] == EDGE)
                stack.emplace_back(x, y);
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

    std::vector<Point2f> pts;
    std::vector<float> angles;
    pts.reserve(w * h / 16);
    angles.reserve(w * h / 16);
    for (int y = 1; y < h - 1; ++y)
    {
        const uchar* s = state.ptr<uchar>(y);
        const float* dx = gx.ptr<float>(y);
        const float* dy = gy.ptr<float>(y);
        const float* n = norm.ptr<float>(y);
        const float* o = offset.ptr<float>(y);
        for (int x = 1; x < w - 1; ++x)
            if (s[x] == EDGE)
            {
                const float shift = subpixel ? o[x] / n[x] : 0.f;
                pts.emplace_back(x + shift * dx[x], y + shift * dy[x]);
                angles.push_back(std::atan2(dy[x], dx[x]));
            }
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
