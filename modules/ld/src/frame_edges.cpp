// Stage 1's last rule: edges of the frame are not edges of the scene. A photograph's border strips
// (a dark line a pixel wide along a car camera's top and left border, letterbox bars, a scanner's
// white margin) make edges that are exactly straight and exactly parallel to the border at any p:
// left in, they vote for p = 0 and pull every lens towards no correction.
#include "precomp.hpp"

namespace cv {
namespace ld {
namespace detail {

namespace {

/** A row (or column) of a border strip is flat: the standard deviation of its grey levels is at
most this fraction of the image's range, which no scene content reaches over a whole side of the
frame but sensor noise under JPEG's quantisation of a black or white bar stays within. */
const double kFlatFraction = 0.004;
/** ... and it is near black or near white: strips are bars of the frame (or clipped margins),
while a flat band of sky or wall in mid-grey is scene, whose lower edge is a real line. */
const double kExtremeFraction = 0.04;
//! A strip is at most this fraction of the image's side (wider bars are content, not frame).
const double kMaxStripFraction = 0.25;
/** A flat strip of any other grey level (a sensor's dark rows under an offset, video black at 16
of 255 decoded without its range expanded) is frame when it ends on a step along the whole side:
the first row past it differs from the strip's level by more than kStepNoise of the strip's own
noise (and at least twice kFlatFraction of the range) at this share of its pixels or more. A flat
band of the scene (sky, a wall) ends where the scene's content begins, which is no line along the
whole side: most of that row is still the band, within its noise. The share leaves room for scene
content that happens to have the strip's level next to it. */
const double kStepShare = 0.9;
const double kStepNoise = 4.0;
/** A thin strip whose rows are not flat is found by its edge (dropFrameEdges): edge points parallel
to the border, at one distance from it (within kFrameEdgeSpread px of the most frequent one, the
sub-pixel edge's own scatter), over more than half of the side. Measured: the strip's side 0.80 to
0.86 of its pieces (a one-pixel row at 16 through JPEG), every side of the 17 evaluation sets' and
scikit-image's photos 0.30 or less (texture and lines near the border lie at every distance). */
const double kFrameEdgeShare = 0.5;
const double kFrameEdgeSpread = 1.0;

//! Grey levels of row @p y (or column when @p column) of @p image, as double in [0, range].
std::vector<double> greyLine(const Mat& image, int index, bool column)
{
    Mat line = column ? image.col(index).clone() : image.row(index);
    if (column)
        line = line.reshape(image.channels(), 1);
    Mat f;
    line.convertTo(f, CV_64F);
    if (f.channels() == 3 || f.channels() == 4)
    {
        std::vector<Mat> ch;
        split(f, ch);
        // BT.601 weights, as cvtColor's BGR2GRAY; the exact weights do not matter for flatness.
        f = 0.114 * ch[0] + 0.587 * ch[1] + 0.299 * ch[2];
    }
    std::vector<double> v;
    f.reshape(1, 1).copyTo(v);
    return v;
}

/** How many rows (columns) from one side of the image are a frame strip: flat and near black or
near white, or flat at any level and ending on a step along the whole side (kStepShare). */
int stripWidth(const Mat& image, bool column, bool fromEnd, double range)
{
    const int n = column ? image.cols : image.rows;
    const int maxWidth = (int)(kMaxStripFraction * n);
    int extremeWidth = -1, width = 0;
    double levelSum = 0, varianceSum = 0;
    std::vector<double> v;
    for (; width < maxWidth; ++width)
    {
        const int index = fromEnd ? n - 1 - width : width;
        v = greyLine(image, index, column);
        double sum = 0, sq = 0;
        for (double x : v)
        {
            sum += x;
            sq += x * x;
        }
        const double mean = sum / v.size(), variance = std::max(0.0, sq / v.size() - mean * mean);
        const bool extreme = mean <= kExtremeFraction * range || mean >= (1 - kExtremeFraction) * range;
        if (!extreme && extremeWidth < 0)
            extremeWidth = width;
        if (std::sqrt(variance) > kFlatFraction * range)
            break;
        levelSum += mean;
        varianceSum += variance;
    }
    if (extremeWidth < 0)
        extremeWidth = width;
    if (extremeWidth > 0 || width == 0 || width == maxWidth)
        return extremeWidth;
    // v is the first row past the flat run: a step along (nearly) all of it, or scene
    const double level = levelSum / width, noise = std::sqrt(varianceSum / width);
    const double jump = std::max(kStepNoise * noise, 2.0 * kFlatFraction * range);
    size_t stepped = 0;
    for (double x : v)
        stepped += std::abs(x - level) > jump;
    return (double)stepped >= kStepShare * (double)v.size() ? width : 0;
}

} // namespace

int dropFrameEdges(InputArray imageIn, std::vector<Point2f>& points, std::vector<float>& orientations, double sigma,
                   double maxAngleDeg)
{
    const Mat image = imageIn.getMat();
    if (image.empty() || points.empty())
        return 0;
    double range = image.depth() == CV_8U ? 255.0 : image.depth() == CV_16U ? 65535.0 : 0.0;
    if (range == 0.0)
    {   // float: the range of the values themselves
        double lo = 0, hi = 0;
        minMaxLoc(image.reshape(1), &lo, &hi);
        range = hi - lo;
        if (!(range > 0))
            return 0;
    }
    // Top, bottom, left, right: the strip's width, and the reach of its edge into the image: the
    // Gaussian of stage 1 spreads a step over about 3 sigma, and the edge lies at the strip's end.
    int top = stripWidth(image, false, false, range), bottom = stripWidth(image, false, true, range);
    int left = stripWidth(image, true, false, range), right = stripWidth(image, true, true, range);
    const double reach = 3.0 * sigma + 1.0;
    const double tol = maxAngleDeg * CV_PI / 180.0;
    // An edge parallel to a horizontal border has its gradient vertical (orientation +-pi/2).
    auto parallel = [&](float theta, bool horizontalBorder) {
        const double a = std::abs(std::remainder((double)theta - (horizontalBorder ? CV_PI / 2 : 0.0), CV_PI));
        return a <= tol;
    };
    const int w = image.cols, h = image.rows;
    /* A strip a pixel or two wide whose rows are not flat: JPEG codes a dark row in the 8x8 blocks
    it shares with the picture, which ring into it, so no row is flat while its edge is intact. The
    edge itself shows it: parallel to the border, at one distance within stage 1's reach of it,
    along more than half of the side (kFrameEdgeShare, in pieces of the reach). No scene line does
    that where the lens bends lines: the distortion moves a line near the border by many pixels
    between the side's middle and its ends. Where it does not (a lens without distortion), the line
    dropped is one along the border, and the others still say p = 0. Such a side is taken as a strip
    one pixel wide. */
    auto edgeAlongSide = [&](int side) {
        const bool horizontal = side < 2;
        const double length = horizontal ? w : h;
        // the distances from the border of the parallel points within the reach, in half pixels
        const int bins = (int)std::ceil(2 * reach) + 1;
        std::vector<int> atDistance(bins, 0);
        std::vector<std::pair<double, double>> near; // (distance, position along the side)
        for (size_t i = 0; i < points.size(); ++i)
        {
            const Point2f q = points[i];
            const double d = side == 0 ? q.y : side == 1 ? h - 1 - q.y : side == 2 ? q.x : w - 1 - q.x;
            if (d < 0 || d > reach || !parallel(orientations[i], horizontal))
                continue;
            near.emplace_back(d, horizontal ? q.x : q.y);
            ++atDistance[std::min(bins - 1, (int)(2 * d))];
        }
        if (near.empty())
            return false;
        const auto most = std::max_element(atDistance.begin(), atDistance.end());
        const double mode = 0.5 * (double)(most - atDistance.begin()) + 0.25; // the bin's middle
        const int pieces = std::max(1, (int)std::ceil(length / reach));
        std::vector<char> met(pieces, 0);
        for (const auto& n : near)
            if (std::abs(n.first - mode) <= kFrameEdgeSpread)
                met[std::min(std::max((int)(n.second / reach), 0), pieces - 1)] = 1;
        const double share = (double)std::count(met.begin(), met.end(), 1) / pieces;
        return share >= kFrameEdgeShare;
    };
    int* widths[4] = { &top, &bottom, &left, &right };
    for (int side = 0; side < 4; ++side)
        if (*widths[side] == 0 && edgeAlongSide(side))
            *widths[side] = 1;
    if (top + bottom + left + right == 0)
        return 0;
    size_t kept = 0;
    for (size_t i = 0; i < points.size(); ++i)
    {
        const Point2f q = points[i];
        const float t = orientations[i];
        const bool frame = (top && q.y <= top - 1 + reach && parallel(t, true)) ||
                           (bottom && q.y >= h - bottom - reach && parallel(t, true)) ||
                           (left && q.x <= left - 1 + reach && parallel(t, false)) ||
                           (right && q.x >= w - right - reach && parallel(t, false));
        if (frame)
            continue;
        points[kept] = q;
        orientations[kept] = t;
        ++kept;
    }
    const int dropped = (int)(points.size() - kept);
    points.resize(kept);
    orientations.resize(kept);
    return dropped;
}

namespace {

/* The image circle of a circular fisheye. Its surround is black (near black and flat, as a frame
strip is), and the picture inside it ends on a circle about the lens's axis. The rim is the
strongest curved edge of such a photo and no scene line; the picture near it, at and beyond 90
degrees from the axis, is where the division model's correction goes to infinity (its singular
circle, 1 + k1 r^2 = 0, lies near the rim: a lens of 180 degrees has it on the rim). */
//! Rays marched from the frame's border towards the centre.
const int kCircleRays = 720;
/** The share of rays that must meet the dark surround: a circle cut by the frame's top and bottom
(a "full-height" fisheye) still gives about half of them, the dark corners of vignetting or of a
night sky much fewer. */
const double kMinCircleRays = 0.25;
/** The surround's inner rim is one circle: the median distance of the rim points from the circle
fitted through them is at most this fraction of its radius. A slightly elliptic circle stays within
it; the inner rims of letterbox bars (1 / sin of the ray's angle) or of dark content do not. */
const double kCircleTolerance = 0.02;
/** The surround of the image circle: its corners' grey level at most this fraction of the range
(black, or dark grey under flare and a sensor's offset; a lit corner is brighter) ... */
const double kSurroundFraction = 0.1;
//! ... and flat: their standard deviation at most this fraction (noise, not texture).
const double kSurroundNoise = 0.03;

} // namespace

/* Why the estimate uses the disc of kImageCircleDisc = 0.8 of the rim's radius. The division
model's singular circle is the horizon, 90 degrees from the axis (the corrected radius goes to
infinity there); p is defined about a radius inside it, and the search reaches p = 20, a singular
circle 1.026 times that radius. Measured in the disc of 0.8 of the image circle, every lens whose
horizon lies beyond 0.82 of the rim's radius is expressed: an equidistant lens of up to 2 x 90 /
0.82 = 220 degrees, the widest fisheyes made. The disc also leaves out the rim itself, with the
reach of stage 1's Gaussian, and the outermost ring, where a real fisheye departs most from any
one-parameter model. */
double imageCircleRadius(InputArray imageIn, double sigma)
{
    const Mat image = imageIn.getMat();
    if (image.empty() || image.rows < 16 || image.cols < 16 || image.channels() == 2 || image.channels() > 4)
        return 0;
    auto toGrey = [&](const Mat& m) {
        Mat f, g;
        m.convertTo(f, CV_32F);
        if (m.channels() == 1)
            return f;
        cvtColor(f, g, m.channels() == 4 ? COLOR_BGRA2GRAY : COLOR_BGR2GRAY);
        return g;
    };
    double lo = 0, range = image.depth() == CV_8U ? 255.0 : image.depth() == CV_16U ? 65535.0 : 0.0;
    Mat grey;
    if (range == 0.0)
    {   // float: the range of the values themselves
        grey = toGrey(image);
        double hi = 0;
        minMaxLoc(grey, &lo, &hi);
        range = hi - lo;
        if (!(range > 0))
            return 0;
    }
    // The four corners first (a patch of each): a frame with a lit or textured corner has no image
    // circle, and the test costs nothing on the photos that do not. The surround is near black but
    // not always black (flare, a sensor's offset, JPEG): dark within kSurroundFraction of the range
    // and flat within kSurroundNoise; the rim is where the picture rises above its level.
    const int patch = std::max(4, std::min(image.cols, image.rows) / 50);
    double level = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < 4; ++k)
    {
        const Rect r((k & 1) ? image.cols - patch : 0, (k & 2) ? image.rows - patch : 0, patch, patch);
        Scalar m, sd;
        meanStdDev(toGrey(image(r)), m, sd);
        if (m[0] > lo + kSurroundFraction * range || sd[0] > kSurroundNoise * range)
            return 0;
        level = std::max(level, m[0]);
    }
    const double dark = level + kExtremeFraction * range;
    if (grey.empty())
        grey = toGrey(image);
    Mat smooth;
    GaussianBlur(grey, smooth, Size(), std::max(0.5, sigma));
    const Point2d c = imageCenter(image.size());
    const double band = 3.0 * sigma + 1.0; // the surround is wider than a frame strip's edge reach
    std::vector<Point2d> rim;
    for (int k = 0; k < kCircleRays; ++k)
    {
        const double a = 2 * CV_PI * k / kCircleRays, dx = std::cos(a), dy = std::sin(a);
        double exit = std::numeric_limits<double>::infinity();
        if (dx > 1e-12) exit = std::min(exit, (image.cols - 1 - c.x) / dx);
        if (dx < -1e-12) exit = std::min(exit, -c.x / dx);
        if (dy > 1e-12) exit = std::min(exit, (image.rows - 1 - c.y) / dy);
        if (dy < -1e-12) exit = std::min(exit, -c.y / dy);
        auto at = [&](double t) {
            const int x = std::min(image.cols - 1, std::max(0, (int)std::lround(c.x + t * dx)));
            const int y = std::min(image.rows - 1, std::max(0, (int)std::lround(c.y + t * dy)));
            return smooth.at<float>(y, x);
        };
        double t = std::floor(exit);
        if (at(t) > dark)
            continue; // the ray leaves the frame through the picture
        while (t > 0 && at(t) <= dark)
            t -= 1.0;
        if (t > 0 && exit - t >= band)
            rim.push_back(c + t * Point2d(dx, dy));
    }
    if ((double)rim.size() < kMinCircleRays * kCircleRays)
        return 0;
    /* The circle through the rim points (least squares on x^2 + y^2 + D x + E y + F = 0, which is
    linear in D, E, F): a lens's image circle is rarely centred on the pixel grid to the pixel. */
    Mat A((int)rim.size(), 3, CV_64F), b((int)rim.size(), 1, CV_64F), sol;
    for (int i = 0; i < (int)rim.size(); ++i)
    {
        const Point2d q = rim[i] - c; // about the image centre, for conditioning
        A.at<double>(i, 0) = q.x;
        A.at<double>(i, 1) = q.y;
        A.at<double>(i, 2) = 1.0;
        b.at<double>(i, 0) = -(q.x * q.x + q.y * q.y);
    }
    if (!solve(A, b, sol, DECOMP_SVD))
        return 0;
    const Point2d offset(-sol.at<double>(0) / 2, -sol.at<double>(1) / 2);
    const double r2 = offset.dot(offset) - sol.at<double>(2);
    if (!(r2 > 0))
        return 0;
    const double radius = std::sqrt(r2);
    std::vector<double> residual;
    for (const Point2d& q : rim)
        residual.push_back(std::abs(norm(q - c - offset) - radius));
    std::nth_element(residual.begin(), residual.begin() + residual.size() / 2, residual.end());
    const double mad = residual[residual.size() / 2];
    // The estimate's disc is about the image centre: the largest one inside the circle.
    const double inside = radius - norm(offset);
    if (mad > kCircleTolerance * radius || inside < 0.1 * std::min(image.cols, image.rows))
        return 0;
    return inside;
}

void keepDisc(std::vector<Point2f>& points, std::vector<float>& orientations, Point2d center, double radius)
{
    size_t kept = 0;
    for (size_t i = 0; i < points.size(); ++i)
        if (norm(Point2d(points[i]) - center) < radius)
        {
            points[kept] = points[i];
            orientations[kept] = orientations[i];
            ++kept;
        }
    points.resize(kept);
    orientations.resize(kept);
}

} // namespace detail
} // namespace ld
} // namespace cv
