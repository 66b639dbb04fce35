// E(p) of Equation 11: how far the corrected points of each line are from being straight.
#include "precomp.hpp"

namespace cv {
namespace ld {

namespace detail {

namespace {

//! Centroid and centred second moments of the corrected points of a line.
struct CorrectedScatter
{
    double mx = 0, my = 0, sxx = 0, sxy = 0, syy = 0;
};

/** Coordinates are centred first (two passes) so that the moments do not lose digits to large
coordinates. */
CorrectedScatter scatterOfCorrected(const std::vector<Point2f>& points, const DivisionModel& model,
                                    std::vector<Point2d>& scratch)
{
    CorrectedScatter s;
    const size_t n = points.size();
    scratch.resize(n);
    for (size_t i = 0; i < n; ++i)
    {
        scratch[i] = model.undistortPoint(Point2d(points[i].x, points[i].y));
        s.mx += scratch[i].x;
        s.my += scratch[i].y;
    }
    s.mx /= (double)n;
    s.my /= (double)n;
    for (const Point2d& q : scratch)
    {
        const double dx = q.x - s.mx, dy = q.y - s.my;
        s.sxx += dx * dx;
        s.sxy += dx * dy;
        s.syy += dy * dy;
    }
    return s;
}

} // namespace

/** Sum of squared distances of points to their best line (Equation 10 at its minimum).

The minimiser of sum (cos a x + sin a y + d)^2 is the total-least-squares line through the
centroid; its residual is the smaller eigenvalue of the 2x2 scatter matrix. */
double lineResidual(const std::vector<Point2f>& points, const DivisionModel& model, std::vector<Point2d>& scratch)
{
    if (points.size() < 2)
        return 0.0;
    const CorrectedScatter s = scatterOfCorrected(points, model, scratch);
    const double half = 0.5 * (s.sxx - s.syy);
    // smaller eigenvalue, written to avoid cancellation: (sxx syy - sxy^2) / larger eigenvalue
    const double larger = 0.5 * (s.sxx + s.syy) + std::sqrt(half * half + s.sxy * s.sxy);
    if (larger <= 0.0)
        return 0.0;
    return std::max(0.0, (s.sxx * s.syy - s.sxy * s.sxy) / larger);
}

HoughLine fitCorrectedLine(const std::vector<Point2f>& points, const DivisionModel& model)
{
    HoughLine l;
    if (points.size() < 2)
        return l;
    std::vector<Point2d> scratch;
    const CorrectedScatter s = scatterOfCorrected(points, model, scratch);
    // The normal is the eigenvector of the smaller eigenvalue: the major axis turned by 90 deg.
    double a = 0.5 * std::atan2(2 * s.sxy, s.sxx - s.syy) + CV_PI / 2;
    a = std::fmod(a + 2 * CV_PI, CV_PI);
    l.angle = a;
    l.distance = -(std::cos(a) * s.mx + std::sin(a) * s.my);
    return l;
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

