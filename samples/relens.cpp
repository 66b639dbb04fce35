// A calibrated set seen through another lens; see relens.hpp.
#include "relens.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace ld_realgt {

using namespace cv;

namespace {

//! The target lens's radial map of normalised radii, r_d = r (1 + k1 r^2 + k2 r^4), and its inverse.
struct RadialLens
{
    double k1, k2;
    double distort(double r) const
    {
        const double r2 = r * r;
        return r * (1.0 + k1 * r2 + k2 * r2 * r2);
    }
    double slope(double r) const
    {
        const double r2 = r * r;
        return 1.0 + 3.0 * k1 * r2 + 5.0 * k2 * r2 * r2;
    }
    //! The largest r up to which r_d grows (infinity when it always does), by bisection on the slope.
    double monotonicLimit() const
    {
        double hi = 1.0;
        while (slope(hi) > 0 && hi < 1e3)
            hi *= 2;
        if (slope(hi) > 0)
            return std::numeric_limits<double>::infinity();
        double lo = 0;
        for (int i = 0; i < 100; ++i)
        {
            const double m = 0.5 * (lo + hi);
            (slope(m) > 0 ? lo : hi) = m;
        }
        return lo;
    }
    //! The r in [0, limit) with distort(r) = rd: bisection, since distort grows there.
    double undistort(double rd, double limit) const
    {
        double lo = 0, hi = std::isfinite(limit) ? limit : std::max(1.0, 2.0 * rd);
        while (!std::isfinite(limit) && distort(hi) < rd)
            hi *= 2;
        if (distort(hi) < rd)
            return std::numeric_limits<double>::quiet_NaN();
        for (int i = 0; i < 80; ++i)
        {
            const double m = 0.5 * (lo + hi);
            (distort(m) < rd ? lo : hi) = m;
        }
        return 0.5 * (lo + hi);
    }
};

Point2d principalPoint(const TruthSet& t) { return Point2d(t.K(0, 2), t.K(1, 2)); }

//! Rays of the target pixels @p px for focal length @p f about @p c (NaN past the lens's fold).
std::vector<Point2d> targetRays(const std::vector<Point2d>& px, Point2d c, double f, const RadialLens& lens,
                                double limit)
{
    std::vector<Point2d> rays;
    rays.reserve(px.size());
    for (const Point2d& p : px)
    {
        const Point2d d = (p - c) * (1.0 / f);
        const double rd = norm(d);
        if (rd == 0)
        {
            rays.emplace_back(0, 0);
            continue;
        }
        const double r = lens.undistort(rd, limit);
        rays.push_back(d * (r / rd));
    }
    return rays;
}

//! Pixels on the border of a frame of @p size, every few pixels, and its corners.
std::vector<Point2d> borderPixels(Size size)
{
    std::vector<Point2d> b;
    const double w = size.width - 1, h = size.height - 1;
    for (double x = 0; x < w; x += 4)
    {
        b.emplace_back(x, 0);
        b.emplace_back(x, h);
    }
    for (double y = 0; y < h; y += 4)
    {
        b.emplace_back(0, y);
        b.emplace_back(w, y);
    }
    b.emplace_back(w, h);
    return b;
}

/** Whether every ray of @p rays reaches the source frame through its truth: finite, inside the frame
by a pixel, and back to the same ray through the truth's undistortion (a pinhole truth's polynomial
folds beyond its calibrated field, and a folded projection lands inside the frame too). */
bool sourceCovers(const TruthSet& source, const std::vector<Point2d>& rays)
{
    for (const Point2d& r : rays)
        if (!std::isfinite(r.x) || !std::isfinite(r.y))
            return false;
    const std::vector<Point2d> px = source.project(rays);
    const Rect2d inside(1, 1, source.imageSize.width - 3, source.imageSize.height - 3);
    for (const Point2d& p : px)
        if (!(p.x >= inside.x && p.y >= inside.y && p.x <= inside.br().x && p.y <= inside.br().y))
            return false;
    const std::vector<Point2d> back = source.undistort(px);
    const double fx = source.K(0, 0), fy = source.K(1, 1);
    const Point2d pp = principalPoint(source);
    for (size_t i = 0; i < rays.size(); ++i)
    {
        const Point2d ray((back[i].x - pp.x) / fx, (back[i].y - pp.y) / fy);
        if (norm(ray - rays[i]) > 1e-6 * (1.0 + norm(rays[i])))
            return false;
    }
    return true;
}

} // namespace

Relensing relens(const TruthSet& source, const TargetLens& lens)
{
    const RadialLens radial{ lens.k1, lens.k2 };
    const Size size = source.imageSize;
    const Point2d c((size.width - 1) * 0.5, (size.height - 1) * 0.5);
    const double rMax = norm(c);
    const double limit = radial.monotonicLimit();
    const std::vector<Point2d> border = borderPixels(size);
    auto covers = [&](double f) {
        // the lens must not fold before the corner's distorted radius
        if (std::isfinite(limit) && rMax / f >= radial.distort(limit))
            return false;
        return sourceCovers(source, targetRays(border, c, f, radial, limit));
    };
    double f = 0;
    const double fovMax = 179.0;
    if (lens.diagonalFovDeg > 0)
    {
        if (!(lens.diagonalFovDeg < fovMax))
            throw std::invalid_argument("the field of view must be below 179 degrees");
        const double ru = std::tan(lens.diagonalFovDeg * CV_PI / 360.0);
        if (std::isfinite(limit) && ru >= limit)
            throw std::invalid_argument(format("this lens (k1 %g, k2 %g) folds its image %.1f degrees from the axis, "
                                               "inside the %.1f degrees asked for",
                                               lens.k1, lens.k2, std::atan(limit) * 180 / CV_PI,
                                               lens.diagonalFovDeg / 2));
        f = rMax / radial.distort(ru);
        if (!covers(f))
            throw std::invalid_argument(format("the source photos do not cover %.1f degrees across the diagonal "
                                               "through this lens: ask for less (--fov), or leave it out for the widest",
                                               lens.diagonalFovDeg));
    }
    else
    {
        // The widest covered: the shortest focal length whose frame the source still covers (a
        // longer one narrows the field, so coverage is monotonic in f).
        double hi = 4.0 * std::max(source.K(0, 0), source.K(1, 1)), lo = hi / 64;
        if (!covers(hi))
            throw std::invalid_argument("the source photos do not cover even a narrow field through this lens");
        for (int i = 0; i < 50; ++i)
        {
            const double m = std::sqrt(lo * hi);
            (covers(m) ? hi : lo) = m;
        }
        f = hi * 1.02;
    }

    Relensing out;
    TruthSet& t = out.truth;
    t.name = source.name + "_relensed";
    t.imageSize = size;
    t.fisheye = false;
    t.variant = "pinhole3"; // k1 and k2 alone
    t.rms = source.rms;
    t.K = Matx33d(f, 0, c.x, 0, f, c.y, 0, 0, 1);
    t.dist = { lens.k1, lens.k2, 0, 0, 0 };
    const double cornerRay = radial.undistort(rMax / f, limit);
    out.diagonalFovDeg = 2.0 * std::atan(cornerRay) * 180.0 / CV_PI;

    // The maps: every output pixel's ray, projected through the source truth.
    std::vector<Point2d> px;
    px.reserve(size.area());
    for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
            px.emplace_back(x, y);
    const std::vector<Point2d> src = source.project(targetRays(px, c, f, radial, limit));
    out.mapX.create(size, CV_32F);
    out.mapY.create(size, CV_32F);
    for (int y = 0, i = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x, ++i)
        {
            out.mapX.at<float>(y, x) = (float)src[i].x;
            out.mapY.at<float>(y, x) = (float)src[i].y;
        }

    /* Coverage: the source truth is trustworthy within its coverage disc only, so the new one is
    the largest disc about the new centre that holds no pixel whose source lies outside it (read
    from the maps' source positions: the figures only ever take points of the frame). */
    const Point2d spp = principalPoint(source);
    const double sourceCoverage = source.coverageFraction * farthestGridCorner(size, spp);
    double covered = rMax;
    for (size_t i = 0; i < px.size(); ++i)
        if (!(std::isfinite(src[i].x) && norm(src[i] - spp) <= sourceCoverage))
            covered = std::min(covered, norm(px[i] - c));
    t.coverageFraction = covered / rMax; // the new principal point is the centre: farthest corner rMax

    // The photos and their corners, through the source truth's undistortion and the new lens.
    const Rect2d frame(0, 0, size.width - 1, size.height - 1);
    for (const Photo& p : source.photos)
    {
        Photo q = p;
        q.corners.clear();
        if (!p.corners.empty())
        {
            const std::vector<Point2d> und = source.undistort(p.corners);
            bool inside = true;
            for (const Point2d& u : und)
            {
                const Point2d ray((u.x - spp.x) / source.K(0, 0), (u.y - spp.y) / source.K(1, 1));
                const double r = norm(ray);
                if (std::isfinite(limit) && r >= limit)
                {
                    inside = false;
                    break;
                }
                const Point2d pix = c + ray * (f * (r > 0 ? radial.distort(r) / r : 1.0));
                inside = inside && pix.x >= frame.x && pix.y >= frame.y && pix.x <= frame.br().x &&
                         pix.y <= frame.br().y;
                q.corners.push_back(pix);
            }
            if (!inside)
                q.corners.clear();
        }
        t.photos.push_back(std::move(q));
    }
    return out;
}

Mat relensPhoto(const Relensing& r, const Mat& photo)
{
    if (photo.size() != r.truth.imageSize)
        throw std::invalid_argument(format("a photo of %dx%d in a set of %dx%d", photo.cols, photo.rows,
                                           r.truth.imageSize.width, r.truth.imageSize.height));
    Mat out;
    remap(photo, out, r.mapX, r.mapY, INTER_CUBIC, BORDER_REPLICATE);
    return out;
}

} // namespace ld_realgt
