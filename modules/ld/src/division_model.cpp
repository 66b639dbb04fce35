// The division model itself: conversions p <-> k1, radial maps and their inverse, persistence.
#include "precomp.hpp"

namespace cv {
namespace ld {

double maxRadius(Size imageSize, Point2d center)
{
    const double xs[2] = { 0.0, imageSize.width - 1.0 };
    const double ys[2] = { 0.0, imageSize.height - 1.0 };
    double best = 0.0;
    for (double x : xs)
        for (double y : ys)
            best = std::max(best, std::hypot(x - center.x, y - center.y));
    return best;
}

Point2d imageCenter(Size imageSize)
{
    return Point2d((imageSize.width - 1) * 0.5, (imageSize.height - 1) * 0.5);
}

DivisionModel::DivisionModel() : k1(0.0), k2(0.0), center(0.0, 0.0) {}

DivisionModel::DivisionModel(double k1_, Point2d center_, double k2_) : k1(k1_), k2(k2_), center(center_) {}

DivisionModel DivisionModel::fromP(double p, Size imageSize)
{
    if (imageSize.width <= 0 || imageSize.height <= 0)
        CV_Error_(Error::StsBadSize, ("image size must be positive, got %dx%d", imageSize.width, imageSize.height));
    const Point2d c = imageCenter(imageSize);
    return fromPWithCenter(p, c, maxRadius(imageSize, c));
}

DivisionModel DivisionModel::fromPWithCenter(double p, Point2d center_, double rMax)
{
    if (!std::isfinite(p) || p <= -0.5)
        CV_Error_(Error::StsOutOfRange, ("p must be finite and > -0.5 (Equation 8: otherwise the model is not "
                                         "one-to-one), got %g", p));
    if (!std::isfinite(rMax) || rMax <= 0)
        CV_Error_(Error::StsOutOfRange, ("rMax must be finite and positive, got %g", rMax));
    // Equation 6.
    return DivisionModel(-p / ((1.0 + p) * rMax * rMax), center_, 0.0);
}

double DivisionModel::toP(double rMax) const
{
    const double r2 = rMax * rMax;
    // Equation 5: p = (r~max - rmax) / rmax with r~max = rmax / (1 + k1 rmax^2 + k2 rmax^4). With
    // the denominator at or below 0 the singular circle lies within rmax: rmax has no corrected
    // radius, and p no meaning.
    const double d = 1.0 + k1 * r2 + k2 * r2 * r2;
    return d > 0.0 ? 1.0 / d - 1.0 : std::numeric_limits<double>::quiet_NaN();
}

double DivisionModel::pForImage(Size imageSize) const { return toP(maxRadius(imageSize, center)); }

double DivisionModel::undistortRadius(double r) const
{
    const double r2 = r * r;
    return r / (1.0 + k1 * r2 + k2 * r2 * r2);
}

namespace {

//! The smallest s > 0 with a s^2 + b s + c = 0 (c > 0); infinity if none.
double smallestPositiveRoot(double a, double b, double c)
{
    const double inf = std::numeric_limits<double>::infinity();
    if (a == 0.0)
        return b < 0.0 ? -c / b : inf;
    const double disc = b * b - 4.0 * a * c;
    if (disc < 0.0)
        return inf;
    const double sq = std::sqrt(disc);
    // numerically stable roots
    const double q = -0.5 * (b + (b >= 0 ? sq : -sq));
    const double s1 = q / a, s2 = (q != 0.0) ? c / q : inf;
    double best = inf;
    if (s1 > 0.0) best = std::min(best, s1);
    if (s2 > 0.0) best = std::min(best, s2);
    return best;
}

} // namespace

double singularRadius(const DivisionModel& model)
{
    // 1 + k1 s + k2 s^2 = 0 with s = r^2
    const double s = smallestPositiveRoot(model.k2, model.k1, 1.0);
    return std::isinf(s) ? s : std::sqrt(s);
}

double DivisionModel::monotonicRadius() const
{
    // With s = r^2 and D = 1 + k1 s + k2 s^2, d/dr [r / D] = (1 - k1 s - 3 k2 s^2) / D^2. The map is
    // increasing and finite up to the first positive s where the numerator or D vanishes.
    const double sNum = smallestPositiveRoot(-3.0 * k2, -k1, 1.0); // 1 - k1 s - 3 k2 s^2 = 0
    const double sDen = smallestPositiveRoot(k2, k1, 1.0);       // 1 + k1 s + k2 s^2 = 0
    const double s = std::min(sNum, sDen);
    return std::isinf(s) ? s : std::sqrt(s);
}

bool DivisionModel::isOneToOne(double rMax) const
{
    if (!std::isfinite(k1) || !std::isfinite(k2) || !std::isfinite(center.x) || !std::isfinite(center.y))
        return false;
    return rMax < monotonicRadius();
}

double DivisionModel::distortRadius(double rHat) const
{
    if (rHat <= 0.0)
        return 0.0;
    if (k2 == 0.0)
    {
        if (k1 == 0.0)
            return rHat;
        // Equation 13, written as 2 rHat / (1 + sqrt(1 - 4 k1 rHat^2)) to avoid the cancellation
        // of 1 - sqrt(...) when k1 rHat^2 is small (same value, exact algebra).
        const double disc = 1.0 - 4.0 * k1 * rHat * rHat;
        if (disc < 0.0)
            return -1.0;
        return 2.0 * rHat / (1.0 + std::sqrt(disc));
    }
    // Two parameters: solve r / D(r) = rHat on [0, rLimit] where the map is increasing.
    // Bisection keeps the bracket, Newton speeds it up. When rLimit is a pole of D (barrel k1 and
    // k2 < 0) the corrected radius tends to +infinity there, and D rounds to either sign at the
    // computed root: past the pole counts as +infinity, so every rHat is reached before it.
    auto corrected = [this](double r) {
        const double r2 = r * r;
        const double D = 1.0 + k1 * r2 + k2 * r2 * r2;
        return D > 0.0 ? r / D : std::numeric_limits<double>::infinity();
    };
    const double rLimit = monotonicRadius();
    double lo = 0.0, hi;
    if (std::isinf(rLimit))
    {
        hi = std::max(1.0, rHat);
        while (corrected(hi) < rHat && hi < 1e12)
            hi *= 2.0;
        if (corrected(hi) < rHat)
            return -1.0;
    }
    else
    {
        hi = rLimit;
        if (corrected(hi) < rHat)
            return -1.0;
    }
    /* Newton inside a bisection bracket. Newton only where the corrected radius is within half of
    rHat of the target: near a pole of D the corrected radius explodes, D rounds to a tiny value of
    either sign, and Newton's step r D / (r D') is tiny there too, which a test on the step's size
    took for convergence (a round trip through the pole radius instead of the root, on 12 % of
    barrel models with k2 < 0 and a corrected radius beyond the pole's). So the start is never the
    bracket's limit, the steps near the pole are bisections, and convergence is tested on the
    residual or on the bracket's width. */
    double r = rHat < hi ? rHat : 0.5 * (lo + hi);
    for (int it = 0; it < 200; ++it)
    {
        const double f = corrected(r) - rHat;
        if (f > 0) hi = r; else lo = r;
        if (std::abs(f) <= 1e-13 * rHat || hi - lo <= 1e-13 * std::max(1.0, hi))
            return r;
        double next = 0.5 * (lo + hi);
        if (std::abs(f) < 0.5 * rHat)
        {
            const double r2 = r * r;
            const double D = 1.0 + k1 * r2 + k2 * r2 * r2;
            const double dD = 2.0 * k1 * r + 4.0 * k2 * r2 * r;
            const double df = (D - r * dD) / (D * D);
            const double newton = r - f / df;
            if (df > 0 && newton > lo && newton < hi)
                next = newton;
        }
        r = next;
    }
    return r;
}

Point2d DivisionModel::undistortPoint(Point2d x) const
{
    const double dx = x.x - center.x, dy = x.y - center.y;
    const double r2 = dx * dx + dy * dy;
    const double g = 1.0 / (1.0 + k1 * r2 + k2 * r2 * r2);
    return Point2d(center.x + dx * g, center.y + dy * g);
}

Point2d DivisionModel::distortPoint(Point2d xh) const
{
    const double dx = xh.x - center.x, dy = xh.y - center.y;
    const double rHat = std::hypot(dx, dy);
    if (rHat == 0.0)
        return center;
    const double r = distortRadius(rHat);
    if (r < 0.0)
        return Point2d(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN());
    const double s = r / rHat;
    return Point2d(center.x + dx * s, center.y + dy * s);
}

void DivisionModel::write(FileStorage& fs) const
{
    fs << "type" << "division" << "k1" << k1 << "k2" << k2 << "cx" << center.x << "cy" << center.y;
}

void DivisionModel::read(const FileNode& node)
{
    if (node.empty() || !node.isMap())
        CV_Error(Error::StsParseError, "DivisionModel: expected a map with keys k1, cx, cy (and optionally k2)");
    const FileNode nk1 = node["k1"], ncx = node["cx"], ncy = node["cy"], nk2 = node["k2"];
    if (!nk1.isReal() && !nk1.isInt())
        CV_Error(Error::StsParseError, "DivisionModel: missing or non-numeric key 'k1'");
    if ((!ncx.isReal() && !ncx.isInt()) || (!ncy.isReal() && !ncy.isInt()))
        CV_Error(Error::StsParseError, "DivisionModel: missing or non-numeric keys 'cx', 'cy'");
    k1 = (double)nk1;
    k2 = nk2.empty() ? 0.0 : (double)nk2;
    center = Point2d((double)ncx, (double)ncy);
    if (!std::isfinite(k1) || !std::isfinite(k2) || !std::isfinite(center.x) || !std::isfinite(center.y))
        CV_Error(Error::StsParseError, "DivisionModel: k1, k2, cx and cy must be finite");
}

void write(FileStorage& fs, const String& name, const DivisionModel& model)
{
    fs.startWriteStruct(name, FileNode::MAP);
    model.write(fs);
    fs.endWriteStruct();
}

void read(const FileNode& node, DivisionModel& model, const DivisionModel& defaultValue)
{
    if (node.empty())
        model = defaultValue;
    else
        model.read(node);
}

namespace {

enum class PointMapping { Undistort, Distort };

template <typename T>
void mapPointsOf(const Mat& in, Mat& out, const DivisionModel& model, PointMapping mapping)
{
    const Point_<T>* ip = in.ptr<Point_<T>>();
    Point_<T>* op = out.ptr<Point_<T>>();
    const size_t n = in.total() * in.channels() / 2;
    for (size_t i = 0; i < n; ++i)
    {
        const Point2d q(ip[i].x, ip[i].y);
        const Point2d m = mapping == PointMapping::Undistort ? model.undistortPoint(q) : model.distortPoint(q);
        op[i] = Point_<T>(static_cast<T>(m.x), static_cast<T>(m.y));
    }
}

void mapPoints(InputArray src, OutputArray dst, const DivisionModel& model, PointMapping mapping)
{
    Mat in = src.getMat();
    if (in.empty())
    {
        dst.release();
        return;
    }
    // checkVector accepts vector<Point2f/d>, Nx1 / 1xN 2-channel and Nx2 1-channel arrays.
    if (in.checkVector(2, CV_32F, true) < 0 && in.checkVector(2, CV_64F, true) < 0)
        CV_Error_(Error::StsUnsupportedFormat,
                  ("points must be a vector of Point2f/Point2d, an Nx1 or 1xN 2-channel array or an Nx2 array "
                   "of float or double; got a %dx%d array of type %s", in.rows, in.cols, typeToString(in.type()).c_str()));
    dst.create(in.size(), in.type());
    Mat out = dst.getMat();
    if (in.depth() == CV_32F)
        mapPointsOf<float>(in, out, model, mapping);
    else
        mapPointsOf<double>(in, out, model, mapping);
}

} // namespace

void undistortPointsDivision(InputArray src, OutputArray dst, const DivisionModel& model)
{
    mapPoints(src, dst, model, PointMapping::Undistort);
}

void distortPointsDivision(InputArray src, OutputArray dst, const DivisionModel& model)
{
    mapPoints(src, dst, model, PointMapping::Distort);
}

} // namespace ld
} // namespace cv
