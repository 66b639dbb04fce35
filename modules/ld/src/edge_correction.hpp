// Correction of edge points and of their orientation by a division model, shared by the Hough
// voting and the association of points to lines (stage 2).
#ifndef OPENCV_LD_EDGE_CORRECTION_HPP
#define OPENCV_LD_EDGE_CORRECTION_HPP

#include "precomp.hpp"

namespace cv {
namespace ld {
namespace detail {

//! Edge points corrected by one model, relative to the distortion centre, structure of arrays so
//! the voting loops stream through them.
struct CorrectedEdges
{
    std::vector<float> x, y;    //!< corrected position minus the centre
    std::vector<float> angle;   //!< corrected normal orientation in [0, pi)
    float maxRadius = 0.f;      //!< largest corrected distance to the centre
    void resize(size_t n) { x.resize(n); y.resize(n); angle.resize(n); }
    size_t size() const { return x.size(); }
};

//! Edge points relative to the distortion centre with their unit gradient normals: computed
//! once, corrected for every p.
struct CenteredEdges
{
    std::vector<float> ux, uy, nx, ny;
    size_t size() const { return ux.size(); }
};

inline CenteredEdges centerEdges(const std::vector<Point2f>& points, const std::vector<float>& orientations,
                                 Point2d center)
{
    CV_Assert(points.size() == orientations.size());
    CenteredEdges e;
    const size_t n = points.size();
    e.ux.resize(n); e.uy.resize(n); e.nx.resize(n); e.ny.resize(n);
    for (size_t i = 0; i < n; ++i)
    {
        e.ux[i] = (float)(points[i].x - center.x);
        e.uy[i] = (float)(points[i].y - center.y);
        e.nx[i] = std::cos(orientations[i]);
        e.ny[i] = std::sin(orientations[i]);
    }
    return e;
}

/** Corrects every point and its normal with the division model (k1, k2).

A radial map x -> c + g(r)(x - c) has Jacobian g I + (g'/r) u u^T (u = x - c), so the tangent t
of an edge becomes t + mu u with mu = (g' / (r g)) (u . t) = -(2 k1 + 4 k2 r^2) g (u . t); the
corrected normal is that tangent turned by -90 degrees. This is the paper's Update_orientation. */
inline void correctEdges(const CenteredEdges& in, double k1, double k2, CorrectedEdges& out)
{
    const size_t n = in.size();
    out.resize(n);
    float maxR2 = 0.f;
    const float fk1 = (float)k1, fk2 = (float)k2;
    const float pi = (float)CV_PI;
    for (size_t i = 0; i < n; ++i)
    {
        const float ux = in.ux[i], uy = in.uy[i], nx = in.nx[i], ny = in.ny[i];
        const float r2 = ux * ux + uy * uy;
        const float g = 1.f / (1.f + fk1 * r2 + fk2 * r2 * r2);
        const float hx = ux * g, hy = uy * g;
        out.x[i] = hx;
        out.y[i] = hy;
        maxR2 = std::max(maxR2, hx * hx + hy * hy);
        const float ut = -ux * ny + uy * nx; // u . t with t = (-ny, nx)
        const float mu = -(2.f * fk1 + 4.f * fk2 * r2) * g * ut;
        float a = std::atan2(ny - mu * ux, nx + mu * uy);
        if (a < 0.f)
            a += pi;
        if (a >= pi)
            a -= pi;
        out.angle[i] = a;
    }
    out.maxRadius = std::sqrt(maxR2);
}

//! Difference of two line orientations in [0, pi), modulo pi, in [0, pi/2].
inline double orientationDistance(double a, double b)
{
    double d = std::abs(a - b);
    d = std::fmod(d, CV_PI);
    return std::min(d, CV_PI - d);
}

} // namespace detail
} // namespace ld
} // namespace cv

#endif
