// E(p) of Equation 11: how far the corrected points of each line are from being straight.
#include "straightness.hpp"

namespace cv {
namespace ld {

namespace detail {

namespace {

//! The smaller eigenvalue of the centred scatter matrix, written to avoid cancellation:
//! (sxx syy - sxy^2) / larger eigenvalue.
inline double smallerEigenvalue(double sxx, double sxy, double syy)
{
    const double half = 0.5 * (sxx - syy);
    const double larger = 0.5 * (sxx + syy) + std::sqrt(half * half + sxy * sxy);
    if (larger <= 0.0)
        return 0.0;
    return std::max(0.0, (sxx * syy - sxy * sxy) / larger);
}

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
        scratch[i] = undistortInline(model, points[i]);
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

/** Sum of squared distances of points to their best line (Equation 10 at its minimum).

The minimiser of sum (cos a x + sin a y + d)^2 is the total-least-squares line through the
centroid; its residual is the smaller eigenvalue of the 2x2 scatter matrix. */
double lineResidual(const std::vector<Point2f>& points, const DivisionModel& model, std::vector<Point2d>& scratch)
{
    if (points.size() < 2)
        return 0.0;
    const CorrectedScatter s = scatterOfCorrected(points, model, scratch);
    return smallerEigenvalue(s.sxx, s.sxy, s.syy);
}

} // namespace

StraightnessEvaluator::StraightnessEvaluator(const std::vector<DetectedLine>& lines, Point2d center) : center_(center)
{
    size_t total = 0;
    for (const DetectedLine& l : lines)
        total += l.points.size();
    dx_.reserve(total);
    dy_.reserve(total);
    r2_.reserve(total);
    for (const DetectedLine& l : lines)
    {
        if (l.points.size() < 2)
            continue; // no line through one point: straightnessError skips it too
        for (const Point2f& p : l.points)
        {
            const double dx = p.x - center.x, dy = p.y - center.y;
            dx_.push_back(dx);
            dy_.push_back(dy);
            r2_.push_back(dx * dx + dy * dy);
        }
        lineEnd_.push_back(dx_.size());
        count_ += l.points.size();
    }
    qx_.resize(dx_.size());
    qy_.resize(dx_.size());
}

double StraightnessEvaluator::operator()(double k1) const
{
    double sum = 0.0;
    size_t begin = 0;
    for (size_t end : lineEnd_)
    {
        const double n = (double)(end - begin);
        double mx = 0, my = 0;
        for (size_t i = begin; i < end; ++i)
        {
            const double g = 1.0 / (1.0 + k1 * r2_[i]);
            qx_[i] = center_.x + dx_[i] * g;
            qy_[i] = center_.y + dy_[i] * g;
            mx += qx_[i];
            my += qy_[i];
        }
        mx /= n;
        my /= n;
        double sxx = 0, sxy = 0, syy = 0;
        for (size_t i = begin; i < end; ++i)
        {
            const double dx = qx_[i] - mx, dy = qy_[i] - my;
            sxx += dx * dx;
            sxy += dx * dy;
            syy += dy * dy;
        }
        sum += smallerEigenvalue(sxx, sxy, syy);
        begin = end;
    }
    return count_ ? sum / (double)count_ : 0.0;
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

double lineStraightnessError(const DetectedLine& line, const DivisionModel& model)
{
    if (line.points.size() < 2)
        return 0.0;
    std::vector<Point2d> scratch;
    return lineResidual(line.points, model, scratch) / (double)line.points.size();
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

