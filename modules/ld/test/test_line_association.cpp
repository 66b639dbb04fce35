// Stage 2b (associateEdgePoints) against the plainest reading of it: every point against every
// line with the exact test alone. The library prunes with float tests (the boxes of blocks of
// points, distance, orientation), which must change nothing: the lines and their points, in
// order, are the same.
#include "test_precomp.hpp"

#include "test_data.hpp"

#include <opencv2/imgproc.hpp>

namespace opencv_test {
namespace {

using ld_test::loadTestImage;

double referenceLogPoissonTail(double n, double mu)
{
    if (mu <= 0.0)
        return n > 0 ? -std::numeric_limits<double>::infinity() : 0.0;
    if (n <= mu)
        return 0.0;
    const double first = -mu + n * std::log(mu) - std::lgamma(n + 1.0);
    return std::min(0.0, first - std::log1p(-mu / (n + 1.0)));
}

/* The association as line_association.cpp states it, without its float tests: the point joins
the nearest line within max_d whose normal is within max_angle of its corrected normal, the
minority polarity of each line is dropped, and the line is kept with min_length points that are
significant (isSignificant there). The arithmetic is the library's, in the same precision. */
std::vector<DetectedLine> referenceAssociation(const std::vector<Point2f>& pts, const std::vector<float>& ori,
                                               const DivisionModel& model, const std::vector<HoughLine>& lines,
                                               const EstimationParams& params)
{
    const size_t n = pts.size(), nl = lines.size();
    std::vector<DetectedLine> result;
    if (!n || !nl)
        return result;
    std::vector<float> cosAngle(n), sinAngle(n);
    for (size_t i = 0; i < n; ++i)
    {
        cosAngle[i] = std::cos(ori[i]);
        sinAngle[i] = std::sin(ori[i]);
    }
    std::vector<double> nx(nl), ny(nl), e(nl);
    for (size_t j = 0; j < nl; ++j)
    {
        nx[j] = std::cos(lines[j].angle);
        ny[j] = std::sin(lines[j].angle);
        e[j] = lines[j].distance + nx[j] * model.center.x + ny[j] * model.center.y;
    }
    const double sinMaxAngle = std::sin(params.maxAngle * CV_PI / 180.0);
    const double sinMaxAngle2 = sinMaxAngle * sinMaxAngle;
    const float fk1 = (float)model.k1, fk2 = (float)model.k2;
    std::vector<std::vector<int>> members(nl);
    for (size_t i = 0; i < n; ++i)
    {
        const float ux = (float)(pts[i].x - model.center.x), uy = (float)(pts[i].y - model.center.y);
        const float r2 = ux * ux + uy * uy;
        const float g = 1.f / (1.f + fk1 * r2 + fk2 * r2 * r2);
        const double hx = ux * g, hy = uy * g;
        const double ut = -(double)ux * sinAngle[i] + (double)uy * cosAngle[i];
        const double mu = -(2.0 * fk1 + 4.0 * fk2 * r2) * g * ut;
        const double cnx = cosAngle[i] + mu * uy, cny = sinAngle[i] - mu * ux;
        const double cnorm2 = cnx * cnx + cny * cny;
        int best = -1;
        double bestDist = params.maxDistance;
        for (size_t j = 0; j < nl; ++j)
        {
            const double dist = std::abs(nx[j] * hx + ny[j] * hy + e[j]);
            const double cross = cnx * ny[j] - cny * nx[j];
            if (dist <= bestDist && cross * cross <= sinMaxAngle2 * cnorm2)
            {
                bestDist = dist;
                best = (int)j;
            }
        }
        if (best >= 0)
            members[best].push_back((int)i);
    }
    const Rect2f box = boundingRect(pts);
    const double density = (double)n / std::max(1.0, (double)box.width * box.height);
    const double diagonal = std::hypot(box.width, box.height);
    const double tests = (180.0 / params.angleStep) * (2.0 * diagonal / params.distanceStep) *
                         (std::floor((params.pMax - params.pMin) / params.pStep) + 1.0);
    for (size_t j = 0; j < nl; ++j)
    {
        int positive = 0;
        for (int i : members[j])
            positive += nx[j] * cosAngle[i] + ny[j] * sinAngle[i] > 0;
        const bool keepPositive = 2 * positive >= (int)members[j].size();
        DetectedLine dl;
        dl.line = lines[j];
        for (int i : members[j])
            if ((nx[j] * cosAngle[i] + ny[j] * sinAngle[i] > 0) == keepPositive)
                dl.points.push_back(pts[i]);
        if ((int)dl.points.size() < params.minLength)
            continue;
        const double tx = -std::sin(lines[j].angle), ty = std::cos(lines[j].angle);
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const Point2f& q : dl.points)
        {
            lo = std::min(lo, tx * q.x + ty * q.y);
            hi = std::max(hi, tx * q.x + ty * q.y);
        }
        const double chance = density * 2.0 * params.maxDistance * (hi - lo) * (2.0 * params.maxAngle / 180.0);
        if (hi - lo < 0.05 * diagonal ||
            std::log(tests) + referenceLogPoissonTail((double)dl.points.size(), chance) >= 0.0)
            continue;
        result.push_back(dl);
    }
    return result;
}

//! The library's association and the reference's, line by line and point by point.
void expectSameAssociation(const std::vector<Point2f>& pts, const std::vector<float>& ori, const DivisionModel& model,
                           const std::vector<HoughLine>& lines, const EstimationParams& params, const std::string& what,
                           size_t minPoints = 1)
{
    const std::vector<DetectedLine> got = associateEdgePoints(pts, ori, model, lines, params);
    const std::vector<DetectedLine> want = referenceAssociation(pts, ori, model, lines, params);
    ASSERT_EQ(got.size(), want.size()) << what;
    size_t total = 0;
    for (size_t j = 0; j < want.size(); ++j)
    {
        EXPECT_EQ(got[j].line.angle, want[j].line.angle) << what << ", line " << j;
        EXPECT_EQ(got[j].line.distance, want[j].line.distance) << what << ", line " << j;
        ASSERT_EQ(got[j].points.size(), want[j].points.size()) << what << ", line " << j;
        EXPECT_TRUE(got[j].points == want[j].points) << what << ", line " << j;
        total += want[j].points.size();
    }
    // the case tests something: lines and points were associated
    EXPECT_GE(total, minPoints) << what;
}

//! The distorted radius whose corrected radius is @p rh (the first one from 0), or -1.
double distortedRadius(const DivisionModel& m, double rh, double rLimit)
{
    auto corrected = [&](double r) { return r / (1.0 + m.k1 * r * r + m.k2 * r * r * r * r); };
    double lo = 0.0, hi = -1.0;
    const int steps = 4000;
    for (int s = 1; s <= steps; ++s)
    {
        const double r = rLimit * s / steps;
        const double v = corrected(r);
        if (!(v > 0.0))
            return -1.0;
        if (v >= rh)
        {
            hi = r;
            break;
        }
        lo = r;
    }
    if (hi < 0.0)
        return -1.0;
    for (int it = 0; it < 60; ++it)
    {
        const double mid = 0.5 * (lo + hi);
        (corrected(mid) < rh ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

/* Edge points of the corrected lines @p lines as a camera with @p m would see them: spread up to
@p spread max_d across each line, and oriented so that their corrected normals lie within
@p turn max_angle of the line's (a third at max_angle exactly, where float and double part),
mostly of one polarity. The corrected normal is a linear map of the orientation's (cos, sin):
the orientation that gives a chosen one is found by inverting it. */
void sampleLinePoints(const DivisionModel& m, const std::vector<HoughLine>& lines, Size size, int perLine, double spread,
                      double turn, const EstimationParams& params, RNG& rng, std::vector<Point2f>& pts,
                      std::vector<float>& ori)
{
    const double rLimit = 2.0 * std::hypot(size.width, size.height);
    for (const HoughLine& l : lines)
    {
        const double nx = std::cos(l.angle), ny = std::sin(l.angle);
        const double e = l.distance + nx * m.center.x + ny * m.center.y; // centred: n . h + e = 0
        for (int k = 0; k < perLine; ++k)
        {
            const double t = rng.uniform(-0.75, 0.75) * rLimit / 2;
            const double off = rng.uniform(-spread, spread) * params.maxDistance;
            const double hx = -e * nx - t * ny + off * nx, hy = -e * ny + t * nx + off * ny;
            const double rh = std::hypot(hx, hy);
            const double ru = distortedRadius(m, rh, rLimit);
            if (ru < 0.0 || rh == 0.0)
                continue;
            const double ux = hx * ru / rh, uy = hy * ru / rh;
            const Point2f p((float)(m.center.x + ux), (float)(m.center.y + uy));
            if (p.x < 0 || p.y < 0 || p.x > size.width - 1 || p.y > size.height - 1)
                continue;
            // corrected normal = M (cos, sin), M = I + a w w^T, w = (uy, -ux), a = -(2 k1 + 4 k2 r^2) g
            const double r2 = ux * ux + uy * uy;
            const double a = -(2.0 * m.k1 + 4.0 * m.k2 * r2) / (1.0 + m.k1 * r2 + m.k2 * r2 * r2);
            const double det = 1.0 + a * r2;
            if (std::abs(det) < 1e-6)
                continue;
            const double within = rng.uniform(0.0, 1.0) < 1.0 / 3 ? (rng.uniform(0, 2) ? 1.0 : -1.0) : rng.uniform(-turn, turn);
            const double phi = l.angle + within * params.maxAngle * CV_PI / 180.0;
            const double dx = std::cos(phi), dy = std::sin(phi);
            // M^-1 = I - a / det w w^T
            const double wd = uy * dx - ux * dy;
            const double cx = dx - a / det * uy * wd, cy = dy + a / det * ux * wd;
            const double sign = rng.uniform(0.0, 1.0) < 0.85 ? 1.0 : -1.0; // mostly one polarity
            pts.push_back(p);
            ori.push_back((float)std::atan2(sign * cy, sign * cx));
        }
    }
}

TEST(Association, SameAsEveryPointAgainstEveryLineOnBuilding)
{
    const Mat img = loadTestImage("building.png");
    if (img.empty())
        GTEST_SKIP() << "LD_TEST_DATA is not set or has no building.png: skipped";
    std::vector<Point2f> pts;
    std::vector<float> ori;
    detectOrientedEdges(img, pts, ori);
    const EstimationParams defaults;
    const HoughResult hough = houghDivisionLines(pts, ori, img.size(), defaults);
    ASSERT_GE(hough.lines.size(), 10u);
    const Point2d c = imageCenter(img.size());
    const double rMax = maxRadius(img.size(), c);
    std::vector<DivisionModel> models = { DivisionModel::fromP(hough.p0, img.size()),
                                          DivisionModel::fromP(hough.p0 + 0.35, img.size()),
                                          DivisionModel::fromPWithCenter(hough.p0, c + Point2d(40, -25), rMax),
                                          DivisionModel(-0.35 / (rMax * rMax), c, 0.2 / std::pow(rMax, 4)) };
    // the Hough lines, the same turned and shifted a little, and more than 64 of them
    std::vector<std::vector<HoughLine>> lineSets(3, hough.lines);
    RNG rng(5);
    for (HoughLine& l : lineSets[1])
    {
        l.angle += rng.uniform(-0.03, 0.03);
        l.distance += rng.uniform(-4.0, 4.0);
    }
    while (lineSets[2].size() <= 64)
    {
        HoughLine l = hough.lines[lineSets[2].size() % hough.lines.size()];
        l.angle += rng.uniform(-0.05, 0.05);
        l.distance += rng.uniform(-20.0, 20.0);
        lineSets[2].push_back(l);
    }
    for (size_t mi = 0; mi < models.size(); ++mi)
        for (size_t li = 0; li < lineSets.size(); ++li)
            for (int variant = 0; variant < 3; ++variant)
            {
                EstimationParams params;
                params.maxAngle = variant == 1 ? 0.5 : variant == 2 ? 12.0 : params.maxAngle;
                params.maxDistance = variant == 1 ? 1.0 : variant == 2 ? 6.0 : params.maxDistance;
                expectSameAssociation(pts, ori, models[mi], lineSets[li], params,
                                      cv::format("model %d, lines %d, params %d", (int)mi, (int)li, variant));
            }
}

TEST(Association, SameAsEveryPointAgainstEveryLineNearZeroAndPi)
{
    const Size size(1000, 750);
    const Point2d c = imageCenter(size);
    const double rMax = maxRadius(size, c);
    const double r2 = rMax * rMax, r4 = r2 * r2;
    struct Case
    {
        const char* name;
        DivisionModel model;
    };
    const Case cases[] = {
        { "strong barrel", DivisionModel(-0.8 / r2, c) },
        { "barrel near its singular circle", DivisionModel(-0.97 / r2, c) },
        { "strong pincushion", DivisionModel(1.6 / r2, c) },
        { "barrel with k2", DivisionModel(-0.5 / r2, c, -0.3 / r4) },
        { "pincushion with k2, off centre", DivisionModel(0.4 / r2, c + Point2d(-60, 35), 0.25 / r4) },
    };
    RNG rng(11);
    for (const Case& cs : cases)
        for (int variant = 0; variant < 2; ++variant)
        {
            EstimationParams params;
            params.maxAngle = variant ? 0.7 : 2.0;
            // normals at 0 and pi and either side of them (modulo pi the same orientation), and a
            // few more; distances through the picture
            std::vector<HoughLine> lines;
            for (double deg : { 0.0, 0.4, -0.3, 179.8, 180.0, 180.5, 359.9, 90.0, 45.0, 133.0 })
                for (double d : { -150.0, 20.0, 210.0 })
                {
                    HoughLine l;
                    l.angle = deg * CV_PI / 180.0 + rng.uniform(-1e-4, 1e-4);
                    l.distance = d - (std::cos(l.angle) * c.x + std::sin(l.angle) * c.y);
                    lines.push_back(l);
                }
            std::vector<Point2f> pts;
            std::vector<float> ori;
            sampleLinePoints(cs.model, lines, size, 400, 1.5, 2.5, params, rng, pts, ori);
            // where the pincushion's corrected normal vanishes (k1 r^2 = 1 with k2 = 0): the
            // points of a radial edge there, against lines through them at small turns
            if (cs.model.k2 == 0 && cs.model.k1 > 0)
                for (int k = 0; k < 40; ++k)
                {
                    const double r = std::sqrt(1.0 / cs.model.k1) * (1.0 + rng.uniform(-2e-3, 2e-3));
                    const double beta = rng.uniform(0.0, 2 * CV_PI);
                    const double ux = r * std::cos(beta), uy = r * std::sin(beta);
                    const Point2f p((float)(c.x + ux), (float)(c.y + uy));
                    if (p.x < 0 || p.y < 0 || p.x > size.width - 1 || p.y > size.height - 1)
                        continue;
                    pts.push_back(p);
                    ori.push_back((float)(beta + CV_PI / 2 + rng.uniform(-1e-3, 1e-3)));
                    const double g = 1.0 / (1.0 + cs.model.k1 * r * r);
                    for (double turn : { 0.0, 0.5, 1.0, 3.0 })
                    {
                        HoughLine l;
                        l.angle = beta + CV_PI / 2 + turn * CV_PI / 180.0;
                        l.distance = -(std::cos(l.angle) * (c.x + ux * g) + std::sin(l.angle) * (c.y + uy * g));
                        lines.push_back(l);
                    }
                }
            // clutter: anywhere, any orientation
            for (int k = 0; k < 3000; ++k)
            {
                pts.push_back(Point2f(rng.uniform(0.f, size.width - 1.f), rng.uniform(0.f, size.height - 1.f)));
                ori.push_back(rng.uniform(-(float)CV_PI, (float)CV_PI));
            }
            // mixed, so that each line's points come in an order of their own
            for (size_t i = pts.size(); i > 1; --i)
            {
                const size_t j = (size_t)rng.uniform(0, (int)i);
                std::swap(pts[i - 1], pts[j]);
                std::swap(ori[i - 1], ori[j]);
            }
            const std::string what = cv::format("%s, max_angle %g", cs.name, params.maxAngle);
            std::vector<HoughLine> first(lines.begin(), lines.begin() + std::min<size_t>(lines.size(), 64));
            expectSameAssociation(pts, ori, cs.model, first, params, what + ", 64 lines or fewer", 500);
            if (lines.size() > 64)
                expectSameAssociation(pts, ori, cs.model, lines, params, what + ", all lines", 500);
        }
}

} // namespace
} // namespace opencv_test
