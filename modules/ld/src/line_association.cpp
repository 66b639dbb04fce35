// Stage 2b (end of §3 and start of §4): which edge points belong to each detected line.
#include "improved_hough.hpp"

namespace cv {
namespace ld {

//! A line spanning less than this fraction of the image diagonal is dropped (see isSignificant).
//! Measured: a circle's tangent pieces span 2 % of the diagonal, building.png's shortest line 16 %.
const double kMinExtent = 0.05;

namespace {

//! log P(X >= n) for X ~ Poisson(mu), n > mu: the first term of the tail times the geometric
//! bound of the rest (tight when n is well above mu, which is the case that matters here).
double logPoissonTail(double n, double mu)
{
    if (mu <= 0.0)
        return n > 0 ? -std::numeric_limits<double>::infinity() : 0.0;
    if (n <= mu)
        return 0.0;
    const double first = -mu + n * std::log(mu) - std::lgamma(n + 1.0);
    return std::min(0.0, first - std::log1p(-mu / (n + 1.0)));
}

/** Whether a line stands out from chance (an a-contrario test). Edge points scattered at the
image's density would put mu = density * 2 max_d * L * (2 max_angle / pi) points of matching
orientation into the band of a line of extent L. The Hough stage picks its lines among
@p tests candidates (angles x distances x values of p), so on noise or texture it always finds
some well above mu; a line is kept when even that many candidates would produce its count by
chance less than once: tests * P(Poisson(mu) >= N) < 1. It must also span kMinExtent of the
diagonal: shorter ones are tangents of curves as often as lines and say little about distortion.
The paper keeps every line of min_length points; without this test noise, texture and a circular
fisheye frame give a confident nonsense model. */
bool isSignificant(const DetectedLine& line, double density, double diagonal, double tests,
                   const EstimationParams& params)
{
    const double tx = -std::sin(line.line.angle), ty = std::cos(line.line.angle);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Point2f& q : line.points)
    {
        const double t = tx * q.x + ty * q.y;
        lo = std::min(lo, t);
        hi = std::max(hi, t);
    }
    const double extent = hi - lo;
    const double chance = density * 2.0 * params.maxDistance * extent * (2.0 * params.maxAngle / 180.0);
    return extent >= kMinExtent * diagonal && std::log(tests) + logPoissonTail((double)line.points.size(), chance) < 0.0;
}

} // namespace

std::vector<DetectedLine> associateEdgePoints(InputArray points, InputArray orientations, const DivisionModel& model,
                                              const std::vector<HoughLine>& lines, const EstimationParams& params)
{
    params.validate();
    const std::vector<Point2f> pts = detail::readPoints(points, "points");
    const std::vector<float> angles = detail::readScalars(orientations, "orientations");
    if (pts.size() != angles.size())
        CV_Error_(Error::StsUnmatchedSizes, ("points (%d) and orientations (%d) must have the same length",
                                             (int)pts.size(), (int)angles.size()));
    std::vector<DetectedLine> result;
    if (lines.empty() || pts.empty())
        return result;

    detail::CorrectedEdges corrected;
    correctEdges(detail::centerEdges(pts, angles, model.center), model.k1, model.k2, corrected);

    // Lines in centred coordinates: n . u + e = 0 with e = d + n . c.
    const size_t nl = lines.size();
    std::vector<double> nx(nl), ny(nl), e(nl);
    for (size_t j = 0; j < nl; ++j)
    {
        nx[j] = std::cos(lines[j].angle);
        ny[j] = std::sin(lines[j].angle);
        e[j] = lines[j].distance + nx[j] * model.center.x + ny[j] * model.center.y;
    }
    const double maxAngle = params.maxAngle * CV_PI / 180.0;
    // Edge density over the region the edges cover (the image, as far as this function knows).
    const Rect2f box = boundingRect(pts);
    const double area = std::max(1.0, (double)box.width * box.height);
    const double density = (double)pts.size() / area;
    const double diagonal = std::hypot(box.width, box.height);
    const double tests = (180.0 / params.angleStep) * (2.0 * diagonal / params.distanceStep) *
                         (std::floor((params.pMax - params.pMin) / params.pStep) + 1.0);
    std::vector<std::vector<int>> members(nl);
    for (size_t i = 0; i < pts.size(); ++i)
    {
        // The paper leaves open whether a point may join several lines; it joins the nearest
        // only, so that no point weighs twice in E(p) (Equation 11).
        int bestLine = -1;
        double bestDist = params.maxDistance;
        for (size_t j = 0; j < nl; ++j)
        {
            const double dist = std::abs(nx[j] * corrected.x[i] + ny[j] * corrected.y[i] + e[j]);
            if (dist > bestDist)
                continue;
            if (detail::orientationDistance(corrected.angle[i], lines[j].angle) > maxAngle)
                continue;
            bestDist = dist;
            bestLine = (int)j;
        }
        if (bestLine >= 0)
            members[bestLine].push_back((int)i);
    }
    for (size_t j = 0; j < nl; ++j)
    {
        // A straight edge has one polarity (dark to light on the same side). The two borders of
        // a thin stripe have the same orientation modulo pi and can both lie within max_d of one
        // line; they are told apart by the sign of the gradient along the line's normal, and the
        // minority side is dropped (the paper works modulo pi and does not say).
        int positive = 0;
        for (int i : members[j])
            positive += nx[j] * std::cos(angles[i]) + ny[j] * std::sin(angles[i]) > 0;
        const bool keepPositive = 2 * positive >= (int)members[j].size();
        DetectedLine dl;
        dl.line = lines[j];
        for (int i : members[j])
            if ((nx[j] * std::cos(angles[i]) + ny[j] * std::sin(angles[i]) > 0) == keepPositive)
                dl.points.push_back(pts[i]);
        if ((int)dl.points.size() < params.minLength)
            continue;
        if (!isSignificant(dl, density, diagonal, tests, params))
            continue;
        result.push_back(std::move(dl));
    }
    return result;
}

} // namespace ld
} // namespace cv
