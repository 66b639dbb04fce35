// E(p) of Equation 11: how far the corrected points of each line are from being straight.
#include "precomp.hpp"

namespace cv {
namespace ld {

namespace detail {

/** Sum of squared distances of points to their best line (Equation 10 at its minimum).

The minimiser of sum (cos a x + sin a y + d)^2 is the total-least-squares line through the
centroid; its residual is the smaller eigenvalue of the 2x2 scatter matrix. Coordinates are
centred first (two passes) so that the scatter does not lose digits to large coordinates. */
double lineResidual(const std::vector<Point2f>& points, const DivisionModel& model, std::vector<Point2d>& scratch)
{
    const size_t n = points.size();
    if (n < 2)
        return 0.0;
    scratch.resize(n);
    double mx = 0, my = 0;
    for (size_t i = 0; i < n; ++i)
    {
        scratch[i] = model.undistortPoint(Point2d(points[i].x, points[i].y));
        mx += scratch[i].x;
        my += scratch[i].y;
    }
    mx /= (double)n;
    my /= (double)n;
    double sxx = 0, sxy = 0, syy = 0;
    for (const Point2d& q : scratch)
    {
        const double dx = q.x - mx, dy = q.y - my;
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    const double half = 0.5 * (sxx - syy);
    // smaller eigenvalue, written to avoid cancellation: (sxx syy - sxy^2) / larger eigenvalue
    const double larger = 0.5 * (sxx + syy) + std::sqrt(half * half + sxy * sxy);
    if (larger <= 0.0)
        return 0.0;
    return std::max(0.0, (sxx * syy - sxy * sxy) / larger);
}

} // namespace detail

double straightnessError(const std::vector<DetectedLine>& lines, const DivisionModel& model)
{
    double sum = 0.0;
    size_t count = 0;
    std::vector<Point2d> scratch;
    for (const DetectedLine& l : lines)
    {
        if (l.points.size() < 2)
            continue;
        sum += detail::lineResidual(l.points, model, scratch);
        count += l.points.size();
    }
    return count ? sum / (double)count : 0.0;
}

} // namespace ld
} // namespace cv

namespace cv {
namespace ld {
namespace detail {

HoughLine fitCorrectedLine(const std::vector<Point2f>& points, const DivisionModel& model)
{
    HoughLine l;
    if (points.size() < 2)
        return l;
    double mx = 0, my = 0;
    std::vector<Point2d> q(points.size());
    for (size_t i = 0; i < points.size(); ++i)
    {
        q[i] = model.undistortPoint(Point2d(points[i].x, points[i].y));
        mx += q[i].x;
        my += q[i].y;
    }
    mx /= (double)q.size();
    my /= (double)q.size();
    double sxx = 0, sxy = 0, syy = 0;
    for (const Point2d& v : q)
    {
        sxx += (v.x - mx) * (v.x - mx);
        sxy += (v.x - mx) * (v.y - my);
        syy += (v.y - my) * (v.y - my);
    }
    // The normal is the eigenvector of the smaller eigenvalue: angle of the major axis + 90 deg.
    double a = 0.5 * std::atan2(2 * sxy, sxx - syy) + CV_PI / 2;
    a = std::fmod(a + 2 * CV_PI, CV_PI);
    l.angle = a;
    l.distance = -(std::cos(a) * mx + std::sin(a) * my);
    return l;
}

} // namespace detail
} // namespace ld
} // namespace cv
