// Synthetic scenes of straight edges seen through a division-model lens: ground truth for tests,
// benchmarks and the demo of ld_correct (test scaffolding, not part of the ld library).
//
// The scene is laid out and rasterised in the corrected (undistorted) plane, where its lines are
// straight, and the distorted image is obtained by inverse warping, D(x) = Scene(undistort(x)).
// Inverse warping needs only the model's forward map, so the geometry is exactly the model's,
// with no inversion error.
#include "synthetic_scene.hpp"
#include "synthetic_layout.hpp"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace cv {
namespace ld {

SyntheticSceneParams::SyntheticSceneParams()
    : kind(SCENE_FACADE), size(640, 480), p(1.0), center(-1.0, -1.0), k2(0.0), noiseSigma(0.0),
      jpegQuality(0), curvedDistractors(true), seed(1), color(false)
{
}

SyntheticSceneParams::SyntheticSceneParams(int kind_, Size size_, double p_, double noiseSigma_, int seed_)
    : SyntheticSceneParams()
{
    kind = kind_;
    size = size_;
    p = p_;
    noiseSigma = noiseSigma_;
    seed = seed_;
}

namespace {

// Each distorted pixel averages kSupersampling^2 samples: the periphery of a strong barrel
// lens compresses the scene up to (1+2p)(1+p) times radially, and point sampling would alias.
constexpr int kSupersampling = 3;
// Keeps the canvas, the largest buffer, well under the ~100 MB a test machine can spare.
constexpr double kCanvasBudgetBytes = 64.0 * 1024.0 * 1024.0;
// cv::remap converts coordinates to 16-bit fixed point, so the canvas must stay below SHRT_MAX.
constexpr int kMaxCanvasSide = 30000;
// Finer canvases only help where the lens magnifies (pincushion periphery); beyond this the
// gain is invisible and the cost is not.
constexpr double kMaxCanvasOversampling = 4.0;
// Canvas pixels around the corrected frame, so bilinear taps never reach the border.
constexpr int kCanvasMargin = 4;
// Output rows warped together: the per-band maps stay small at any width.
constexpr int kWarpBandRows = 16;

using namespace synthetic;

// ---------------------------------------------------------------------------------------------
// Rasterisation. Canvas pixel (u, v) has its centre at corrected point origin + (u, v) / scale.
// Coverage is the fraction of the pixel's square on the inner side of the edge, or the clamped
// signed distance 0.5 - d for oblique and curved edges: both are exactly 1/2 on the edge and
// symmetric about it, so anti-aliasing blurs edges without moving them.

struct CanvasFrame
{
    Point2d origin;
    double scale = 1.0;
    Point2d toCanvas(Point2d corrected) const { return (corrected - origin) * scale; }
};

inline double clamp01(double v) { return v < 0.0 ? 0.0 : (v > 1.0 ? 1.0 : v); }

void toneValues(const Tone& tone, int channels, double out[3])
{
    if (channels == 1)
        out[0] = tone.gray;
    else
        for (int c = 0; c < 3; ++c)
            out[c] = tone.bgr[c];
}

inline void paint(uchar* pixel, int channels, const double* value, double coverage)
{
    if (coverage >= 1.0)
        for (int c = 0; c < channels; ++c)
            pixel[c] = saturate_cast<uchar>(value[c]);
    else if (coverage > 0.0)
        for (int c = 0; c < channels; ++c)
            pixel[c] = saturate_cast<uchar>(pixel[c] + coverage * (value[c] - pixel[c]));
}

//! Overlap of the pixel [i - 1/2, i + 1/2] with [lo, hi].
inline double intervalCoverage(int i, double lo, double hi)
{
    return clamp01(std::min(i + 0.5, hi) - std::max(i - 0.5, lo));
}

void paintRectangle(Mat& canvas, Range rows, const CanvasFrame& frame, const Shape& shape)
{
    const Point2d a = frame.toCanvas(shape.box.tl()), b = frame.toCanvas(shape.box.br());
    const int v0 = std::max(rows.start, static_cast<int>(std::floor(a.y)));
    const int v1 = std::min(rows.end - 1, static_cast<int>(std::ceil(b.y)));
    const int u0 = std::max(0, static_cast<int>(std::floor(a.x)));
    const int u1 = std::min(canvas.cols - 1, static_cast<int>(std::ceil(b.x)));
    if (v0 > v1 || u0 > u1)
        return;
    const int channels = canvas.channels();
    double value[3];
    toneValues(shape.tone, channels, value);
    std::vector<double> columnCoverage(u1 - u0 + 1);
    int fullFrom = u1 + 1, fullTo = u0 - 1; // columns the rectangle covers entirely
    for (int u = u0; u <= u1; ++u)
    {
        columnCoverage[u - u0] = intervalCoverage(u, a.x, b.x);
        if (columnCoverage[u - u0] >= 1.0)
        {
            fullFrom = std::min(fullFrom, u);
            fullTo = std::max(fullTo, u);
        }
    }
    uchar solid[3];
    for (int c = 0; c < channels; ++c)
        solid[c] = saturate_cast<uchar>(value[c]);
    for (int v = v0; v <= v1; ++v)
    {
        const double rowCoverage = intervalCoverage(v, a.y, b.y);
        if (rowCoverage <= 0.0)
            continue;
        uchar* row = canvas.ptr<uchar>(v);
        if (rowCoverage < 1.0 || fullFrom > fullTo)
        {
            for (int u = u0; u <= u1; ++u)
                paint(row + u * channels, channels, value, rowCoverage * columnCoverage[u - u0]);
            continue;
        }
        // Walls span the whole canvas: their interior is a plain fill, the bulk of all painting.
        for (int u = u0; u < fullFrom; ++u)
            paint(row + u * channels, channels, value, columnCoverage[u - u0]);
        if (channels == 1)
            std::fill(row + fullFrom, row + fullTo + 1, solid[0]);
        else
            for (uchar* px = row + fullFrom * channels; px <= row + fullTo * channels; px += channels)
                std::copy(solid, solid + channels, px);
        for (int u = fullTo + 1; u <= u1; ++u)
            paint(row + u * channels, channels, value, columnCoverage[u - u0]);
    }
}

void paintPolygon(Mat& canvas, Range rows, const CanvasFrame& frame, const Shape& shape)
{
    const size_t n = shape.corners.size();
    if (n < 3)
        return;
    std::vector<Point2d> q(n);
    double signedArea = 0.0;
    for (size_t i = 0; i < n; ++i)
        q[i] = frame.toCanvas(shape.corners[i]);
    for (size_t i = 0; i < n; ++i)
        signedArea += q[i].cross(q[(i + 1) % n]);
    if (signedArea == 0.0)
        return;
    // Outward unit normals: the signed distance to the polygon is max_i (normal_i . x - offset_i).
    std::vector<Vec3d> halfPlanes;
    double minY = q[0].y, maxY = q[0].y, minX = q[0].x, maxX = q[0].x;
    for (size_t i = 0; i < n; ++i)
    {
        const Point2d e = q[(i + 1) % n] - q[i];
        const double len = std::hypot(e.x, e.y);
        if (len == 0.0)
            continue;
        Point2d normal = signedArea > 0 ? Point2d(e.y, -e.x) : Point2d(-e.y, e.x);
        normal *= 1.0 / len;
        halfPlanes.emplace_back(normal.x, normal.y, normal.dot(q[i]));
        minX = std::min(minX, q[i].x);
        maxX = std::max(maxX, q[i].x);
        minY = std::min(minY, q[i].y);
        maxY = std::max(maxY, q[i].y);
    }
    const int v0 = std::max(rows.start, static_cast<int>(std::floor(minY - 1.0)));
    const int v1 = std::min(rows.end - 1, static_cast<int>(std::ceil(maxY + 1.0)));
    const int channels = canvas.channels();
    double value[3];
    toneValues(shape.tone, channels, value);
    for (int v = v0; v <= v1; ++v)
    {
        // Span of the row where the coverage can be positive (signed distance < 1/2).
        double lo = minX - 1.0, hi = maxX + 1.0;
        for (const Vec3d& h : halfPlanes)
        {
            const double bound = 0.5 + h[2] - h[1] * v;
            if (h[0] > 1e-12)
                hi = std::min(hi, bound / h[0]);
            else if (h[0] < -1e-12)
                lo = std::max(lo, bound / h[0]);
            else if (bound < 0.0)
                hi = lo - 1.0;
        }
        const int u0 = std::max(0, static_cast<int>(std::floor(lo)));
        const int u1 = std::min(canvas.cols - 1, static_cast<int>(std::ceil(hi)));
        uchar* row = canvas.ptr<uchar>(v);
        for (int u = u0; u <= u1; ++u)
        {
            double distance = -std::numeric_limits<double>::infinity();
            for (const Vec3d& h : halfPlanes)
                distance = std::max(distance, h[0] * u + h[1] * v - h[2]);
            paint(row + u * channels, channels, value, clamp01(0.5 - distance));
        }
    }
}

void paintEllipse(Mat& canvas, Range rows, const CanvasFrame& frame, const Shape& shape)
{
    const Point2d m = frame.toCanvas(shape.center);
    const double A = shape.semiA * frame.scale, B = shape.semiB * frame.scale;
    const double halfWidth = shape.halfWidth * frame.scale;
    if (!(A > 0.0) || !(B > 0.0))
        return;
    const double cosT = std::cos(shape.angle), sinT = std::sin(shape.angle);
    const bool isArc = shape.arcSpan < 2 * kPi;
    const double e0 = shape.arcStart, e1 = shape.arcStart + shape.arcSpan;
    const Point2d end0(A * std::cos(e0), B * std::sin(e0)), end1(A * std::cos(e1), B * std::sin(e1));
    const double reach = std::max(A, B) + std::max(0.0, halfWidth) + 1.0;
    const int v0 = std::max(rows.start, static_cast<int>(std::floor(m.y - reach)));
    const int v1 = std::min(rows.end - 1, static_cast<int>(std::ceil(m.y + reach)));
    const int u0 = std::max(0, static_cast<int>(std::floor(m.x - reach)));
    const int u1 = std::min(canvas.cols - 1, static_cast<int>(std::ceil(m.x + reach)));
    const int channels = canvas.channels();
    double value[3];
    toneValues(shape.tone, channels, value);
    for (int v = v0; v <= v1; ++v)
    {
        uchar* row = canvas.ptr<uchar>(v);
        for (int u = u0; u <= u1; ++u)
        {
            const double px = u - m.x, py = v - m.y;
            const double x = cosT * px + sinT * py, y = -sinT * px + cosT * py;
            const double xa = x / A, yb = y / B;
            const double level = std::sqrt(xa * xa + yb * yb);
            // First-order distance to the curve, (F - 1) / |grad F| with F the level above;
            // exact enough for distractors, whose shape matters only in not being straight.
            const double gradX = xa / A, gradY = yb / B;
            const double gradNorm = std::sqrt(gradX * gradX + gradY * gradY);
            double distance = level > 1e-9 ? (level - 1.0) * level / gradNorm : -std::min(A, B);
            if (halfWidth > 0.0)
                distance = std::abs(distance) - halfWidth;
            if (distance >= 0.5)
                continue;
            if (isArc)
            {
                double t = std::atan2(yb, xa) - e0;
                t -= 2 * kPi * std::floor(t / (2 * kPi));
                if (t > shape.arcSpan)
                {
                    const double capDistance = std::min(std::hypot(x - end0.x, y - end0.y), std::hypot(x - end1.x, y - end1.y));
                    distance = capDistance - std::max(0.0, halfWidth);
                }
            }
            paint(row + u * channels, channels, value, clamp01(0.5 - distance));
        }
    }
}

void paintBackground(Mat& canvas, Range rows, const CanvasFrame& frame, const Scene& scene)
{
    const int channels = canvas.channels();
    if (!scene.hasCheckerboard)
    {
        double value[3];
        toneValues(scene.background, channels, value);
        Scalar fill;
        for (int c = 0; c < channels; ++c)
            fill[c] = value[c];
        canvas.rowRange(rows).setTo(fill);
        return;
    }
    const Checkerboard& board = scene.checkerboard;
    double dark[3], light[3];
    toneValues(board.dark, channels, dark);
    toneValues(board.light, channels, light);
    // Signed coverage of one family of parallel edges, in [-1, 1]: the cell parity, softened
    // within half a canvas pixel of the nearest edge. t is the coordinate in cell units.
    const double edgeSoftness = 2.0 * board.side * frame.scale;
    auto smoothSign = [edgeSoftness](double t) {
        // floor() is a libm call on baseline x86-64, and this runs for every canvas pixel; cell
        // coordinates stay far inside int range (the canvas is under 30000 px, cells over 1 px).
        int cell = static_cast<int>(t);
        cell -= (t < cell) ? 1 : 0;
        const double fraction = t - cell;
        const double sign = (cell & 1) ? -1.0 : 1.0;
        return sign * std::min(1.0, edgeSoftness * std::min(fraction, 1.0 - fraction));
    };
    // Cell coordinates are affine in the canvas column: start and step per row.
    const double stepA = board.cosAngle / (frame.scale * board.side);
    const double stepB = -board.sinAngle / (frame.scale * board.side);
    const double x0 = frame.origin.x - board.anchor.x;
    // Only pixels within half a canvas pixel of an edge need the formula; elsewhere each run
    // between edges is a plain fill, which keeps the board as cheap as the other scenes.
    const double softHalfWidth = 0.5 / (board.side * frame.scale); // in cell units
    const int lastColumn = canvas.cols - 1;
    std::vector<std::pair<double, double>> soft; // column intervals where some edge is near
    auto addSoftIntervals = [&](double start, double step) {
        if (std::abs(step) < 1e-12)
        {
            const double fraction = start - std::floor(start);
            if (std::min(fraction, 1.0 - fraction) < softHalfWidth + 1e-9)
                soft.emplace_back(0.0, lastColumn);
            return;
        }
        const double t0 = start, t1 = start + step * lastColumn;
        const double lo = std::min(t0, t1) - softHalfWidth, hi = std::max(t0, t1) + softHalfWidth;
        for (double k = std::ceil(lo); k <= hi; k += 1.0)
        {
            const double ua = (k - softHalfWidth - start) / step, ub = (k + softHalfWidth - start) / step;
            // Half a pixel of slack each side absorbs rounding at the interval ends.
            soft.emplace_back(std::min(ua, ub) - 0.5, std::max(ua, ub) + 0.5);
        }
    };
    auto paintPixel = [&](uchar* pixel, double lightness) {
        for (int c = 0; c < channels; ++c)
            pixel[c] = saturate_cast<uchar>(dark[c] + lightness * (light[c] - dark[c]));
    };
    for (int v = rows.start; v < rows.end; ++v)
    {
        uchar* row = canvas.ptr<uchar>(v);
        const double y = frame.origin.y + v / frame.scale - board.anchor.y;
        const double startA = (board.cosAngle * x0 + board.sinAngle * y) / board.side + board.phaseA;
        const double startB = (-board.sinAngle * x0 + board.cosAngle * y) / board.side + board.phaseB;
        auto lightnessAt = [&](int u) {
            return 0.5 + 0.5 * smoothSign(startA + stepA * u) * smoothSign(startB + stepB * u);
        };
        soft.clear();
        addSoftIntervals(startA, stepA);
        addSoftIntervals(startB, stepB);
        std::sort(soft.begin(), soft.end());
        int u = 0;
        size_t next = 0;
        while (u <= lastColumn)
        {
            // Skip intervals already behind u, then fill up to the next one.
            while (next < soft.size() && soft[next].second < u)
                ++next;
            const int runEnd = next < soft.size()
                                   ? std::min(lastColumn + 1, static_cast<int>(std::ceil(soft[next].first)))
                                   : lastColumn + 1;
            if (runEnd > u)
            {
                const double lightness = lightnessAt(u);
                for (int w = u; w < runEnd; ++w)
                    paintPixel(row + w * channels, lightness);
                u = runEnd;
                continue;
            }
            // Inside one or more overlapping soft intervals: evaluate every pixel.
            double softEnd = soft[next].second;
            while (next + 1 < soft.size() && soft[next + 1].first <= softEnd + 1.0)
                softEnd = std::max(softEnd, soft[++next].second);
            const int last = std::min(lastColumn, static_cast<int>(std::floor(softEnd)));
            for (; u <= last; ++u)
                paintPixel(row + u * channels, lightnessAt(u));
            ++next;
            u = std::max(u, last + 1);
        }
    }
}

void paintScene(Mat& canvas, const CanvasFrame& frame, const Scene& scene)
{
    // Bands of rows are independent (each paints every shape, clipped to itself), so the result
    // does not depend on the number of threads.
    const int bandRows = 32;
    const int bands = (canvas.rows + bandRows - 1) / bandRows;
    parallel_for_(Range(0, bands), [&](const Range& range) {
        for (int band = range.start; band < range.end; ++band)
        {
            const Range rows(band * bandRows, std::min(canvas.rows, (band + 1) * bandRows));
            paintBackground(canvas, rows, frame, scene);
            for (const Shape& shape : scene.shapes)
            {
                switch (shape.kind)
                {
                case Shape::RECTANGLE: paintRectangle(canvas, rows, frame, shape); break;
                case Shape::POLYGON: paintPolygon(canvas, rows, frame, shape); break;
                case Shape::ELLIPSE: paintEllipse(canvas, rows, frame, shape); break;
                }
            }
        }
    });
}

// ---------------------------------------------------------------------------------------------
// The lens.

//! Bounding box, in the corrected plane, of the image of the distorted frame including the
//! outer halves of the border pixels. The model is a radial homeomorphism on the disk that holds
//! the frame, so the frame's border maps onto the border of its image: sampling it is enough.
Rect2d correctedFrameBox(const DivisionModel& model, Size size)
{
    double minX = std::numeric_limits<double>::infinity(), minY = minX;
    double maxX = -minX, maxY = -minX;
    auto include = [&](double x, double y) {
        const Point2d c = model.undistortPoint(Point2d(x, y));
        minX = std::min(minX, c.x);
        maxX = std::max(maxX, c.x);
        minY = std::min(minY, c.y);
        maxY = std::max(maxY, c.y);
    };
    const double x0 = -0.5, x1 = size.width - 0.5, y0 = -0.5, y1 = size.height - 0.5;
    const int stepsX = 2 * size.width, stepsY = 2 * size.height;
    for (int i = 0; i <= stepsX; ++i)
    {
        const double x = x0 + (x1 - x0) * i / stepsX;
        include(x, y0);
        include(x, y1);
    }
    for (int i = 0; i <= stepsY; ++i)
    {
        const double y = y0 + (y1 - y0) * i / stepsY;
        include(x0, y);
        include(x1, y);
    }
    return Rect2d(minX, minY, maxX - minX, maxY - minY);
}

//! Largest magnification from the corrected plane to the image over the frame, radially or
//! tangentially: where it exceeds 1 (pincushion periphery) a canvas at the corrected resolution
//! would look blurred in the image.
double maxMagnification(const DivisionModel& model, double rMax)
{
    const int samples = 256;
    double smallestShrink = 1.0;
    for (int i = 1; i <= samples; ++i)
    {
        const double r = rMax * i / samples;
        const double h = std::max(1e-3, 1e-4 * rMax);
        const double radial = (model.undistortRadius(r + h) - model.undistortRadius(r - h)) / (2.0 * h);
        const double tangential = model.undistortRadius(r) / r;
        smallestShrink = std::min(smallestShrink, std::min(radial, tangential));
    }
    return smallestShrink > 0.0 ? 1.0 / smallestShrink : std::numeric_limits<double>::infinity();
}

//! The division model's forward map, DivisionModel::undistortPoint written out for a whole
//! row: the out-of-line call costs several times the arithmetic over millions of samples.
struct RowUndistorter
{
    double k1, k2, cx, cy;
    explicit RowUndistorter(const DivisionModel& model)
        : k1(model.k1), k2(model.k2), cx(model.center.x), cy(model.center.y) {}
    Point2d operator()(double x, double y) const
    {
        const double dx = x - cx, dy = y - cy;
        const double r2 = dx * dx + dy * dy;
        const double g = 1.0 / (1.0 + k1 * r2 + k2 * r2 * r2);
        return Point2d(cx + dx * g, cy + dy * g);
    }
    //! Whether this copy still agrees with the model at points spread over the frame; if
    //! DivisionModel ever changes its formula, the renderer falls back to calling it.
    bool matches(const DivisionModel& model, Size size) const
    {
        for (int j = 0; j <= 4; ++j)
            for (int i = 0; i <= 4; ++i)
            {
                const Point2d x(-0.5 + size.width * i / 4.0, -0.5 + size.height * j / 4.0);
                const Point2d expected = model.undistortPoint(x), got = (*this)(x.x, x.y);
                const double tolerance = 1e-9 * (1.0 + std::abs(expected.x) + std::abs(expected.y));
                if (!(std::abs(expected.x - got.x) <= tolerance && std::abs(expected.y - got.y) <= tolerance))
                    return false;
            }
        return true;
    }
};

void warpThroughLens(const Mat& canvas, const CanvasFrame& frame, const DivisionModel& model, Mat& image)
{
    const int F = kSupersampling;
    const RowUndistorter rowUndistort(model);
    const bool inlineModel = rowUndistort.matches(model, image.size());
    const int bands = (image.rows + kWarpBandRows - 1) / kWarpBandRows;
    parallel_for_(Range(0, bands), [&](const Range& range) {
        Mat mapX, mapY, fine;
        for (int band = range.start; band < range.end; ++band)
        {
            const int y0 = band * kWarpBandRows, y1 = std::min(image.rows, y0 + kWarpBandRows);
            mapX.create((y1 - y0) * F, image.cols * F, CV_32F);
            mapY.create(mapX.size(), CV_32F);
            for (int j = 0; j < mapX.rows; ++j)
            {
                // Sample (i, j) of the band sits at the centre of its 1/F x 1/F cell of the pixel.
                const double y = y0 + (j + 0.5) / F - 0.5;
                float* mx = mapX.ptr<float>(j);
                float* my = mapY.ptr<float>(j);
                if (inlineModel)
                {
                    // Plain scalars so that the compiler vectorises the loop.
                    const double k1 = rowUndistort.k1, k2 = rowUndistort.k2;
                    const double dy = y - rowUndistort.cy, dy2 = dy * dy;
                    const double ox = (rowUndistort.cx - frame.origin.x) * frame.scale;
                    const double oy = (rowUndistort.cy - frame.origin.y) * frame.scale;
                    const double sdy = dy * frame.scale;
                    const double x0 = 0.5 / F - 0.5 - rowUndistort.cx, dxStep = 1.0 / F;
                    for (int i = 0; i < mapX.cols; ++i)
                    {
                        const double dx = x0 + i * dxStep;
                        const double r2 = dx * dx + dy2;
                        const double g = 1.0 / (1.0 + k1 * r2 + k2 * r2 * r2);
                        mx[i] = static_cast<float>(ox + dx * g * frame.scale);
                        my[i] = static_cast<float>(oy + sdy * g);
                    }
                }
                else
                    for (int i = 0; i < mapX.cols; ++i)
                    {
                        const Point2d corrected = model.undistortPoint(Point2d((i + 0.5) / F - 0.5, y));
                        mx[i] = static_cast<float>((corrected.x - frame.origin.x) * frame.scale);
                        my[i] = static_cast<float>((corrected.y - frame.origin.y) * frame.scale);
                    }
            }
            remap(canvas, fine, mapX, mapY, INTER_LINEAR, BORDER_REPLICATE);
            Mat rowsOut = image.rowRange(y0, y1);
            // An integer factor makes INTER_AREA the exact mean of each F x F block.
            resize(fine, rowsOut, rowsOut.size(), 0.0, 0.0, INTER_AREA);
        }
    });
}

void addNoise(Mat& image, double sigma, int seed)
{
    // Row by row from one stream: deterministic, and no image-sized float buffer.
    RNG rng = keyedRng(seed, STREAM_NOISE);
    Mat noise(1, image.cols * image.channels(), CV_32F);
    for (int v = 0; v < image.rows; ++v)
    {
        rng.fill(noise, RNG::NORMAL, 0.0, sigma);
        uchar* row = image.ptr<uchar>(v);
        const float* n = noise.ptr<float>();
        for (int i = 0; i < noise.cols; ++i)
            row[i] = saturate_cast<uchar>(row[i] + n[i]);
    }
}

void jpegRoundTrip(Mat& image, int quality)
{
    std::vector<uchar> encoded;
    if (!imencode(".jpg", image, encoded, { IMWRITE_JPEG_QUALITY, quality }))
        CV_Error(Error::StsError, "renderDistortedScene: JPEG encoding failed (OpenCV built without JPEG?)");
    Mat decoded = imdecode(encoded, image.channels() == 1 ? IMREAD_GRAYSCALE : IMREAD_COLOR);
    if (decoded.empty() || decoded.size() != image.size() || decoded.type() != image.type())
        CV_Error(Error::StsError, "renderDistortedScene: JPEG decoding failed");
    image = decoded;
}

void validate(const SyntheticSceneParams& params)
{
    if (params.kind != SCENE_FACADE && params.kind != SCENE_CHECKERBOARD && params.kind != SCENE_SEGMENTS)
        CV_Error_(Error::StsBadArg, ("SyntheticSceneParams::kind must be SCENE_FACADE (0), SCENE_CHECKERBOARD (1) "
                                     "or SCENE_SEGMENTS (2), got %d", params.kind));
    if (params.size.width < 8 || params.size.height < 8 || params.size.width > 8000 || params.size.height > 8000)
        CV_Error_(Error::StsBadSize, ("SyntheticSceneParams::size must be from 8x8 to 8000x8000, got %dx%d",
                                      params.size.width, params.size.height));
    if (!std::isfinite(params.p))
        CV_Error_(Error::StsBadArg, ("SyntheticSceneParams::p must be finite, got %g", params.p));
    if (params.p <= -0.5)
        CV_Error_(Error::StsOutOfRange, ("SyntheticSceneParams::p must be > -0.5 (Equation 8: otherwise the model "
                                         "is not one-to-one), got %g", params.p));
    if (!std::isfinite(params.center.x) || !std::isfinite(params.center.y))
        CV_Error_(Error::StsBadArg, ("SyntheticSceneParams::center must be finite, got (%g, %g)",
                                     params.center.x, params.center.y));
    if (!std::isfinite(params.k2))
        CV_Error_(Error::StsBadArg, ("SyntheticSceneParams::k2 must be finite, got %g", params.k2));
    if (!std::isfinite(params.noiseSigma))
        CV_Error_(Error::StsBadArg, ("SyntheticSceneParams::noiseSigma must be finite, got %g", params.noiseSigma));
    if (params.noiseSigma < 0.0)
        CV_Error_(Error::StsOutOfRange, ("SyntheticSceneParams::noiseSigma must be >= 0, got %g", params.noiseSigma));
    if (params.jpegQuality < 0 || params.jpegQuality > 100)
        CV_Error_(Error::StsOutOfRange, ("SyntheticSceneParams::jpegQuality must be in [0, 100] (0: no JPEG), got %d",
                                         params.jpegQuality));
}

} // namespace

Mat renderDistortedScene(const SyntheticSceneParams& params, DivisionModel& model)
{
    validate(params);
    const Size size = params.size;
    const Point2d centre = (params.center.x == -1.0 && params.center.y == -1.0) ? imageCenter(size) : params.center;
    const double rMax = maxRadius(size, centre);
    DivisionModel lens = DivisionModel::fromPWithCenter(params.p, centre, rMax);
    lens.k2 = params.k2;
    if (!lens.isOneToOne(rMax))
        CV_Error_(Error::StsOutOfRange, ("renderDistortedScene: p = %g with k2 = %g is not one-to-one on the image "
                                         "(r_max = %g); reduce |k2|", params.p, params.k2, rMax));

    const int channels = params.color ? 3 : 1;
    const Rect2d frameBox = correctedFrameBox(lens, size);

    // Canvas resolution: one pixel per corrected pixel, finer where the lens magnifies, coarser
    // when the budget or remap's coordinate range demands it.
    double scale = std::min(kMaxCanvasOversampling, std::max(1.0, maxMagnification(lens, rMax + 1.0)));
    scale = std::min(scale, std::sqrt(kCanvasBudgetBytes / (channels * (frameBox.width + 2.0 * kCanvasMargin + 1.0) *
                                                            (frameBox.height + 2.0 * kCanvasMargin + 1.0))));
    scale = std::min(scale, (kMaxCanvasSide - 2.0 * kCanvasMargin - 2.0) / std::max(frameBox.width, frameBox.height));
    CanvasFrame frame;
    frame.scale = scale;
    frame.origin = frameBox.tl() - Point2d(kCanvasMargin, kCanvasMargin) * (1.0 / scale);
    const Size canvasSize(static_cast<int>(std::ceil(frameBox.width * scale)) + 2 * kCanvasMargin + 1,
                          static_cast<int>(std::ceil(frameBox.height * scale)) + 2 * kCanvasMargin + 1);

    Layout layout;
    layout.unit = std::min(size.width, size.height);
    layout.anchor = imageCenter(size);
    const double reach = (kCanvasMargin + 1.0) / scale;
    layout.extent = Rect2d(frameBox.x - reach, frameBox.y - reach, frameBox.width + 2 * reach, frameBox.height + 2 * reach);

    Scene scene;
    switch (params.kind)
    {
    case SCENE_FACADE: addFacades(scene, layout, params.seed, params.curvedDistractors); break;
    case SCENE_CHECKERBOARD: addCheckerboard(scene, layout, params.seed, params.curvedDistractors); break;
    case SCENE_SEGMENTS: addSegments(scene, layout, size, lens, params.seed, params.curvedDistractors); break;
    }

    Mat image(size, CV_8UC(channels));
    {
        Mat canvas(canvasSize, CV_8UC(channels));
        paintScene(canvas, frame, scene);
        warpThroughLens(canvas, frame, lens, image);
    }
    if (params.noiseSigma > 0.0)
        addNoise(image, params.noiseSigma, params.seed);
    if (params.jpegQuality > 0)
        jpegRoundTrip(image, params.jpegQuality);
    model = lens;
    return image;
}

} // namespace ld
} // namespace cv
