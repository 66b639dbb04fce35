// Voting plane of the improved Hough transform (Algorithm 1 of the paper) for one value of p.
#include "hough_accumulator.hpp"

namespace cv {
namespace ld {
namespace detail {

HoughAccumulator::HoughAccumulator(double angleStepDeg, double distanceStep, double maxAngleDeg)
    : angleStep_(angleStepDeg * CV_PI / 180.0), distanceStep_(distanceStep), maxAngle_(maxAngleDeg * CV_PI / 180.0)
{
    rows_ = std::max(1, (int)std::lround(180.0 / angleStepDeg));
    // Re-derive the step so the rows tile [0, pi) exactly and the wrap to row 0 is seamless.
    angleStep_ = CV_PI / rows_;
    bandBins_ = (int)std::ceil(maxAngle_ / angleStep_) + 1;
    cosTable_.resize(rows_);
    sinTable_.resize(rows_);
    for (int r = 0; r < rows_; ++r)
    {
        cosTable_[r] = (float)std::cos(r * angleStep_);
        sinTable_[r] = (float)std::sin(r * angleStep_);
    }
}

void HoughAccumulator::sortByAngle(const CorrectedEdges& edges)
{
    const size_t n = edges.size();
    std::vector<int> bin(n);
    binStart_.assign(rows_ + 1, 0);
    for (size_t i = 0; i < n; ++i)
    {
        int b = (int)(edges.angle[i] / angleStep_ + 0.5);
        if (b >= rows_)
            b -= rows_;
        bin[i] = b;
        ++binStart_[b + 1];
    }
    for (int b = 0; b < rows_; ++b)
        binStart_[b + 1] += binStart_[b];
    sx_.resize(n);
    sy_.resize(n);
    sangle_.resize(n);
    std::vector<int> fill(binStart_.begin(), binStart_.end() - 1);
    for (size_t i = 0; i < n; ++i)
    {
        const int k = fill[bin[i]]++;
        sx_[k] = edges.x[i];
        sy_[k] = edges.y[i];
        sangle_[k] = edges.angle[i];
    }
}

void HoughAccumulator::voteRow(int row, float* plane, int& lo, int& hi) const
{
    const float c = cosTable_[row], s = sinTable_[row];
    const float beta = (float)(row * angleStep_);
    const float maxAngle = (float)maxAngle_ + 1e-6f;
    const float halfPi = (float)(CV_PI / 2), pi = (float)CV_PI;
    const float invStep = (float)(1.0 / distanceStep_);
    const float step = (float)distanceStep_;
    const float offset = (float)halfCells_;
    for (int db = -bandBins_; db <= bandBins_; ++db)
    {
        int b = row + db;
        if (b < 0) b += rows_;
        if (b >= rows_) b -= rows_;
        for (int k = binStart_[b], end = binStart_[b + 1]; k < end; ++k)
        {
            float diff = sangle_[k] - beta;
            if (diff > halfPi) diff -= pi;
            if (diff < -halfPi) diff += pi;
            if (std::abs(diff) > maxAngle)
                continue;
            // Line cos(beta) x + sin(beta) y + d = 0 through the point: d = -(c x + s y).
            const float cellPos = -(c * sx_[k] + s * sy_[k]) * invStep + offset;
            const int d0 = (int)std::floor(cellPos);
            const float frac = cellPos - d0;
            // Algorithm 1 votes for the cells floor(d) - 2 ... floor(d) + 2 with weight
            // 1 / (1 + distance from the point to the cell's line).
            float* cell = plane + d0;
            cell[-2] += 1.f / (1.f + (2.f + frac) * step);
            cell[-1] += 1.f / (1.f + (1.f + frac) * step);
            cell[0] += 1.f / (1.f + frac * step);
            cell[1] += 1.f / (1.f + (1.f - frac) * step);
            cell[2] += 1.f / (1.f + (2.f - frac) * step);
            lo = std::min(lo, d0 - 2);
            hi = std::max(hi, d0 + 2);
        }
    }
}

void HoughAccumulator::collectPeaks(int row, const float* prev, bool prevFlipped, const float* cur, const float* next,
                                    bool nextFlipped, int lo, int hi)
{
    const int last = cells_ - 1;
    for (int i = std::max(lo, 1); i <= std::min(hi, last - 1); ++i)
    {
        const float v = cur[i];
        if (v <= 0.f || v < cur[i - 1] || v < cur[i + 1])
            continue;
        const int ip = prevFlipped ? last - i : i;
        if (v < prev[ip - 1] || v < prev[ip] || v < prev[ip + 1])
            continue;
        const int in = nextFlipped ? last - i : i;
        if (v < next[in - 1] || v < next[in] || v < next[in + 1])
            continue;
        peaks_.push_back(HoughPeak{ v, row, i });
    }
}

std::vector<HoughPeak> HoughAccumulator::selectLines(int maxLines, double minAngleSepDeg, double minDistanceSep)
{
    auto stronger = [](const HoughPeak& a, const HoughPeak& b) {
        if (a.votes != b.votes) return a.votes > b.votes;
        if (a.row != b.row) return a.row < b.row;
        return a.cell < b.cell;
    };
    const double sepRows = minAngleSepDeg * CV_PI / 180.0 / angleStep_ - 1e-9;
    const double sepCells = minDistanceSep / distanceStep_ - 1e-9;
    const int last = cells_ - 1;
    auto separated = [&](const HoughPeak& a, const HoughPeak& b) {
        int drow = std::abs(a.row - b.row);
        int dcell;
        if (2 * drow > rows_)
        {   // across the wrap: (alpha + pi, d) is (alpha, -d)
            drow = rows_ - drow;
            dcell = std::abs(a.cell - (last - b.cell));
        }
        else
            dcell = std::abs(a.cell - b.cell);
        return !(drow < sepRows && dcell < sepCells);
    };

    std::vector<HoughPeak> chosen;
    // Greedy selection needs the peaks in decreasing order, but rarely more than the first few
    // hundred: sort a prefix, and the rest only if the prefix runs out.
    size_t sorted = 0;
    size_t next = 0;
    while ((int)chosen.size() < maxLines && next < peaks_.size())
    {
        if (next == sorted)
        {
            const size_t chunk = std::max<size_t>(1024, (size_t)maxLines * 64);
            const size_t end = std::min(peaks_.size(), sorted + chunk);
            std::nth_element(peaks_.begin() + sorted, peaks_.begin() + (end - 1), peaks_.end(), stronger);
            std::sort(peaks_.begin() + sorted, peaks_.begin() + end, stronger);
            sorted = end;
        }
        const HoughPeak& cand = peaks_[next++];
        bool ok = true;
        for (const HoughPeak& c : chosen)
            if (!separated(cand, c)) { ok = false; break; }
        if (ok)
            chosen.push_back(cand);
    }
    return chosen;
}

double HoughAccumulator::vote(const CorrectedEdges& edges, int maxLines, double minAngleSepDeg, double minDistanceSep,
                              std::vector<HoughPeak>& lines)
{
    lines.clear();
    peaks_.clear();
    if (edges.size() == 0)
        return 0.0;
    sortByAngle(edges);
    halfCells_ = (int)std::ceil(edges.maxRadius / distanceStep_) + 4;
    cells_ = 2 * halfCells_ + 1;

    // Rolling window of three rows. The sequence of voted rows is last, 0, 1, ..., last, 0 so that
    // rows 0 and last see their wrapped neighbours; voting two rows twice costs 2 / rows extra.
    std::vector<float> storage(3 * (size_t)cells_, 0.f);
    float* buf[3] = { storage.data(), storage.data() + cells_, storage.data() + 2 * cells_ };
    int lo[3], hi[3];
    auto voteInto = [&](int slot, int row) {
        lo[slot] = cells_;
        hi[slot] = -1;
        voteRow(row, buf[slot], lo[slot], hi[slot]);
    };
    auto clearSlot = [&](int slot) {
        if (hi[slot] >= lo[slot])
            std::fill(buf[slot] + lo[slot], buf[slot] + hi[slot] + 1, 0.f);
    };
    const int last = rows_ - 1;
    voteInto(0, last);          // row -1
    voteInto(1, 0);             // row 0
    for (int row = 0; row <= last; ++row)
    {
        const int prevSlot = (row + 0) % 3, curSlot = (row + 1) % 3, nextSlot = (row + 2) % 3;
        const bool wrapNext = row == last;
        voteInto(nextSlot, wrapNext ? 0 : row + 1);
        if (rows_ == 1)
            collectPeaks(row, buf[curSlot], false, buf[curSlot], buf[curSlot], false, lo[curSlot], hi[curSlot]);
        else
            collectPeaks(row, buf[prevSlot], row == 0, buf[curSlot], buf[nextSlot], wrapNext, lo[curSlot], hi[curSlot]);
        clearSlot(prevSlot);
    }
    lines = selectLines(maxLines, minAngleSepDeg, minDistanceSep);
    double score = 0.0;
    for (const HoughPeak& l : lines)
        score += l.votes;
    return score;
}

} // namespace detail
} // namespace ld
} // namespace cv
