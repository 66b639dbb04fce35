// Synthetic scenes of straight edges seen through a division-model lens: ground truth for tests,
// benchmarks and the demo of ld_correct.
//
// The scene is laid out and rasterised in the corrected (undistorted) plane, where its lines are
// straight, and the distorted image is obtained by inverse warping, D(x) = Scene(undistort(x)).
// Inverse warping needs only the model's forward map, so the geometry is exactly the model's,
// with no inversion error.
#include "opencv2/ld/division_model.hpp"
#include "opencv2/ld/synthetic.hpp"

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
constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// Randomness. Facade cells draw from generators keyed by (seed, what, indices) rather than from
// one stream, so a building or a window is the same whatever part of the scene a lens reveals:
// renders with different p show one scene.

enum RandomStream : std::uint64_t
{
    STREAM_FACADE_ORIGIN = 1,
    STREAM_BUILDING,
    STREAM_FLOOR,
    STREAM_WINDOW,
    STREAM_CHECKERBOARD,
    STREAM_CHECKER_RINGS,
    STREAM_SEGMENTS,
    STREAM_SEGMENT_DISTRACTORS,
    STREAM_NOISE
};

std::uint64_t mixBits(std::uint64_t z)
{
    // splitmix64's finaliser: neighbouring keys give unrelated states.
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

RNG keyedRng(int seed, RandomStream stream, std::int64_t a = 0, std::int64_t b = 0, std::int64_t c = 0)
{
    std::uint64_t h = mixBits(static_cast<std::uint64_t>(static_cast<std::uint32_t>(seed)) ^ mixBits(stream));
    h = mixBits(h ^ static_cast<std::uint64_t>(a));
    h = mixBits(h ^ static_cast<std::uint64_t>(b));
    h = mixBits(h ^ static_cast<std::uint64_t>(c));
    return RNG(h != 0 ? h : 1); // RNG(0) would silently pick a fixed state
}

// ---------------------------------------------------------------------------------------------
// Scene description, in corrected-plane pixel coordinates.

//! A grey level and a colour of about the same luminance, so gray and colour renders agree.
struct Tone
{
    double gray;
    double bgr[3];
};

Tone makeTone(RNG& rng, double gray)
{
    gray = std::min(250.0, std::max(5.0, gray));
    double tint[3];
    for (double& t : tint)
        t = rng.uniform(-28.0, 28.0);
    const double luminanceShift = 0.114 * tint[0] + 0.587 * tint[1] + 0.299 * tint[2];
    Tone tone;
    tone.gray = gray;
    for (int c = 0; c < 3; ++c)
        tone.bgr[c] = std::min(255.0, std::max(0.0, gray + tint[c] - luminanceShift));
    return tone;
}

struct Shape
{
    enum Kind { RECTANGLE, POLYGON, ELLIPSE };
    Kind kind = RECTANGLE;
    Tone tone{};
    Rect2d box;                   // RECTANGLE: axis-aligned, so its coverage is exact
    std::vector<Point2d> corners; // POLYGON: convex, either orientation
    // ELLIPSE: filled when halfWidth <= 0, else a ring of that half width; an arc when
    // arcSpan < 2 pi, from parametric angle arcStart, with round caps.
    Point2d center;
    double semiA = 0, semiB = 0, angle = 0, halfWidth = 0, arcStart = 0, arcSpan = 2 * kPi;
};

struct Checkerboard
{
    Point2d anchor;
    double side = 1, cosAngle = 1, sinAngle = 0, phaseA = 0, phaseB = 0;
    Tone dark{}, light{};
};

struct Scene
{
    Tone background{};
    bool hasCheckerboard = false;
    Checkerboard checkerboard;
    std::vector<Shape> shapes; // painted in order over the background
};

Shape rectangleShape(double x0, double y0, double x1, double y1, const Tone& tone)
{
    Shape s;
    s.kind = Shape::RECTANGLE;
    s.box = Rect2d(x0, y0, x1 - x0, y1 - y0);
    s.tone = tone;
    return s;
}

Shape ellipseShape(Point2d center, double a, double b, double angle, double halfWidth, const Tone& tone,
                   double arcStart = 0.0, double arcSpan = 2 * kPi)
{
    Shape s;
    s.kind = Shape::ELLIPSE;
    s.center = center;
    s.semiA = a;
    s.semiB = b;
    s.angle = angle;
    s.halfWidth = halfWidth;
    s.arcStart = arcStart;
    s.arcSpan = arcSpan;
    s.tone = tone;
    return s;
}

//! A grey level at least minContrast away from `from`, on whichever side leaves room.
double contrasting(RNG& rng, double from, double minContrast, double maxContrast, bool preferDarker)
{
    const double delta = rng.uniform(minContrast, maxContrast);
    const bool darkerFits = from - minContrast >= 10.0;
    const bool lighterFits = from + minContrast <= 245.0;
    const bool darker = (preferDarker && darkerFits) || !lighterFits;
    return darker ? std::max(10.0, from - delta) : std::min(245.0, from + delta);
}

//! Where the layout lives: the corrected frame, the scene's unit length and its anchor.
struct Layout
{
    Rect2d extent;     // corrected-plane box to cover, the frame's image plus a margin
    double unit;       // min(w, h): scene sizes are fractions of it
    Point2d anchor;    // image centre, independent of the lens
};

void addFacades(Scene& scene, const Layout& layout, int seed, bool curved)
{
    const double U = layout.unit;
    const double left = layout.extent.x, right = layout.extent.x + layout.extent.width;
    const double top = layout.extent.y, bottom = layout.extent.y + layout.extent.height;
    RNG originRng = keyedRng(seed, STREAM_FACADE_ORIGIN);
    scene.background = makeTone(originRng, 128.0);

    // Buildings are indexed from the one at the anchor outwards; each one's width is the first
    // draw of its own generator, so its edges are known without generating its neighbours' content.
    auto buildingWidth = [&](std::int64_t i) {
        RNG rng = keyedRng(seed, STREAM_BUILDING, i);
        return U * rng.uniform(0.7, 1.6);
    };
    const double start0 = layout.anchor.x - buildingWidth(0) * originRng.uniform(0.2, 0.8);
    std::vector<std::pair<std::int64_t, double>> buildingLefts; // (index, left edge)
    {
        double x = start0;
        for (std::int64_t i = 0; x < right; ++i)
        {
            buildingLefts.emplace_back(i, x);
            x += buildingWidth(i);
        }
        x = start0;
        for (std::int64_t i = -1; x > left; --i)
        {
            x -= buildingWidth(i);
            buildingLefts.emplace_back(i, x);
        }
    }

    for (const auto& entry : buildingLefts)
    {
        const std::int64_t bi = entry.first;
        RNG rng = keyedRng(seed, STREAM_BUILDING, bi);
        const double width = U * rng.uniform(0.7, 1.6); // same first draw as buildingWidth
        const double xl = entry.second, xr = xl + width;
        const double wallGray = rng.uniform(95.0, 165.0);
        const bool darkGlass = rng.uniform(0.0, 1.0) < 0.7;
        const double glassGray = contrasting(rng, wallGray, 70.0, 105.0, darkGlass);
        const double floorHeight = U * rng.uniform(0.11, 0.17);
        const double columnSpacing = U * rng.uniform(0.09, 0.16);
        const double windowWidth = columnSpacing * rng.uniform(0.45, 0.65);
        const double windowHeight = floorHeight * rng.uniform(0.45, 0.65);
        const double floorPhase = rng.uniform(0.0, 1.0);
        const bool hasSlabs = rng.uniform(0.0, 1.0) < 0.6;
        const double slabHeight = U * rng.uniform(0.018, 0.03);
        const double slabGray = contrasting(rng, wallGray, 50.0, 75.0, rng.uniform(0.0, 1.0) < 0.5);
        const bool hasFrames = rng.uniform(0.0, 1.0) < 0.35;
        const double frameWidth = U * rng.uniform(0.008, 0.014);
        const double frameGray = contrasting(rng, wallGray, 45.0, 70.0, !darkGlass);
        const bool hasPilasters = rng.uniform(0.0, 1.0) < 0.4;
        const double pilasterWidth = U * rng.uniform(0.02, 0.035);
        const Tone wall = makeTone(rng, wallGray);
        const Tone slab = makeTone(rng, slabGray);
        const Tone frame = makeTone(rng, frameGray);

        scene.shapes.push_back(rectangleShape(xl, top, xr, bottom, wall));
        if (hasPilasters)
        {
            scene.shapes.push_back(rectangleShape(xl, top, xl + pilasterWidth, bottom, slab));
            scene.shapes.push_back(rectangleShape(xr - pilasterWidth, top, xr, bottom, slab));
        }

        const double usable = width - 2.0 * (hasPilasters ? pilasterWidth : 0.0) - 0.5 * columnSpacing;
        const int columns = std::max(1, static_cast<int>(usable / columnSpacing));
        const double firstColumnX = xl + 0.5 * (width - columns * columnSpacing) + 0.5 * columnSpacing;
        const std::int64_t firstFloor =
            static_cast<std::int64_t>(std::floor((top - layout.anchor.y) / floorHeight - floorPhase)) - 1;
        const std::int64_t lastFloor =
            static_cast<std::int64_t>(std::ceil((bottom - layout.anchor.y) / floorHeight - floorPhase)) + 1;

        for (std::int64_t fj = firstFloor; fj <= lastFloor; ++fj)
        {
            const double floorY = layout.anchor.y + (static_cast<double>(fj) + floorPhase) * floorHeight;
            if (hasSlabs)
                scene.shapes.push_back(rectangleShape(xl, floorY - 0.5 * slabHeight, xr, floorY + 0.5 * slabHeight, slab));

            RNG floorRng = keyedRng(seed, STREAM_FLOOR, bi, fj);
            const bool hasBlock = floorRng.uniform(0.0, 1.0) < 0.08 && columns >= 3;
            const int blockColumns = 2 + static_cast<int>(floorRng.uniform(0.0, 1.0) * (std::min(columns, 5) - 1));
            const int blockStart = static_cast<int>(floorRng.uniform(0.0, 1.0) * (columns - blockColumns + 1));
            const Tone blockTone = makeTone(floorRng, contrasting(floorRng, wallGray, 65.0, 100.0, darkGlass));
            const double windowTop = floorY + 0.5 * (floorHeight - windowHeight);
            if (hasBlock)
            {
                const double bx0 = firstColumnX + (blockStart - 0.5) * columnSpacing + 0.5 * (columnSpacing - windowWidth);
                const double bx1 = firstColumnX + (blockStart + blockColumns - 0.5) * columnSpacing -
                                   0.5 * (columnSpacing - windowWidth);
                scene.shapes.push_back(rectangleShape(bx0, floorY + 0.12 * floorHeight, bx1,
                                                      floorY + 0.88 * floorHeight, blockTone));
            }

            for (int k = 0; k < columns; ++k)
            {
                // Every draw is made whatever the branches, so switching the distractors off
                // leaves the rest of the facade as it was.
                RNG windowRng = keyedRng(seed, STREAM_WINDOW, bi, fj, k);
                const bool missing = windowRng.uniform(0.0, 1.0) < 0.06;
                const bool round = windowRng.uniform(0.0, 1.0) < 0.03;
                const bool arched = windowRng.uniform(0.0, 1.0) < 0.03;
                const double archRatio = windowRng.uniform(0.5, 1.0);
                const Tone pane = makeTone(windowRng, glassGray + windowRng.uniform(-12.0, 12.0));
                if (missing || (hasBlock && k >= blockStart && k < blockStart + blockColumns))
                    continue;
                const double cx = firstColumnX + k * columnSpacing;
                const double x0 = cx - 0.5 * windowWidth, x1 = cx + 0.5 * windowWidth;
                const double y0 = windowTop, y1 = windowTop + windowHeight;
                if (curved && round)
                {
                    const double radius = 0.5 * std::min(windowWidth, windowHeight);
                    const Point2d centre(cx, 0.5 * (y0 + y1));
                    scene.shapes.push_back(ellipseShape(centre, radius, radius, 0.0, 0.0, pane));
                    scene.shapes.push_back(ellipseShape(centre, radius, radius, 0.0, 0.5 * frameWidth, frame));
                    continue;
                }
                if (hasFrames)
                    scene.shapes.push_back(rectangleShape(x0 - frameWidth, y0 - frameWidth, x1 + frameWidth,
                                                          y1 + frameWidth, frame));
                scene.shapes.push_back(rectangleShape(x0, y0, x1, y1, pane));
                if (curved && arched)
                {
                    // Upper half of an ellipse standing on the window: parametric angles pi..2 pi
                    // have negative y, i.e. above, in image coordinates.
                    const double a = 0.5 * windowWidth + frameWidth;
                    scene.shapes.push_back(ellipseShape(Point2d(cx, y0 - frameWidth), a, a * archRatio, 0.0,
                                                        std::max(0.5 * frameWidth, 0.004 * U), frame, kPi, kPi));
                }
            }
        }
    }
}

void addCheckerboard(Scene& scene, const Layout& layout, int seed, bool curved)
{
    const double U = layout.unit;
    RNG rng = keyedRng(seed, STREAM_CHECKERBOARD);
    Checkerboard& board = scene.checkerboard;
    board.anchor = layout.anchor;
    board.side = U * rng.uniform(0.085, 0.12);
    // A small tilt keeps every edge off the pixel grid and away from the axes through the centre.
    const double angle = rng.uniform(-10.0, 10.0) * kPi / 180.0;
    board.cosAngle = std::cos(angle);
    board.sinAngle = std::sin(angle);
    board.phaseA = rng.uniform(0.0, 1.0);
    board.phaseB = rng.uniform(0.0, 1.0);
    board.dark = makeTone(rng, rng.uniform(30.0, 60.0));
    board.light = makeTone(rng, rng.uniform(190.0, 225.0));
    scene.hasCheckerboard = true;
    scene.background = board.dark;

    if (!curved)
        return;
    RNG ringRng = keyedRng(seed, STREAM_CHECKER_RINGS);
    for (int i = 0; i < 5; ++i)
    {
        // Placed around the anchor in unit lengths, so the rings do not move with the lens.
        const Point2d centre(layout.anchor.x + U * ringRng.uniform(-0.6, 0.6),
                             layout.anchor.y + U * ringRng.uniform(-0.4, 0.4));
        const double a = U * ringRng.uniform(0.04, 0.12);
        const double b = a * ringRng.uniform(0.6, 1.0);
        const double tilt = ringRng.uniform(0.0, kPi);
        const double halfWidth = U * ringRng.uniform(0.004, 0.007);
        const Tone tone = makeTone(ringRng, ringRng.uniform(115.0, 140.0));
        scene.shapes.push_back(ellipseShape(centre, a, b, tilt, halfWidth, tone));
    }
}

//! Local linear map of the lens at a distorted point: J = d undistort / dx.
Matx22d undistortJacobian(const DivisionModel& model, Point2d x)
{
    const double h = 0.5;
    const Point2d dx = (model.undistortPoint(x + Point2d(h, 0)) - model.undistortPoint(x - Point2d(h, 0))) * (0.5 / h);
    const Point2d dy = (model.undistortPoint(x + Point2d(0, h)) - model.undistortPoint(x - Point2d(0, h))) * (0.5 / h);
    return Matx22d(dx.x, dy.x, dx.y, dy.y);
}

double distortedLengthPerCorrected(const Matx22d& jacobianInverse, Vec2d direction)
{
    const Vec2d v = jacobianInverse * direction;
    return std::hypot(v[0], v[1]);
}

void addSegments(Scene& scene, const Layout& layout, Size size, const DivisionModel& model, int seed, bool curved)
{
    const double U = layout.unit;
    RNG rng = keyedRng(seed, STREAM_SEGMENTS);
    RNG distractorRng = keyedRng(seed, STREAM_SEGMENT_DISTRACTORS);
    const double backgroundGray = rng.uniform(115.0, 140.0);
    scene.background = makeTone(rng, backgroundGray);

    // Spread evenly over the distorted image, so the compressed periphery is not crowded; the
    // count scales with the aspect ratio, not the resolution.
    const double area = static_cast<double>(size.width) * size.height;
    const int segments = std::max(12, std::min(400, static_cast<int>(std::lround(30.0 * area / (U * U)))));

    auto strokeTone = [&](RNG& r) {
        const bool dark = r.uniform(0.0, 1.0) < 0.5;
        return makeTone(r, contrasting(r, backgroundGray, 65.0, 105.0, dark));
    };

    for (int i = 0; i < segments; ++i)
    {
        const Point2d atDistorted(rng.uniform(-0.5, size.width - 0.5), rng.uniform(-0.5, size.height - 0.5));
        const double theta = rng.uniform(0.0, kPi);
        const double halfLengthDistorted = U * rng.uniform(0.12, 0.35);
        // At least 10 px: the two borders of a thinner stripe blur into each other under the
        // sigma = 2 smoothing of stage 1, which shifts them by an amount that varies with the
        // local scale of the lens, i.e. bends them (measured: p off by 0.03 with 3-6 px stripes).
        const double widthDistorted = rng.uniform(10.0, 18.0);
        const Tone tone = strokeTone(rng);

        // Sized by the local lens so that it looks about that long and wide in the image; the
        // segment itself is an exact rectangle of the corrected plane.
        const Matx22d jacobianInverse = undistortJacobian(model, atDistorted).inv();
        const Vec2d along(std::cos(theta), std::sin(theta)), across(-along[1], along[0]);
        const double halfLength = halfLengthDistorted / distortedLengthPerCorrected(jacobianInverse, along);
        const double halfWidth = 0.5 * widthDistorted / distortedLengthPerCorrected(jacobianInverse, across);
        const Point2d c = model.undistortPoint(atDistorted);
        const Point2d t(along[0] * halfLength, along[1] * halfLength), n(across[0] * halfWidth, across[1] * halfWidth);
        Shape s;
        s.kind = Shape::POLYGON;
        s.corners = { c - t - n, c + t - n, c + t + n, c - t + n };
        s.tone = tone;
        scene.shapes.push_back(s);

        // Interleaved, so neither kind is always on top; drawn from their own stream, so the
        // segments are the same with or without them.
        if (!curved || i % 2 == 1)
            continue;
        const Point2d at(distractorRng.uniform(-0.5, size.width - 0.5), distractorRng.uniform(-0.5, size.height - 0.5));
        const double radius = U * distractorRng.uniform(0.03, 0.12);
        const double flattening = distractorRng.uniform(0.5, 1.0);
        const double tilt = distractorRng.uniform(0.0, kPi);
        const double strokeWidth = distractorRng.uniform(3.0, 6.0);
        const double form = distractorRng.uniform(0.0, 1.0);
        const double arcStart = distractorRng.uniform(0.0, 2 * kPi);
        const double arcSpan = distractorRng.uniform(0.5 * kPi, 1.6 * kPi);
        const Tone ringTone = strokeTone(distractorRng);
        const double scale = std::sqrt(std::abs(determinant(undistortJacobian(model, at))));
        const double a = radius * scale;
        const double halfStroke = 0.5 * strokeWidth * scale;
        const Point2d centre = model.undistortPoint(at);
        if (form < 0.2)
            scene.shapes.push_back(ellipseShape(centre, a, a * flattening, tilt, 0.0, ringTone));
        else if (form < 0.6)
            scene.shapes.push_back(ellipseShape(centre, a, a * flattening, tilt, halfStroke, ringTone));
        else
            scene.shapes.push_back(ellipseShape(centre, a, a * flattening, tilt, halfStroke, ringTone, arcStart, arcSpan));
    }
}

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
