// Stage 2a of the method (§3, Algorithm 1): the improved Hough transform over (d, alpha, p).
#include "hough_accumulator.hpp"
#include "improved_hough.hpp"

#include <memory>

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

HoughInput::HoughInput(InputArray points, InputArray orientations, Size imageSize_, double searchRadius)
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
    rMax = searchRadius > 0 ? searchRadius : maxRadius(imageSize, center);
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
    return scoreAtP(in, p, params, *HoughAccumulator::create(geometry), lines, 0.f, false);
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

//! The scored grid index nearest to @p i (the lower one on ties), or -1 when none is scored.
int nearestScored(int i, const std::vector<double>& scores)
{
    int nearest = -1;
    for (int j = 0; j < (int)scores.size(); ++j)
        if (!std::isnan(scores[j]) && (nearest < 0 || std::abs(j - i) < std::abs(nearest - i)))
            nearest = j;
    return nearest;
}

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
    const int nearest = nearestScored(i, scores);
    if (nearest < 0 || (int)lines[nearest].size() < maxLines)
        return 0.f;
    const double distance = std::abs(grid[nearest] - grid[i]);
    const double factor = distance <= 0.15 ? 0.85 : distance <= 0.25 ? 0.7 : 0.6;
    return (float)(factor * lines[nearest].back().votes);
}

//! Edge points above which scoreIndices votes one p at a time (on every thread) instead of waves.
const size_t kMaxPointsForWaves = 62500;

/** Accumulators for the values of p voted at once (scoreIndices), one per thread, made as needed:
their buffers serve from one p to the next, and from one search to the next (keptPool). */
class AccumulatorPool
{
public:
    AccumulatorPool(double angleStepDeg, double distanceStep, double maxAngleDeg)
        : angleStepDeg_(angleStepDeg), distanceStep_(distanceStep), maxAngleDeg_(maxAngleDeg),
          geometry_(angleStepDeg, distanceStep, maxAngleDeg)
    {
    }
    bool serves(double angleStepDeg, double distanceStep, double maxAngleDeg) const
    {
        return angleStepDeg == angleStepDeg_ && distanceStep == distanceStep_ && maxAngleDeg == maxAngleDeg_;
    }
    detail::HoughAccumulator& operator[](size_t k)
    {
        while (pool_.size() <= k)
            pool_.push_back(detail::HoughAccumulator::create(geometry_));
        return *pool_[k];
    }

private:
    double angleStepDeg_, distanceStep_, maxAngleDeg_;
    detail::HoughGeometry geometry_; // the accumulators refer to it: it lives as long as they do
    std::vector<std::unique_ptr<detail::HoughAccumulator>> pool_;
};

/** The accumulators of this thread's last search, kept for its next one (a batch, a video's
frames, a benchmark's repetitions). Their buffers (the points sorted by angle, each worker's rows,
counts and bands) are hundreds of kilobytes each, a size glibc serves with fresh mappings, so
made anew for every search they cost a page fault per 4 kB touched: measured on building.png's
38 000 edge points, 680 faults (2.8 MB) and 2.8 ms of its 41 ms Hough stage per estimate, hidden
before only because stage 1 freed a larger buffer, which raises glibc's mapping threshold. A
search takes the pool out and puts it back when it ends, so that a search nested in another on
the same thread (none today) would make its own. Images with more than kMaxPointsForKeptPool edge
points (four times building.png's) release theirs, as stage 1 does its buffers above 32 MiB: the
pool grows with the points. */
thread_local std::unique_ptr<AccumulatorPool> keptPool;
const size_t kMaxPointsForKeptPool = 150000;

/** Scores the given indices of the p grid, each p with the threshold hint of the nearest p scored
before it. With several threads, the indices go in waves of one p per thread, each p voted on one
thread (the rows of a vote in one block after the other): one p a thread keeps every core busy to
the end of the wave, where a vote spread over the threads waits at every p for its slowest block
of rows and pays the hand-over of its stages. A wave takes the indices nearest to the values
scored before it, so that its hints are as good as one p after the other would give them (the
coarse pass's seven values: the middle one first, on every thread, then pairs outwards; a climb's
two neighbours of its centre together); with nothing scored yet, the middle index goes alone. The
scores and lines do not depend on the order, only the time does.

Above kMaxPointsForWaves edge points one p at a time on every thread is faster: two votes of a
large image at once fill the shared cache with two sets of sorted points (the 8 MP facade's Hough
stage 273 -> 252 ms without waves, the 1920x1080 one the same either way). */
void scoreIndices(const detail::HoughInput& in, const std::vector<double>& grid, const std::vector<int>& indices,
                  const EstimationParams& params, AccumulatorPool& accumulators, std::vector<double>& scores,
                  std::vector<std::vector<HoughLine>>& lines, const std::function<float(int)>& fallbackHint = nullptr)
{
    const int threads = in.centered.size() > kMaxPointsForWaves ? 1 : std::max(1, getNumThreads());
    std::vector<int> todo = indices;
    while (!todo.empty())
    {
        // Distance of each index to the nearest scored one (INT_MAX: none yet).
        std::vector<std::pair<int, int>> byDistance;
        for (int i : todo)
        {
            const int nearest = nearestScored(i, scores);
            byDistance.push_back({ nearest < 0 ? std::numeric_limits<int>::max() : std::abs(nearest - i), i });
        }
        std::vector<int> wave;
        if (byDistance[0].first == std::numeric_limits<int>::max() && todo.size() > 1)
        {
            std::vector<int> sorted = todo;
            std::sort(sorted.begin(), sorted.end());
            wave.push_back(sorted[sorted.size() / 2]);
        }
        else
        {
            std::stable_sort(byDistance.begin(), byDistance.end());
            for (size_t k = 0; k < byDistance.size() && (int)wave.size() < threads; ++k)
                wave.push_back(byDistance[k].second);
        }
        std::vector<float> hints(wave.size());
        for (size_t k = 0; k < wave.size(); ++k)
        {
            hints[k] = thresholdHint(wave[k], grid, scores, lines, params.maxLines);
            if (hints[k] <= 0.f && fallbackHint)
                hints[k] = fallbackHint(wave[k]);
        }
        std::vector<double> waveScores(wave.size());
        std::vector<std::vector<HoughLine>> waveLines(wave.size());
        for (size_t k = 0; k < wave.size(); ++k)
            accumulators[k];  // made here, not in the parallel loop
        auto vote = [&](size_t k) {
            waveScores[k] = detail::scoreAtP(in, grid[wave[k]], params, accumulators[k], waveLines[k], hints[k]);
        };
        if (wave.size() == 1)
            vote(0);
        else
            parallel_for_(Range(0, (int)wave.size()), [&](const Range& r) {
                for (int k = r.start; k < r.end; ++k)
                    vote((size_t)k);
            }, (double)wave.size());
        for (size_t k = 0; k < wave.size(); ++k)
        {
            scores[wave[k]] = waveScores[k];
            lines[wave[k]] = std::move(waveLines[k]);
            todo.erase(std::find(todo.begin(), todo.end(), wave[k]));
        }
    }
}

} // namespace

HoughResult houghDivisionLines(InputArray points, InputArray orientations, Size imageSize,
                               const EstimationParams& params)
{
    params.validate();
    return detail::houghDivisionLines(detail::HoughInput(points, orientations, imageSize), params);
}

HoughResult detail::houghDivisionLines(const HoughInput& in, const EstimationParams& params,
                                       std::vector<std::vector<HoughLine>>* linesPerP)
{
    HoughResult result;
    result.pValues = detail::pGrid(params);
    const int count = (int)result.pValues.size();
    result.scores.assign(count, std::numeric_limits<double>::quiet_NaN());
    std::vector<std::vector<HoughLine>> lines(count);

    std::vector<int> all(count);
    for (int i = 0; i < count; ++i)
        all[i] = i;
    std::unique_ptr<AccumulatorPool> pool = std::move(keptPool);
    if (!pool || !pool->serves(params.angleStep, params.distanceStep, params.maxAngle))
        pool.reset(new AccumulatorPool(params.angleStep, params.distanceStep, params.maxAngle));
    AccumulatorPool& acc = *pool;
    std::vector<double> sampleScoresOut(count, std::numeric_limits<double>::quiet_NaN());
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
            in, result.pValues, params, result.scores,
            [&](const std::vector<int>& idx) {
                /* The first p scored in full has no full neighbour for a hint; the sampled N-th
                line's votes, scaled to all the points, give one. A line of n points has about
                n / step in the sample, and so about that share of its votes: 0.75 of that scaled
                estimate (0.64 of it with the 0.85 of a hint at the same p) leaves room for the
                sample's noise (0.65 and 0.85 instead: the same total time over the validation's
                first 200 scenes). Measured on building.png: its first full p 7.0 -> 4.2 ms. */
                scoreIndices(in, result.pValues, idx, params, acc, result.scores, lines, [&](int i) {
                    return 0.75f * sampleStep *
                           thresholdHint(i, result.pValues, sampleScores, sampleLines, params.maxLines);
                });
            },
            [&](const std::vector<int>& idx) {
                scoreIndices(sample, result.pValues, idx, params, acc, sampleScores, sampleLines);
                std::vector<double> out;
                for (int i : idx)
                {
                    out.push_back(sampleScores[i]);
                    sampleScoresOut[i] = sampleScores[i];
                }
                return out;
            });
    }

    // The coarse pass's scores, scaled to the full ones where both are known (their median ratio).
    result.coarseScores.assign(count, std::numeric_limits<double>::quiet_NaN());
    if (params.fastSearch)
    {
        std::vector<double> ratio;
        for (int i = 0; i < count; ++i)
            if (!std::isnan(result.scores[i]) && !std::isnan(sampleScoresOut[i]) && sampleScoresOut[i] > 0)
                ratio.push_back(result.scores[i] / sampleScoresOut[i]);
        if (!ratio.empty())
        {
            std::nth_element(ratio.begin(), ratio.begin() + ratio.size() / 2, ratio.end());
            for (int i = 0; i < count; ++i)
                if (!std::isnan(sampleScoresOut[i]))
                    result.coarseScores[i] = sampleScoresOut[i] * ratio[ratio.size() / 2];
        }
    }
    if (in.centered.size() <= kMaxPointsForKeptPool)
        keptPool = std::move(pool);

    // p0: the largest score; the first one on ties, as Algorithm 1's strict '>' does.
    int best = -1;
    for (int i = 0; i < count; ++i)
        if (!std::isnan(result.scores[i]) && (best < 0 || result.scores[i] > result.scores[best]))
            best = i;
    result.p0 = result.pValues[best];
    result.lines = lines[best];
    if (linesPerP)
        *linesPerP = std::move(lines);
    return result;
}

} // namespace ld
} // namespace cv
