// E(p) of Equation 11 evaluated many times on the same lines (the Newton refinement).
#ifndef OPENCV_LD_STRAIGHTNESS_HPP
#define OPENCV_LD_STRAIGHTNESS_HPP

#include "precomp.hpp"

namespace cv {
namespace ld {
namespace detail {

//! DivisionModel::undistortPoint of a float point, inlined: the same operations in the same order,
//! hence the same values, without a call per point.
inline Point2d undistortInline(const DivisionModel& m, const Point2f& p)
{
    const double dx = p.x - m.center.x, dy = p.y - m.center.y;
    const double r2 = dx * dx + dy * dy;
    const double g = 1.0 / (1.0 + m.k1 * r2 + m.k2 * r2 * r2);
    return Point2d(m.center.x + dx * g, m.center.y + dy * g);
}

/** straightnessError({ line }, model), equal to it bit for bit, without the copy of the line that
the braces make: stage 3 judges lines one at a time thousands of times an estimate (each line's own
kappa, the outlier rule, the cross-validation's gains). */
double lineStraightnessError(const DetectedLine& line, const DivisionModel& model);

/** straightnessError(lines, DivisionModel(k1, center)) for many k1 on the same lines, equal to it
bit for bit. A refinement evaluates E some hundred times; the offsets of the points from the
centre and their squared radii do not depend on k1, so they are computed once, and the per-point
arithmetic is DivisionModel::undistortPoint's, inlined, with the same operations in the same
order (k2 = 0 adds an exact +0 there). */
class StraightnessEvaluator
{
public:
    StraightnessEvaluator(const std::vector<DetectedLine>& lines, Point2d center);
    double operator()(double k1) const;

private:
    Point2d center_;
    std::vector<double> dx_, dy_, r2_;
    std::vector<size_t> lineEnd_;   // line j holds points [lineEnd_[j-1], lineEnd_[j])
    size_t count_ = 0;              // points on lines of at least two points
    mutable std::vector<double> qx_, qy_;
};

} // namespace detail
} // namespace ld
} // namespace cv

#endif
