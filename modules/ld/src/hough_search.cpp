// Coarse-to-fine search of p in the Hough space (params.fastSearch): the p of the grid that
// Algorithm 1's exhaustive loop would choose, found by scoring about a fifth of the grid in full
// and the coarse values on a quarter of the points.
#include "improved_hough.hpp"

namespace cv {
namespace ld {
namespace detail {

namespace {

/* The rules the constants keep; the measurements that chose them (exhaustive score curves of
hundreds of rendered scenes and building.png, ld_validate_search) are in doc/performance.md, "The
coarse-to-fine search of p".
 - The score curve (Figure 1): a peak is at least 0.3 wide in p but can stand 1.8 times above the
   grid values 0.1 on each side of it, so no bound on the score between two scored values holds;
   near its top the curve can dip by 0.1 and rise again, and for large p it flattens into a
   plateau where neighbours differ by under 1 %. Hence coarse values kCoarseStep apart, a climb
   with halving steps from the best coarse value, then every grid value within kNeighbourhood of
   the best and every neighbour of a value within kPlateau of it, until nothing changes.
 - A coarse pass cannot see a peak one grid value wide (an image of a few strong lines) nor rank a
   flat curve: an image with fewer than kMinPointsForCoarseSearch edge points (cheap to vote at
   every p) or a coarse relief (1 - lowest / highest coarse score) under kMinCoarseRelief is voted
   at every p.
 - The coarse pass only ranks its values, by the votes of every coarseSampleStep()-th point; the
   coarse values within kSampledMargin (kPlateau and the error of a sampled score) of the best by
   that score, scaled to the full one, are scored in full, so that the plateau rule reaches from
   them as from any scored value. */
const size_t kMinPointsForCoarseSearch = 25000;
const double kMinCoarseRelief = 0.15;
const double kCoarseStep = 0.5;     // in p
const double kNeighbourhood = 0.2;  // in p
const double kPlateau = 0.02;       // relative score
const double kSampledMargin = 0.05; // kPlateau and the error of a sampled score (see above)

//! Index of the largest score among the scored ones; the first on ties, as the exhaustive loop.
int bestScored(const std::vector<double>& scores)
{
    int best = -1;
    for (int i = 0; i < (int)scores.size(); ++i)
        if (!std::isnan(scores[i]) && (best < 0 || scores[i] > scores[best]))
            best = i;
    return best;
}

} // namespace

void coarseToFineSearch(const HoughInput& in, const std::vector<double>& grid, const EstimationParams& params,
                        std::vector<double>& scores,
                        const std::function<void(const std::vector<int>&)>& scoreGridIndices,
                        const std::function<std::vector<double>(const std::vector<int>&)>& coarseScores)
{
    const int count = (int)grid.size();
    const int stride = std::max(1, (int)std::lround(kCoarseStep / params.pStep));
    auto scored = [&](int i) { return !std::isnan(scores[i]); };
    // Scores the indices of @p want (in range, not yet scored), all in one batch.
    auto score = [&](std::vector<int> want) {
        std::vector<int> todo;
        for (int i : want)
            if (i >= 0 && i < count && !scored(i) && std::find(todo.begin(), todo.end(), i) == todo.end())
                todo.push_back(i);
        if (!todo.empty())
            scoreGridIndices(todo);
        return !todo.empty();
    };
    std::vector<int> all(count);
    for (int i = 0; i < count; ++i)
        all[i] = i;
    if (count <= 2 * stride + 1 || in.pts.size() < kMinPointsForCoarseSearch)
    {   // too few values for a coarse pass to save anything, or too few points to trust one
        score(all);
        return;
    }

    std::vector<int> coarse;
    for (int i = 0; i < count; i += stride)
        coarse.push_back(i);
    if (coarse.back() != count - 1)
        coarse.push_back(count - 1);
    const std::vector<double> sampled = coarseScores(coarse);

    double coarseBest = -std::numeric_limits<double>::infinity();
    double coarseWorst = std::numeric_limits<double>::infinity();
    for (double v : sampled)
    {
        coarseBest = std::max(coarseBest, v);
        coarseWorst = std::min(coarseWorst, v);
    }
    if (!(coarseBest > 0.0) || 1.0 - coarseWorst / coarseBest < kMinCoarseRelief)
    {   // a flat curve: its coarse maximum does not say where the peak is
        score(all);
        return;
    }

    // Climb from the best coarse value (the first on ties; climbing from a second coarse maximum
    // as well changes no p0: doc/performance.md): move to the better of c - h and c + h while it
    // beats c, then halve h.
    const size_t start = std::max_element(sampled.begin(), sampled.end()) - sampled.begin();
    int c = coarse[start];
    score({ c });
    for (int h = std::max(1, stride / 2);; h = std::max(1, h / 2))
    {
        for (;;)
        {
            score({ c - h, c + h });
            int next = c;
            for (int i : { c - h, c + h })
                if (i >= 0 && i < count && scores[i] > scores[next])
                    next = i;
            if (next == c)
                break;
            c = next;
        }
        if (h == 1)
            break;
    }

    /* The coarse values that may lie on the plateau of the best, scored in full so that the rule
    below reaches from them as it does from any scored value: the sampled scores, scaled by the
    ratio of full to sampled score where the climb started, within kSampledMargin of the best. */
    {
        const double scale = scores[coarse[start]] / sampled[start];
        const double best = scores[bestScored(scores)];
        std::vector<int> nearTop;
        for (size_t k = 0; k < coarse.size(); ++k)
            if (sampled[k] * scale >= (1.0 - kSampledMargin) * best)
                nearTop.push_back(coarse[k]);
        score(nearTop);
    }

    // The neighbourhood of the best and the plateau around it, until nothing new is scored.
    const int radius = std::max(1, (int)std::lround(kNeighbourhood / params.pStep));
    for (;;)
    {
        const int best = bestScored(scores);
        const double plateau = (1.0 - kPlateau) * scores[best];
        std::vector<int> want;
        for (int i = best - radius; i <= best + radius; ++i)
            want.push_back(i);
        for (int i = 0; i < count; ++i)
            if (scored(i) && scores[i] >= plateau)
            {
                want.push_back(i - 1);
                want.push_back(i + 1);
            }
        if (!score(want))
            break;
    }
}

bool nextSearchChunk(const std::vector<double>& grid, double best, const EstimationParams& params,
                     EstimationParams& chunk)
{
    if (grid.empty())
        return false;
    const double lo = grid.front(), hi = grid.back(), length = std::max(hi - lo, 10 * params.pStep);
    const double eps = 1e-9;
    chunk = params;
    if (best >= hi - eps && hi < kMaxSearchedP - eps)
    {
        chunk.pMin = hi + params.pStep;
        chunk.pMax = std::min(hi + length, kMaxSearchedP);
    }
    else if (best <= lo + eps && lo > kMinSearchedP + eps)
    {
        // The grid below keeps the spacing of the one above, ending one step under lo.
        const int steps = (int)std::floor((lo - kMinSearchedP) / params.pStep + eps);
        const int count = std::min(steps, (int)std::lround(length / params.pStep));
        if (count < 1)
            return false;
        chunk.pMin = lo - count * params.pStep;
        chunk.pMax = lo - params.pStep;
    }
    else
        return false;
    return chunk.pMax >= chunk.pMin - eps;
}

bool plateauChunkAbove(const std::vector<double>& grid, const std::vector<double>& scores, double best,
                       const EstimationParams& params, EstimationParams& chunk)
{
    if (grid.empty() || scores.size() != grid.size() || best >= grid.back() - 1e-9)
        return false;
    double bestScore = -std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < grid.size(); ++i)
        if (std::abs(grid[i] - best) < 1e-9 && std::isfinite(scores[i]))
            bestScore = scores[i];
    if (!std::isfinite(bestScore))
        return false;
    const double hi = grid.back();
    // The range asked for (params.pMax) only: once the search has grown it (its best at the end),
    // its top is where that rule put it, and a curve that still levels off far beyond is what
    // an image of noise makes (improved_hough.hpp gives the measurements).
    if (hi > params.pMax + 1e-9)
        return false;
    // A plateau, not a value that happens to be close: every value over the top kCoarseStep (the
    // search's resolution of the curve's shape) is within kPlateau of the best. The coarse-to-fine
    // search scores every neighbour of such a value, so a real plateau is scored to the top; an
    // unscored value there was not on it.
    for (size_t i = 0; i < grid.size(); ++i)
        if (grid[i] >= hi - kCoarseStep - 1e-9 && !(scores[i] >= (1.0 - kPlateau) * bestScore))
            return false;
    if (hi >= kMaxSearchedP - 1e-9)
        return false;
    chunk = params;
    chunk.pMin = hi + params.pStep;
    chunk.pMax = std::min(hi + std::max(hi - grid.front(), 10 * params.pStep), kMaxSearchedP);
    return chunk.pMax >= chunk.pMin - 1e-9;
}

bool searchChunkUpTo(const std::vector<double>& grid, double p, const EstimationParams& params,
                     EstimationParams& chunk)
{
    if (grid.empty())
        return false;
    chunk = params;
    chunk.pMin = grid.back() + params.pStep;
    const double pMax = std::min(p + kBeyondSearchedP, kMaxSearchedP);
    if (pMax < chunk.pMin - 1e-9)
        return false;
    // on the grid of the range below
    chunk.pMax = chunk.pMin + std::floor((pMax - chunk.pMin) / params.pStep + 1e-9) * params.pStep;
    return true;
}

void extendSearchTo(HoughResult& hough, const HoughInput& in, const EstimationParams& params, double p)
{
    EstimationParams chunk;
    if (searchChunkUpTo(hough.pValues, p, params, chunk))
        mergeSearchChunk(hough, houghDivisionLines(in, chunk));
    for (EstimationParams more; nextSearchChunk(hough.pValues, hough.p0, params, more);)
    {
        const double before = hough.p0;
        mergeSearchChunk(hough, houghDivisionLines(in, more));
        if (hough.p0 == before)
            break;
    }
}

void mergeSearchChunk(HoughResult& into, const HoughResult& more)
{
    if (more.pValues.empty())
        return;
    auto bestOf = [](const HoughResult& r) {
        double b = -std::numeric_limits<double>::infinity();
        for (size_t i = 0; i < r.scores.size(); ++i)
            if (std::abs(r.pValues[i] - r.p0) < 1e-12 && !std::isnan(r.scores[i]))
                b = r.scores[i];
        return b;
    };
    const bool better = bestOf(more) > bestOf(into);
    if (more.pValues.front() > into.pValues.back())
    {
        into.pValues.insert(into.pValues.end(), more.pValues.begin(), more.pValues.end());
        into.scores.insert(into.scores.end(), more.scores.begin(), more.scores.end());
        into.coarseScores.resize(into.pValues.size() - more.pValues.size(), std::numeric_limits<double>::quiet_NaN());
        into.coarseScores.insert(into.coarseScores.end(), more.coarseScores.begin(), more.coarseScores.end());
    }
    else
    {
        into.coarseScores.resize(into.pValues.size(), std::numeric_limits<double>::quiet_NaN());
        into.pValues.insert(into.pValues.begin(), more.pValues.begin(), more.pValues.end());
        into.scores.insert(into.scores.begin(), more.scores.begin(), more.scores.end());
        std::vector<double> c = more.coarseScores;
        c.resize(more.pValues.size(), std::numeric_limits<double>::quiet_NaN());
        into.coarseScores.insert(into.coarseScores.begin(), c.begin(), c.end());
    }
    if (better)
    {
        into.p0 = more.p0;
        into.lines = more.lines;
    }
}

} // namespace detail
} // namespace ld
} // namespace cv
