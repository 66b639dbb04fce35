// The row kernels of the Hough voting plane (Algorithm 1 of the paper): one angle row voted
// exactly or bounded by a threshold, and the scan of a row for its local maxima. With the group
// bound (hough_group_kernel.cpp), the only part of the Hough stage compiled for each instruction
// set: here for the baseline (namespace detail::baseline), and again by hough_kernels_sse41.cpp
// for SSE4.1 (detail::sse41; see hough_kernels_variant.hpp). What drives them is compiled once:
// the correction and the sort (hough_correction.cpp), the plane walk and its scheduling
// (hough_accumulator.cpp), peaks and lines (hough_peaks.cpp), thresholds and second votes
// (hough_vote_policy.cpp).
#include "hough_kernels_variant.hpp"

namespace cv {
namespace ld {
namespace detail {
namespace LD_SIMD_NAMESPACE {

namespace {

using Worker = HoughWorker;

//! The votes of one row over one p's sorted points (HoughKernels::voteRow).
class RowKernels
{
public:
    RowKernels(const HoughGeometry& g, const SortedEdges& e)
        : g_(g), e_(e), halfCells_(e.halfCells), cells_(e.cells), binStart_(e.binStart), sx_(e.x), sy_(e.y),
          sangle_(e.angle)
    {
    }
    void voteRow(Worker& w, int row, float* plane, int& lo, int& hi) const;

private:
    struct RowBand;       // the band of one row: which points, where along the row
    struct RowBandLanes;  // the same four points at a time
    RowBand rowBand(int row) const;
    template <typename Sink>
    static void scanBand(const float* sx, const float* sy, const float* sa, int begin, int end, const RowBand& band,
                         Sink& sink, int& lo, int& hi);
    void voteRange(const float* sx, const float* sy, const float* sa, int begin, int end, const RowBand& band,
                   float* plane, int& lo, int& hi) const;
    template <typename Count>
    int locateRange(Worker& w, Count* counts, const float* sx, const float* sy, const float* sa, int begin, int end,
                    const RowBand& band, int m, int& lo, int& hi) const;
    void boundedVote(Worker& w, const float* sx, const float* sy, const float* sa, const int (*runs)[2], int nruns,
                     const RowBand& band, float* plane, int& lo, int& hi) const;
    template <typename Count>
    void markHot(Worker& w, Count* counts, int lo, int hi, int pairs) const;
    void voteHot(Worker& w, int pairs, float* plane) const;
    int deadCell() const { return e_.deadCell(); }

    const HoughGeometry& g_;
    const SortedEdges& e_;
    const int halfCells_, cells_;
    const std::vector<int>& binStart_;
    const std::vector<float>&sx_, &sy_, &sangle_;
};

/* What voteRange and locateRange share: which sorted points lie in the band of the row of angle
beta, and where they fall along the row, in cells. Both take them from here, so that the bounded
vote locates exactly the points and positions the full vote votes. */
struct RowKernels::RowBand
{
    float c, s, beta;
    float maxAngle;   // with a margin of 1e-6 for the rounding of the angles
    float invStep, offset;
    bool wraps;       // the band reaches an end of [0, pi), where angle differences wrap

    bool contains(float angle) const
    {
        const float halfPi = (float)(CV_PI / 2), pi = (float)CV_PI;
        float diff = angle - beta;
        if (diff > halfPi) diff -= pi;
        if (diff < -halfPi) diff += pi;
        return std::abs(diff) <= maxAngle;
    }
    // Line cos(beta) x + sin(beta) y + d = 0 through the point: d = -(c x + s y).
    float cellPos(float x, float y) const { return -(c * x + s * y) * invStep + offset; }
    //! The nearest cell of the point (x, y), its position within it (frac), and [lo, hi] widened
    //! to the cells it votes for: what the full vote and the bounded one both locate.
    int locate(float x, float y, float& frac, int& lo, int& hi) const
    {
        const float pos = cellPos(x, y);
        const int d0 = (int)std::floor(pos);
        frac = pos - d0;
        lo = std::min(lo, d0 - 2);
        hi = std::max(hi, d0 + 2);
        return d0;
    }
};

#if CV_SIMD128
//! RowBand four points at a time, with the same float operations.
struct RowKernels::RowBandLanes
{
    explicit RowBandLanes(const RowBand& b)
        : vc(v_setall_f32(b.c)), vs(v_setall_f32(b.s)), vbeta(v_setall_f32(b.beta)),
          vmaxAngle(v_setall_f32(b.maxAngle)), vhalfPi(v_setall_f32((float)(CV_PI / 2))),
          vpi(v_setall_f32((float)CV_PI)), vinvStep(v_setall_f32(b.invStep)), voffset(v_setall_f32(b.offset)),
          zero(v_setzero_f32()), lane(0, 1, 2, 3), wraps(b.wraps)
    {
    }
    //! All-ones lanes for the points k ... k + 3 (below end) in the band.
    v_float32x4 inside(const float* sa, int k, int end) const
    {
        v_float32x4 diff = v_load(sa + k) - vbeta;
        // Away from the ends of [0, pi) no angle difference of the band exceeds pi/2, and the
        // wrapping of the scalar path is the identity: skipped, the result is the same.
        if (wraps)
        {
            diff = v_select(diff > vhalfPi, diff - vpi, diff);
            diff = v_select(diff < zero - vhalfPi, diff + vpi, diff);
        }
        v_float32x4 in = v_abs(diff) <= vmaxAngle;
        if (k + 4 > end)
            in = in & v_reinterpret_as_f32(v_setall_s32(end - k) > lane);
        return in;
    }
    v_float32x4 cellPos(const float* sx, const float* sy, int k) const
    {
        return (zero - (vc * v_load(sx + k) + vs * v_load(sy + k))) * vinvStep + voffset;
    }
    //! RowBand::locate for the lanes of @p inside; vlo and vhi hold their least and greatest
    //! nearest cells.
    v_int32x4 locate(const float* sx, const float* sy, int k, const v_float32x4& inside, v_float32x4& frac,
                     v_int32x4& vlo, v_int32x4& vhi) const
    {
        const v_float32x4 pos = cellPos(sx, sy, k);
        const v_int32x4 d0 = v_floor(pos);
        frac = pos - v_cvt_f32(d0);
        const v_int32x4 in = v_reinterpret_as_s32(inside);
        vlo = v_min(vlo, v_select(in, d0, vlo));
        vhi = v_max(vhi, v_select(in, d0, vhi));
        return d0;
    }
    v_float32x4 vc, vs, vbeta, vmaxAngle, vhalfPi, vpi, vinvStep, voffset, zero;
    v_int32x4 lane;
    bool wraps;
};
#endif

/* The votes of Algorithm 1 for a point whose nearest cell is d0 and whose position within it is
frac: the cells d0 - 2 ... d0 + 2, each with weight 1 / (1 + distance from the point to the cell's
line). The one vote path of the plane: the full vote (voteRange) and the bounded one (voteHot)
both vote through it, so that a cell the bounded vote keeps receives the full vote's additions bit
for bit. Scalar and four points at a time with the same float operations in the same order (no
fused multiply-add), the points in order, so the plane is the same whichever path runs.

The five additions of a point stay scalar: merged into a 4-wide load/add/store at an arbitrary
cell they overlap the previous point's store without matching it, which stalls store-to-load
forwarding (what the other layouts cost: doc/performance.md, "The Hough core's measurements"). */
#if defined(__GNUC__) && !defined(__clang__)
#define LD_NO_SLP_VECTORIZE __attribute__((optimize("no-tree-slp-vectorize")))
#else
#define LD_NO_SLP_VECTORIZE
#endif
struct PointVotes
{
    explicit PointVotes(float distanceStep)
        : step(distanceStep)
#if CV_SIMD128
          , vstep(v_setall_f32(distanceStep)), vone(v_setall_f32(1.f)), vtwo(v_setall_f32(2.f))
#endif
    {
    }
    LD_NO_SLP_VECTORIZE void point(float* plane, int d0, float frac) const
    {
        float* cell = plane + d0;
        cell[-2] += 1.f / (1.f + (2.f + frac) * step);
        cell[-1] += 1.f / (1.f + (1.f + frac) * step);
        cell[0] += 1.f / (1.f + frac * step);
        cell[1] += 1.f / (1.f + (1.f - frac) * step);
        cell[2] += 1.f / (1.f + (2.f - frac) * step);
    }
#if CV_SIMD128
    //! The points of lanes j with bit j of @p bits set (not 0), in lane order: nearest cells d0[j].
    LD_NO_SLP_VECTORIZE void lanes(float* plane, const int* d0, const v_float32x4& frac, int bits) const
    {
        alignas(16) float w[5][4];
        v_store_aligned(w[0], vone / (vone + (vtwo + frac) * vstep));
        v_store_aligned(w[1], vone / (vone + (vone + frac) * vstep));
        v_store_aligned(w[2], vone / (vone + frac * vstep));
        v_store_aligned(w[3], vone / (vone + (vone - frac) * vstep));
        v_store_aligned(w[4], vone / (vone + (vtwo - frac) * vstep));
        auto add = [&](int j) {
            float* cell = plane + d0[j];
            cell[-2] += w[0][j];
            cell[-1] += w[1][j];
            cell[0] += w[2][j];
            cell[1] += w[3][j];
            cell[2] += w[4][j];
        };
        if (bits == 15)
        {   // the common case, without the bit scan
            add(0);
            add(1);
            add(2);
            add(3);
            return;
        }
        for (; bits; bits &= bits - 1)
            add(trailingZeros32((unsigned)bits));
    }
#endif
    float step;
#if CV_SIMD128
    v_float32x4 vstep, vone, vtwo;
#endif
};

RowKernels::RowBand RowKernels::rowBand(int row) const
{
    RowBand b;
    b.c = g_.cosTable[row];
    b.s = g_.sinTable[row];
    b.beta = (float)(row * g_.angleStep);
    b.maxAngle = (float)g_.maxAngle + 1e-6f;
    b.invStep = (float)(1.0 / g_.distanceStep);
    b.offset = (float)halfCells_;
    b.wraps = b.beta - (float)((g_.bandBins + 1) * g_.angleStep) < 0.f ||
              b.beta + (float)((g_.bandBins + 1) * g_.angleStep) > (float)CV_PI;
    return b;
}

/* The points of the band among the sorted points [begin, end), in point order, each located by
RowBand::locate, [lo, hi] widened to the cells they vote for: four at a time,
sink.lanes(inside, bits, d0, frac) with the lanes of the band in inside and bits, then one at a
time, sink.point(d0, frac). What the full vote (voteRange) and the bounded one's first pass
(locateRange) both walk. */
template <typename Sink>
LD_NO_SLP_VECTORIZE
void RowKernels::scanBand(const float* sx, const float* sy, const float* sa, int begin, int end, const RowBand& band,
                          Sink& sink, int& loOut, int& hiOut)
{
    int lo = loOut, hi = hiOut;
    int k = begin;
#if CV_SIMD128
    const RowBandLanes lanes(band);
    v_int32x4 vlo = v_setall_s32(lo + 2), vhi = v_setall_s32(hi - 2);
    for (; k < end; k += 4)
    {
        const v_float32x4 inside = lanes.inside(sa, k, end);
        const int bits = v_signmask(inside);
        if (!bits)
            continue;
        v_float32x4 frac;
        const v_int32x4 d0 = lanes.locate(sx, sy, k, inside, frac, vlo, vhi);
        sink.lanes(inside, bits, d0, frac);
    }
    lo = v_reduce_min(vlo) - 2;
    hi = v_reduce_max(vhi) + 2;
#endif
    for (; k < end; ++k)
    {
        if (!band.contains(sa[k]))
            continue;
        float frac;
        const int d0 = band.locate(sx[k], sy[k], frac, lo, hi);
        sink.point(d0, frac);
    }
    loOut = lo;
    hiOut = hi;
}

//! scanBand's sink of the full vote: every point votes (PointVotes).
struct FullVote
{
    FullVote(float distanceStep, float* plane_) : votes(distanceStep), plane(plane_) {}
    const PointVotes votes;
    float* plane;
#if CV_SIMD128
    alignas(16) int d0s[4];
    LD_NO_SLP_VECTORIZE void lanes(const v_float32x4&, int bits, const v_int32x4& d0, const v_float32x4& frac)
    {
        v_store_aligned(d0s, d0);
        votes.lanes(plane, d0s, frac, bits);
    }
#endif
    LD_NO_SLP_VECTORIZE void point(int d0, float frac) { votes.point(plane, d0, frac); }
};

/* The votes of the sorted points [begin, end) for the row of angle beta. */
void RowKernels::voteRange(const float* sx, const float* sy, const float* sa, int begin, int end,
                           const RowBand& band, float* plane, int& lo, int& hi) const
{
    FullVote sink((float)g_.distanceStep, plane);
    scanBand(sx, sy, sa, begin, end, band, sink, lo, hi);
}

/* scanBand's sink of stage A of the bounded vote: the cell and position within it of every point
of the band, stored in point order from m on, and the count of points per nearest cell. A lane
outside the band stores the dead cell and adds 0 to its count. */
template <typename Count>
struct LocatePoints
{
    int* pd;
    float* pf;
    Count* counts;
    int m;
#if CV_SIMD128
    v_int32x4 vdead;
    void lanes(const v_float32x4& inside, int, const v_int32x4& d0, const v_float32x4& frac)
    {
        const v_int32x4 vcell = v_select(v_reinterpret_as_s32(inside), d0, vdead);
        v_store(pd + m, vcell);
        v_store(pf + m, frac);
        // Lanes outside the band count at the dead cell, whose count is never read: no masking.
        // 16-bit integer counts: an integer add is a third of the latency of a float one in the
        // chain of read-modify-writes the points of one line make on their cell, and half the
        // bytes of an int keep the row's working set in L1 with the plane row.
        ++counts[v_extract_n<0>(vcell)];
        ++counts[v_extract_n<1>(vcell)];
        ++counts[v_extract_n<2>(vcell)];
        ++counts[v_extract_n<3>(vcell)];
        m += 4;
    }
#endif
    void point(int d0, float frac)
    {
        pd[m] = d0;
        pf[m] = frac;
        ++m;
        ++counts[d0];
    }
};

/* Stage A of the bounded vote (LocatePoints): the points of the band located, in point order,
from pair m on; returns the new count of pairs. */
template <typename Count>
int RowKernels::locateRange(Worker& w, Count* counts, const float* sx, const float* sy, const float* sa,
                            int begin, int end, const RowBand& band, int m, int& lo, int& hi) const
{
    LocatePoints<Count> sink{ w.pairCell.data(), w.pairFrac.data(), counts, m
#if CV_SIMD128
                              , v_setall_s32(deadCell())
#endif
    };
    scanBand(sx, sy, sa, begin, end, band, sink, lo, hi);
    return sink.m;
}

/* Stage B: which cells may reach the threshold. A point adds to the cells d0 - 2 ... d0 + 2 of its
nearest cell d0 at most 1/(1 + 2s), 1/(1 + s), 1, 1, 1/(1 + s) (s the distance step; the weights of
Algorithm 1 at the worst position in the cell), so the counts bound every cell's votes. The
threshold is lowered by the rounding the float sums of the exact votes can accumulate (relative
1.2e-7 per term, at most `pairs` terms) and by 1e-3. hot[d] says that one of d - 2 ... d + 2 may
reach it: the points of nearest cell d must then vote exactly. The counts are cleared. */
template <typename Count>
void RowKernels::markHot(Worker& w, Count* counts, int lo, int hi, int pairs) const
{
    uchar* reach = w.reach.data();
    uchar* hot = w.hot.data();
    const float s = (float)g_.distanceStep;
    const float b1 = 1.f / (1.f + s), b2 = 1.f / (1.f + 2.f * s);
    const double margin = std::max(1e-3, 1.2e-7 * pairs);
    const float level = (float)((w.threshold - 1e-3) / (1.0 + margin));
    // reach[c]: cell c (lo .. hi, the cells this row's points vote for) may reach the level. Its
    // bound reads the counts at c - 2 .. c + 2, zero outside the nearest cells lo + 2 .. hi - 2.
    int c = lo;
#if CV_SIMD128
    // 32-bit counts (bands of more than 65535 points, a minority of rows) take the scalar loop.
    if constexpr (std::is_same<Count, ushort>::value)
    {
    // The default distance step of 1 px makes 6 U(c) an integer, 6 (n(c) + n(c-1)) +
    // 3 (n(c+1) + n(c-2)) + 2 n(c+2), summed eight cells at a time in 16 bits. The sums saturate,
    // so a level of 65535 / 6 or more takes the float path below.
    const float level6 = std::ceil(6.f * level);
    if (s == 1.f && level6 < 65535.f)
    {
        const v_uint16x8 vlevel6 = v_setall_u16((ushort)std::max(0.f, level6));
        const v_uint16x8 one = v_setall_u16(1);
        for (; c + 16 <= hi + 1; c += 16)
        {
            v_uint16x8 r[2];
            for (int h = 0; h < 2; ++h)
            {
                const int at = c + 8 * h;
                const v_uint16x8 near = v_load(counts + at) + v_load(counts + at - 1);
                const v_uint16x8 mid = v_load(counts + at + 1) + v_load(counts + at - 2);
                const v_uint16x8 far = v_load(counts + at + 2);
                const v_uint16x8 near3 = near + near + near;
                const v_uint16x8 u6 = near3 + near3 + mid + mid + mid + far + far;
                r[h] = (u6 >= vlevel6) & one;
            }
            v_store(reach + c, v_pack(r[0], r[1]));
        }
    }

    const v_float32x4 vb1 = v_setall_f32(b1), vb2 = v_setall_f32(b2), vlevel = v_setall_f32(level);
    auto counts4 = [&](int at) {
        v_uint32x4 x, y;
        v_expand(v_load_low(counts + at), x, y);
        return v_reinterpret_as_s32(x);
    };
    auto reach4 = [&](int at) {
        const v_float32x4 bound = v_cvt_f32(counts4(at) + counts4(at - 1)) +
                                  vb1 * v_cvt_f32(counts4(at + 1) + counts4(at - 2)) + vb2 * v_cvt_f32(counts4(at + 2));
        return v_reinterpret_as_u32(bound >= vlevel) & v_setall_u32(1);
    };
    for (; c + 16 <= hi + 1; c += 16)
        v_store(reach + c, v_pack_b(reach4(c), reach4(c + 4), reach4(c + 8), reach4(c + 12)));
    }
#endif
    for (; c <= hi; ++c)
        reach[c] = (float)(counts[c] + counts[c - 1]) + b1 * (float)(counts[c + 1] + counts[c - 2]) +
                       b2 * (float)counts[c + 2] >= level;
    // The first and last cells that may reach the level (reach holds older rows past lo .. hi).
    int first = lo, last = hi;
#if CV_SIMD128
    for (; first + 16 <= last + 1 && !v_check_any(v_load(reach + first) != v_setzero_u8()); first += 16)
        ;
#endif
    while (first <= last && !reach[first])
        ++first;
#if CV_SIMD128
    for (; last - 15 >= first && !v_check_any(v_load(reach + last - 15) != v_setzero_u8()); last -= 16)
        ;
#endif
    while (last >= first && !reach[last])
        --last;
    w.peakLo = first;
    w.peakHi = last;
    // hot[d] for the nearest cells d = lo + 2 .. hi - 2: one of d - 2 .. d + 2 may reach it.
    int d = lo + 2;
#if CV_SIMD128
    for (; d + 16 <= hi - 1; d += 16)
        v_store(hot + d, v_load(reach + d - 2) | v_load(reach + d - 1) | v_load(reach + d) | v_load(reach + d + 1) |
                             v_load(reach + d + 2));
#endif
    for (; d <= hi - 2; ++d)
        hot[d] = reach[d - 2] | reach[d - 1] | reach[d] | reach[d + 1] | reach[d + 2];
    std::fill(counts + lo + 2, counts + hi - 1, (Count)0);
    counts[deadCell()] = 0;
}

/* Stage C: the exact votes of the points whose nearest cell is hot, in point order, through
PointVotes as voteRange: every cell that may reach the threshold receives exactly the additions,
in the same order, that the full vote gives it. The other cells receive part of theirs, so they
stay below their bound, hence below the threshold. */
LD_NO_SLP_VECTORIZE
void RowKernels::voteHot(Worker& w, int pairs, float* plane) const
{
    const int* pd = w.pairCell.data();
    const float* pf = w.pairFrac.data();
    const uchar* hot = w.hot.data();
    const PointVotes votes((float)g_.distanceStep);
    int q = 0;
#if CV_SIMD128
    for (; q + 4 <= pairs; q += 4)
    {
        const int bits = hot[pd[q]] | (hot[pd[q + 1]] << 1) | (hot[pd[q + 2]] << 2) | (hot[pd[q + 3]] << 3);
        if (bits)
            votes.lanes(plane, pd + q, v_load(pf + q), bits);
    }
#endif
    for (; q < pairs; ++q)
        if (hot[pd[q]])
            votes.point(plane, pd[q], pf[q]);
}

/* The bounded vote of one row over the points of @p runs (ranges of the arrays sx, sy, sa, in the
order Algorithm 1 meets them): locate them, mark the cells that may reach the threshold, vote
exactly for those. */
void RowKernels::boundedVote(Worker& w, const float* sx, const float* sy, const float* sa,
                             const int (*runs)[2], int nruns, const RowBand& band, float* plane, int& lo,
                             int& hi) const
{
    w.peakLo = 0;
    w.peakHi = -1;
    int bandPoints = 0;
    for (int r = 0; r < nruns; ++r)
        bandPoints += runs[r][1] - runs[r][0];
    // 16-bit counts keep a row's working set in L1 and let markHot sum them eight at a time; a
    // band of more than 65535 points could overflow them and counts in 32 bits.
    int pairs = 0;
    if (bandPoints <= 65535)
    {
        for (int r = 0; r < nruns; ++r)
            pairs = locateRange(w, w.counts.data(), sx, sy, sa, runs[r][0], runs[r][1], band, pairs, lo, hi);
        if (hi < lo)
            return;
        markHot(w, w.counts.data(), lo, hi, pairs);
    }
    else
    {
        for (int r = 0; r < nruns; ++r)
            pairs = locateRange(w, w.counts32.data(), sx, sy, sa, runs[r][0], runs[r][1], band, pairs, lo, hi);
        if (hi < lo)
            return;
        markHot(w, w.counts32.data(), lo, hi, pairs);
    }
    if (w.peakLo > w.peakHi)
    {   /* No cell of the row can reach the threshold: nothing to vote, the row stays zero.
        Otherwise collectPeaks looks only between the first and last cells that may reach it
        (how often each happens: doc/performance.md, "The Hough core's measurements"). */
        lo = cells_;
        hi = -1;
        return;
    }
    voteHot(w, pairs, plane);
}

/* One row of the plane. Without a threshold every point of the band votes (voteRange). With one,
only the cells that can reach it need their exact votes, and most points have none near them:
their weights (five divisions) and additions are skipped, at the cost of a first pass that only
locates them (locateRange, markHot). The rows of a group (prepareGroup) see only the points of
their bands that may vote for a cell able to reach the threshold in one of the group's rows. */
void RowKernels::voteRow(Worker& w, int row, float* plane, int& lo, int& hi) const
{
    const RowBand rb = rowBand(row);
    // The bins row - bandBins ... row + bandBins in that order, wrapped: at most three runs of
    // consecutive bins, each a contiguous range of the sorted points.
    const int rows = g_.rows, band = g_.bandBins;
    // Two runs at most: validate() keeps the band (2 max-angle / angle-step + 5 bins at most)
    // under the 180 / angle-step rows, so it wraps at most once.
    int runs[8][2];
    int nruns = 0;
    for (int db = -band; db <= band && nruns < 8;)
    {
        int b = (row + db) % rows;
        if (b < 0)
            b += rows;
        const int len = std::min(band - db + 1, rows - b);
        runs[nruns][0] = binStart_[b];
        runs[nruns][1] = binStart_[b + len];
        ++nruns;
        db += len;
    }
    if (w.threshold <= 0.f)
    {
        for (int r = 0; r < nruns; ++r)
            voteRange(sx_.data(), sy_.data(), sangle_.data(), runs[r][0], runs[r][1], rb, plane, lo, hi);
        w.peakLo = lo;
        w.peakHi = hi;
        return;
    }
    const int first = row - row % kGroupRows;
    if (w.groupFirst != first)
        prepareGroup(w, g_, e_, first);
    const float *px = sx_.data(), *py = sy_.data(), *pa = sangle_.data();
    if (w.grouped)
    {   // the row's band is local bins row - first ... row - first + 2 band of the group: one run
        px = w.gx.data();
        py = w.gy.data();
        pa = w.gangle.data();
        runs[0][0] = w.gBinStart[row - first];
        runs[0][1] = w.gBinStart[row - first + 2 * band + 1];
        nruns = 1;
    }
    boundedVote(w, px, py, pa, runs, nruns, rb, plane, lo, hi);
}

/* The 3x3 local maxima of a row (HoughKernels::collectPeaks), compared with the neighbouring rows
flipped across the wrap of the angle. */
void collectPeaks(HoughWorker& w, const SortedEdges& e, int row, const float* prev, bool prevFlipped,
                  const float* cur, const float* next, bool nextFlipped, int lo, int hi)
{
    const int last = e.cells - 1;
    const int first = std::max(lo, 1), stop = std::min(hi, last - 1);
    int i = first;
#if CV_SIMD128
    // Once the threshold has risen (a few rows into the plane), a row is mostly one compare per
    // four cells. The full 3x3 test has no early exit: a branch on the row test alone would be
    // taken at random (one cell in ten is a maximum along the row) and mispredict.
    if (!prevFlipped && !nextFlipped)
    {
        const v_float32x4 zero = v_setzero_f32();
        for (; i + 3 <= stop; i += 4)
        {
            const v_float32x4 v = v_load(cur + i);
            if (!v_check_any((v > zero) & (v >= v_setall_f32(w.threshold))))
                continue;
            const v_float32x4 around =
                v_max(v_max(v_max(v_load(prev + i - 1), v_load(prev + i)), v_max(v_load(prev + i + 1), v_load(cur + i - 1))),
                      v_max(v_max(v_load(next + i - 1), v_load(next + i)), v_max(v_load(next + i + 1), v_load(cur + i + 1))));
            int bits = v_signmask((v >= around) & (v > zero) & (v >= v_setall_f32(w.threshold)));
            while (bits)
            {
                const int j = trailingZeros32((unsigned)bits);
                bits &= bits - 1;
                addPeak(w, cur[i + j], row, i + j);
            }
        }
    }
#endif
    for (; i <= stop; ++i)
    {
        const float v = cur[i];
        if (v <= 0.f || v < w.threshold || v < cur[i - 1] || v < cur[i + 1])
            continue;
        const int ip = prevFlipped ? last - i : i;
        if (v < prev[ip - 1] || v < prev[ip] || v < prev[ip + 1])
            continue;
        const int in = nextFlipped ? last - i : i;
        if (v < next[in - 1] || v < next[in] || v < next[in + 1])
            continue;
        addPeak(w, v, row, i);
    }
}

void voteRow(HoughWorker& w, const HoughGeometry& g, const SortedEdges& e, int row, float* plane, int& lo, int& hi)
{
    RowKernels(g, e).voteRow(w, row, plane, lo, hi);
}

} // namespace

const HoughKernels* houghKernels()
{
    static const HoughKernels kernels = { &correctForVoting, &voteRow, &collectPeaks };
    return &kernels;
}

} // namespace LD_SIMD_NAMESPACE
} // namespace detail
} // namespace ld
} // namespace cv
