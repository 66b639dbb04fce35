// Stage 2b (end of §3 and start of §4): which edge points belong to each detected line.
#include "improved_hough.hpp"

namespace cv {
namespace ld {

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
        result.push_back(std::move(dl));
    }
    return result;
}

} // namespace ld
} // namespace cv
