// Stage 2a of the method (§3, Algorithm 1): the improved Hough transform over (d, alpha, p).
#include "hough_accumulator.hpp"
#include "improved_hough.hpp"


namespace cv {
namespace ld {

namespace detail {

std::vector<double> pGrid(const EstimationParams& params)
{
    // p_min + n delta_p for n = 0 .. (p_max - p_min) / delta_p (Equation 9); the epsilon keeps
    // p_max itself when the division is not exact in binary.
    const int count = (int)std::floor((params.pMax - params.pMin) / params.pStep + 1e-9) + 1;
    std::vector<double> grid(count);
    for (int n = 0; n < count; ++n)
        grid[n] = params.pMin + n * params.pStep;
    return grid;
}

HoughInput::HoughInput(InputArray points, InputArray orientations, Size imageSize_)
    : imageSize(imageSize_)
{
    checkImageSize(imageSize, "imageSize");
    pts = readPoints(points, "points");
    angles = readScalars(orientations, "orientations");
    if (pts.size() != angles.size())
        CV_Error_(Error::StsUnmatchedSizes, ("points (%d) and orientations (%d) must have the same length",
                                             (int)pts.size(), (int)angles.size()));
    for (size_t i = 0; i < pts.size(); ++i)
        if (!std::isfinite(pts[i].x) || !std::isfinite(pts[i].y) || !std::isfinite(angles[i]))
            CV_Error_(Error::StsBadArg, ("point %d or its orientation is not finite", (int)i));
    center = imageCenter(imageSize);
    rMax = maxRadius(imageSize, center);
    centered = centerEdges(pts, angles, center);
}

HoughInput HoughInput::everyNthPoint(int step) const
{
    // Only what the vote reads: the geometry and the centred points (pts and angles stay empty).
    HoughInput out;
    out.imageSize = imageSize;
    out.center = center;
    out.rMax = rMax;
    const size_t n = centered.size();
    const size_t m = (n + step - 1) / step;
    out.centered.ux.resize(m);
    out.centered.uy.resize(m);
    out.centered.nx.resize(m);
    out.centered.ny.resize(m);
    for (size_t i = 0, k = 0; i < n; i += step, ++k)
    {
        out.centered.ux[k] = centered.ux[i];
        out.centered.uy[k] = centered.uy[i];
        out.centered.nx[k] = centered.nx[i];
        out.centered.ny[k] = centered.ny[i];
    }
    return out;
}

double scoreAtP(const HoughInput& in, double p, const EstimationParams& params, HoughAccumulator& acc,
                std::vector<HoughLine>& lines, float thresholdHint, bool preview)
{
    const DivisionModel model = DivisionModel::fromPWithCenter(p, in.center, in.rMax);
    std::vector<HoughPeak> peaks;
    const double score = acc.vote(in.centered, model.k1, params.maxLines, params.minAngleSep, params.minDistanceSep, peaks,
                                  thresholdHint, preview);
    lines.clear();
    for (const HoughPeak& pk : peaks)
    {
        HoughLine l;
        l.angle = acc.angleOfRow(pk.row);
        // The plane measures d from the distortion centre; report it in image coordinates.
        l.distance = acc.distanceOfCell(pk.cell) - (std::cos(l.angle) * in.center.x + std::sin(l.angle) * in.center.y);
        l.votes = pk.votes;
        lines.push_back(l);
    }
    return score;
}

double scoreAtP(const HoughInput& in, double p, const EstimationParams& params, std::vector<HoughLine>& lines)
{
    const HoughGeometry geometry(params.angleStep, params.distanceStep, params.maxAngle);
    HoughAccumulator acc(geometry);
    return scoreAtP(in, p, params, acc, lines, 0.f, false);
}

} // namespace detail

double houghScoreAtP(InputArray points, InputArray orientations, Size imageSize, double p,
                     const EstimationParams& params, std::vector<HoughLine>& lines)
{
    params.validate();
    detail::HoughInput in(points, orientations, imageSize);
    return detail::scoreAtP(in, p, params, lines);
}

namespace {

/* The votes of the N-th line at the nearest scored p, scaled by how far it is: a threshold the N-th
line of grid index i very likely passes (HoughAccumulator::vote). It changes little over 0.1 of p
(building.png: 60 to 63 over the whole grid) but up to 1.7 times over 0.5 near a sharp optimum
(a rendered 24 MP facade: 746, then 451 at 1.5 of p further); 0 when no neighbour has N lines.
A hint too high costs a second vote at half of it, too low exact votes that a higher one skips
(prepareGroup keeps fewer points): 0.8 and 0.6 measured best among 0.45 to 0.95 on building.png
and rendered 0.76 to 8 MP scenes (0.45 and 0.3 before the row groups: 25 % slower with them).
Since the sampled coarse pass the climb's first full neighbours are often 0.2 away, where a sharp
peak's N-th line falls by more than a fifth (the 1920x1080 benchmark facade: 434 at p = 1.2, 338
at 1.4, a second vote costing 11 ms), so 0.85 at 0.1 and 0.7 at 0.2: the default search over
ld_validate_search's first 100 large and 100 small scenes 5525 + 4645 -> 5415 + 4562 ms, the
benchmark facade's Hough stage 117 -> 103 ms, building.png 53.9 -> 52.5 ms. */
float thresholdHint(int i, const std::vector<double>& grid, const std::vector<double>& scores,
                    const std::vector<std::vector<HoughLine>>& lines, int maxLines)
{
    int nearest = -1;
    for (int j = 0; j < (int)grid.size(); ++j)
        if (!std::isnan(scores[j]) && (nearest < 0 || std::abs(j - i) < std::abs(nearest - i)))
            nearest = j;
    if (nearest < 0 || (int)lines[nearest].size() < maxLines)
        return 0.f;
    const double distance = std::abs(grid[nearest] - grid[i]);
    const double factor = distance <= 0.15 ? 0.85 : distance <= 0.25 ? 0.7 : 0.6;
    return (float)(factor * lines[nearest].back().votes);
}

/** Scores the given indices of the p grid, one p after the other: each vote spreads its rows over
the threads (HoughAccumulator), which balances the load whatever the number of p (the cost of a
p grows with p), lets one accumulator's buffers serve every p, and gives each p the threshold
hint of the nearest p scored before it. */
void scoreIndices(const detail::HoughInput& in, const std::vector<double>& grid, const std::vector<int>& indices,
                  const EstimationParams& params, detail::HoughAccumulator& acc, std::vector<double>& scores,
                  std::vector<std::vector<HoughLine>>& lines, const std::function<float(int)>& fallbackHint = nullptr)
{
    for (int i : indices)
    {
        float hint = thresholdHint(i, grid, scores, lines, params.maxLines);
        if (hint <= 0.f && fallbackHint)
            hint = fallbackHint(i);
        scores[i] = detail::scoreAtP(in, grid[i], params, acc, lines[i], hint);
    }
}

} // namespace

HoughResult houghDivisionLines(InputArray points, InputArray orientations, Size imageSize,
                               const EstimationParams& params)
{
    params.validate();
    detail::HoughInput in(points, orientations, imageSize);
    HoughResult result;
    result.pValues = detail::pGrid(params);
    const int count = (int)result.pValues.size();
    result.scores.assign(count, std::numeric_limits<double>::quiet_NaN());
    std::vector<std::vector<HoughLine>> lines(count);

    std::vector<int> all(count);
    for (int i = 0; i < count; ++i)
        all[i] = i;
    const detail::HoughGeometry geometry(params.angleStep, params.distanceStep, params.maxAngle);
    detail::HoughAccumulator acc(geometry);
    if (!params.fastSearch)
        scoreIndices(in, result.pValues, all, params, acc, result.scores, lines);
    else
    {
        // The coarse pass's scores, of a quarter of the points or fewer, with hints of their own.
        const int sampleStep = detail::coarseSampleStep(in.centered.size());
        const detail::HoughInput sample = in.everyNthPoint(sampleStep);
        std::vector<double> sampleScores(count, std::numeric_limits<double>::quiet_NaN());
        std::vector<std::vector<HoughLine>> sampleLines(count);
        detail::coarseToFineSearch(
            in, result.pValues, params, result.scores, lines,
            [&](const std::vector<int>& idx) {
                /* The first p scored in full has no full neighbour for a hint; the sampled N-th
                line's votes, scaled to all the points, give one. A line of n points has about
                n / step in the sample, and so about that share of its votes: 0.75 of that scaled
                estimate (0.6 of it with the 0.8 of a hint at the same p) leaves room for the
                sample's noise. Measured on building.png: its first full p 7.0 -> 4.2 ms. */
                scoreIndices(in, result.pValues, idx, params, acc, result.scores, lines, [&](int i) {
                    return 0.75f * sampleStep *
                           thresholdHint(i, result.pValues, sampleScores, sampleLines, params.maxLines);
                });
            },
            [&](const std::vector<int>& idx) {
                scoreIndices(sample, result.pValues, idx, params, acc, sampleScores, sampleLines);
                std::vector<double> out;
                for (int i : idx)
                    out.push_back(sampleScores[i]);
                return out;
            });
    }

    // p0: the largest score; the first one on ties, as Algorithm 1's strict '>' does.
    int best = -1;
    for (int i = 0; i < count; ++i)
        if (!std::isnan(result.scores[i]) && (best < 0 || result.scores[i] > result.scores[best]))
            best = i;
    result.p0 = result.pValues[best];
    result.lines = lines[best];
    return result;
}

} // namespace ld
} // namespace cv
