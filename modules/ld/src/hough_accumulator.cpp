// Voting plane of the improved Hough transform (Algorithm 1 of the paper) for one value of p.
//
// This file is compiled twice: once for the baseline instruction set (namespace
// detail::baseline), and by hough_accumulator_sse41.cpp for SSE4.1 (detail::sse41), which defines
// LD_SIMD_NAMESPACE and LD_SIMD_VARIANT and sets up the instruction set before including it.
#ifndef LD_SIMD_VARIANT
#include "hough_accumulator.hpp"

#include <atomic>
#include <type_traits>
#define LD_SIMD_NAMESPACE baseline
#endif
#include <opencv2/core/hal/intrin.hpp>

namespace cv {
namespace ld {
namespace detail {

#ifndef LD_SIMD_VARIANT
HoughGeometry::HoughGeometry(double angleStepDeg, double distanceStep_, double maxAngleDeg)
    : angleStep(angleStepDeg * CV_PI / 180.0), distanceStep(distanceStep_), maxAngle(maxAngleDeg * CV_PI / 180.0)
{
    rows = std::max(1, (int)std::lround(180.0 / angleStepDeg));
    // Re-derive the step so the rows tile [0, pi) exactly and the wrap to row 0 is seamless.
    angleStep = CV_PI / rows;
    bandBins = (int)std::ceil(maxAngle / angleStep) + 1;
    cosTable.resize(rows);
    sinTable.resize(rows);
    for (int r = 0; r < rows; ++r)
    {
        cosTable[r] = (float)std::cos(r * angleStep);
        sinTable[r] = (float)std::sin(r * angleStep);
    }
}

HoughAccumulator::~HoughAccumulator() = default;

std::unique_ptr<HoughAccumulator> HoughAccumulator::create(const HoughGeometry& geometry)
{
    /* SSE4.1 has the instructions the vector loops below otherwise emulate (floor, minimum and
    maximum of 32-bit integers, blends, lane extraction): measured, the Hough stage of building.png
    47.2 -> 44.5 ms, of the 1920x1080 facade 97.2 -> 90.5 ms (baseline kernels forced by
    OPENCV_CPU_DISABLE=SSE4.1, which cv::checkHardwareSupport honours and the tests use too). */
    if (checkHardwareSupport(CV_CPU_SSE4_1))
        if (std::unique_ptr<HoughAccumulator> fast = sse41::createHoughAccumulator(geometry))
            return fast;
    return baseline::createHoughAccumulator(geometry);
}
#endif

namespace LD_SIMD_NAMESPACE {

namespace {
//! Entries past the last point in the sorted arrays, so that vector loops read whole registers.
const size_t kPad = 8;
//! Rows bounded together by prepareGroup.
const int kGroupRows = 8;
//! Rows from 0 and from 90 degrees that a vote without hint votes first (see vote()).
const int kPreviewRows = 32;
} // namespace

/* atan(t) on |t| <= tan(pi/8) as t + t^3 P(t^2). The coefficients are a minimax fit made for ld
(Lawson iterations on 4000 Chebyshev nodes); the fit errs by 5e-9 rad and float evaluation by
2.3e-8, so the folded angle below is within 1e-7 rad of atan2 (under one float ulp of pi): a point
changes its Hough bin only when it lies within that of a bin boundary. */
const float kAtanC0 = -0.333327562f, kAtanC1 = 0.199718788f, kAtanC2 = -0.138244525f, kAtanC3 = 0.0790259019f;
const float kTanPi8 = 0.414213562f;

/** atan2(y, x) folded into [0, pi) (a line's orientation) by a polynomial, for the voting: the
C library's atan2 costs more than the whole correction of a point. Branch-free, so that the SIMD
version below computes the same values lane by lane. */
inline float foldedAtan2Poly(float y, float x)
{
    const float pi = (float)CV_PI, halfPi = (float)(CV_PI / 2), quarterPi = (float)(CV_PI / 4);
    if (y < 0.f) { x = -x; y = -y; }          // the same line: angle + pi
    const float ax = std::abs(x);
    const float mn = std::min(ax, y), mx = std::max(ax, y);
    // atan(mn / mx) in [0, pi/4]; above tan(pi/8), atan(t) = pi/4 + atan((t - 1) / (t + 1)).
    const bool big = mn > kTanPi8 * mx;
    const float num = big ? mn - mx : mn, den = big ? mn + mx : mx;
    const float t = den > 0.f ? num / den : 0.f;
    const float z = t * t;
    float a = t + t * z * (kAtanC0 + z * (kAtanC1 + z * (kAtanC2 + z * kAtanC3)));
    if (big) a = a + quarterPi;
    if (y > ax) a = halfPi - a;
    if (x < 0.f) a = pi - a;
    if (a >= pi) a = a - pi;
    return a;
}

#if CV_SIMD128
inline v_float32x4 foldedAtan2Poly(v_float32x4 y, v_float32x4 x)
{
    const v_float32x4 zero = v_setzero_f32();
    const v_float32x4 pi = v_setall_f32((float)CV_PI), halfPi = v_setall_f32((float)(CV_PI / 2));
    const v_float32x4 quarterPi = v_setall_f32((float)(CV_PI / 4));
    const v_float32x4 neg = y < zero;
    x = v_select(neg, zero - x, x);
    y = v_select(neg, zero - y, y);
    const v_float32x4 ax = v_abs(x);
    const v_float32x4 mn = v_min(ax, y), mx = v_max(ax, y);
    const v_float32x4 big = mn > v_setall_f32(kTanPi8) * mx;
    const v_float32x4 num = v_select(big, mn - mx, mn), den = v_select(big, mn + mx, mx);
    const v_float32x4 t = v_select(den > zero, num / den, zero);
    const v_float32x4 z = t * t;
    v_float32x4 poly = v_setall_f32(kAtanC2) + z * v_setall_f32(kAtanC3);
    poly = v_setall_f32(kAtanC1) + z * poly;
    poly = v_setall_f32(kAtanC0) + z * poly;
    v_float32x4 a = t + t * z * poly;
    a = v_select(big, a + quarterPi, a);
    a = v_select(y > ax, halfPi - a, a);
    a = v_select(x < zero, pi - a, a);
    a = v_select(a >= pi, a - pi, a);
    return a;
}
#endif

/** The voting's correction for a one-parameter model (k2 = 0) of the points [begin, end): the
positions h = u / (1 + k1 r^2) and the corrected normal orientations, folded into [0, pi) by
foldedAtan2Poly. @p out's arrays must hold them. Returns the largest squared corrected radius
among them.

The orientation is the paper's Update_orientation: a radial map x -> c + g(r)(x - c) has Jacobian
g I + (g'/r) u u^T (u = x - c), so the tangent t of an edge becomes t + mu u with
mu = (g' / (r g)) (u . t) = -(2 k1 + 4 k2 r^2) g (u . t); the corrected normal is that tangent
turned by -90 degrees (detail::associate tests the same normal). */
inline float correctRangeForVoting(const CenteredEdges& in, double k1, size_t begin, size_t end, CorrectedEdges& out)
{
    const float fk1 = (float)k1;
    const float mk = -(2.f * fk1); // -(2 k1 + 4 k2 r^2) with k2 = 0
    const float* ux = in.ux.data();
    const float* uy = in.uy.data();
    const float* nx = in.nx.data();
    const float* ny = in.ny.data();
    float* ox = out.x.data();
    float* oy = out.y.data();
    float* oa = out.angle.data();
    float maxR2 = 0.f;
    size_t i = begin;
#if CV_SIMD128
    const v_float32x4 one = v_setall_f32(1.f), vk1 = v_setall_f32(fk1), vmk = v_setall_f32(mk);
    v_float32x4 vmax = v_setzero_f32();
    for (; i + 4 <= end; i += 4)
    {
        const v_float32x4 x = v_load(ux + i), y = v_load(uy + i), cx = v_load(nx + i), cy = v_load(ny + i);
        const v_float32x4 r2 = x * x + y * y;
        const v_float32x4 g = one / (one + vk1 * r2);
        const v_float32x4 hx = x * g, hy = y * g;
        v_store(ox + i, hx);
        v_store(oy + i, hy);
        vmax = v_max(vmax, hx * hx + hy * hy);
        const v_float32x4 ut = cx * y - cy * x; // -ux ny + uy nx, the same two roundings
        const v_float32x4 mu = vmk * g * ut;
        v_store(oa + i, foldedAtan2Poly(cy - mu * x, cx + mu * y));
    }
    maxR2 = v_reduce_max(vmax);
#endif
    for (; i < end; ++i)
    {
        const float x = ux[i], y = uy[i];
        const float r2 = x * x + y * y;
        const float g = 1.f / (1.f + fk1 * r2);
        const float hx = x * g, hy = y * g;
        ox[i] = hx;
        oy[i] = hy;
        maxR2 = std::max(maxR2, hx * hx + hy * hy);
        const float ut = -x * ny[i] + y * nx[i];
        const float mu = mk * g * ut;
        oa[i] = foldedAtan2Poly(ny[i] - mu * x, nx[i] + mu * y);
    }
    return maxR2;
}

//! The HoughAccumulator of this file's instruction set (see the top of the file).
class HoughAccumulatorImpl final : public HoughAccumulator
{
public:
    explicit HoughAccumulatorImpl(const HoughGeometry& geometry);

    // The interface's documentation (hough_accumulator.hpp) says what these do.
    double vote(const CenteredEdges& edges, double k1, int maxLines, double minAngleSepDeg, double minDistanceSep,
                std::vector<HoughPeak>& lines, float thresholdHint, bool preview) override;

    int fallbacks() const override { return fallbacks_; }
    double angleOfRow(int row) const override { return row * g_.angleStep; }
    double distanceOfCell(int cell) const override { return (cell - halfCells_) * g_.distanceStep; }

private:
    //! What one block of rows needs: its three rows, the peaks found in it, and the buffers of
    //! the bounded vote (voteRow).
    struct Worker
    {
        std::vector<float> rowStorage;  // three rows of stride_, all zero between votes
        std::vector<HoughPeak> peaks;
        size_t keep = 0;                // peaks kept by the pruning of addPeak
        float threshold = 0.f;          // weakest peak still collected
        bool pruned = false;            // some peak was dropped or not collected
        std::vector<ushort> counts;         // per cell: points whose nearest cell it is
        std::vector<int> counts32;          // the same for bands of more than 65535 points
        std::vector<uchar> reach;           // per cell: its bound reaches the threshold
        std::vector<uchar> hot;             // per cell: a cell within 2 may reach the threshold
        std::vector<int> pairCell;          // per point of the band: its cell, or deadCell()
        std::vector<float> pairFrac;        // and its position within the cell
        // The row group being voted (prepareGroup): its first row, or -1, and the points of its
        // bands that may vote for a cell able to reach the threshold, by local angle bin.
        int groupFirst = -1;
        bool grouped = false;               // false: the group's rows are voted as single rows
        std::vector<float> gx, gy, gangle;  // the points kept, in the order of the sorted arrays
        std::vector<int> gBinStart;         // local bin j (global first - bandBins + j) starts here
        std::vector<int> gLo, gHi;          // per point of the group's bands: the cells it may touch
        std::vector<int> coverDiff;         // per cell: +1 where an interval starts, -1 past its end
        std::vector<int> reachPrefix;       // cells below a cell that may reach the threshold
        // The cells of the row just voted where a peak may be: all it touched without a threshold,
        // with one the first and last that may reach it (markHot); empty when peakLo > peakHi.
        int peakLo = 0, peakHi = -1;
    };

    float correctAndSort(const CenteredEdges& edges, double k1);
    void voteBlock(Worker& w, int firstRow, int endRow) const;
    void voteRow(Worker& w, int row, float* plane, int& lo, int& hi) const;
    void prepareGroup(Worker& w, int firstRow) const;
    struct RowBand;       // the band of one row: which points, where along the row
    struct RowBandLanes;  // the same four points at a time
    RowBand rowBand(int row) const;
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
    //! A cell in the padding of a row, never hot: where the lanes of points outside the band go.
    int deadCell() const { return cells_ + 2; }
    static void addPeak(Worker& w, float v, int row, int cell);
    void collectPeaks(Worker& w, int row, const float* prev, bool prevFlipped, const float* cur, const float* next,
                      bool nextFlipped, int lo, int hi) const;
    //! Rows firstRow .. endRow - 1 in blocks voted in parallel (votePlane).
    std::vector<Range> planeBlocks(int firstRow, int endRow) const;
    //! Sorted points in the angle bins from .. to - 1, wrapped modulo the rows.
    int pointsInBins(int from, int to) const;
    //! Votes @p blocks (ranges of rows) with workers firstWorker, ... and collects their peaks
    //! into peaks_: after those of the workers before firstWorker, which are kept.
    void votePlane(size_t keep, float threshold, const std::vector<Range>& blocks, int firstWorker);
    std::vector<HoughPeak> selectLines(int maxLines, double minAngleSepDeg, double minDistanceSep);

    const HoughGeometry& g_;
    int halfCells_ = 0;
    int cells_ = 0;
    int stride_ = 0;              // floats per row: cells_ and a padding for deadCell()
    int fallbacks_ = 0;           // votes done again in full (see vote())

    CorrectedEdges corrected_;
    std::vector<int> bin_;
    // points sorted by angle bin: bin b holds [binStart_[b], binStart_[b+1])
    std::vector<int> binStart_;
    int maxBand_ = 0;                // most points in the band of one row
    std::vector<int> stripeCounts_;  // per stripe of points and bin: count, then next slot
    std::vector<float> sx_, sy_, sangle_;
    std::vector<Worker> workers_;
    int activeWorkers_ = 0;
    std::vector<HoughPeak> peaks_;  // every worker's, for the selection
};

/* What voteRange and locateRange share: which sorted points lie in the band of the row of angle
beta, and where they fall along the row, in cells. Both take them from here, so that the bounded
vote locates exactly the points and positions the full vote votes. */
struct HoughAccumulatorImpl::RowBand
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
};

#if CV_SIMD128
//! RowBand four points at a time, with the same float operations.
struct HoughAccumulatorImpl::RowBandLanes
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
    v_float32x4 vc, vs, vbeta, vmaxAngle, vhalfPi, vpi, vinvStep, voffset, zero;
    v_int32x4 lane;
    bool wraps;
};
#endif

HoughAccumulatorImpl::RowBand HoughAccumulatorImpl::rowBand(int row) const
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

HoughAccumulatorImpl::HoughAccumulatorImpl(const HoughGeometry& geometry) : g_(geometry) {}

/* The points corrected with k1 and sorted by angle bin (a counting sort, stable: within a bin
the points keep their order), in stripes of points done in parallel: each stripe counts its own
bins, takes its offsets in each bin after the stripes before it, and places its points there,
which is the order of the serial sort. Returns the largest corrected radius. */
float HoughAccumulatorImpl::correctAndSort(const CenteredEdges& edges, double k1)
{
    const size_t n = edges.size();
    const int rows = g_.rows;
    const double step = g_.angleStep;
    corrected_.resize(n);
    bin_.resize(n);
    sx_.resize(n + kPad);
    sy_.resize(n + kPad);
    sangle_.resize(n + kPad);
    const int stripes = (int)std::max<size_t>(1, std::min<size_t>((size_t)getNumThreads(), n / 16384));
    stripeCounts_.assign((size_t)stripes * rows, 0);
    std::vector<float> maxR2(stripes, 0.f);
    auto stripeRange = [&](int t, size_t& begin, size_t& end) {
        begin = n * t / stripes;
        end = n * (t + 1) / stripes;
    };
    parallel_for_(Range(0, stripes), [&](const Range& r) {
        for (int t = r.start; t < r.end; ++t)
        {
            size_t begin, end;
            stripeRange(t, begin, end);
            maxR2[t] = correctRangeForVoting(edges, k1, begin, end, corrected_);
            int* counts = stripeCounts_.data() + (size_t)t * rows;
            const float* angle = corrected_.angle.data();
            for (size_t i = begin; i < end; ++i)
            {
                int b = (int)(angle[i] / step + 0.5);
                if (b >= rows)
                    b -= rows;
                bin_[i] = b;
                ++counts[b];
            }
        }
    }, (double)stripes);
    // Bin b starts after the smaller bins; within it, stripe t after the stripes before it.
    binStart_.assign(rows + 1, 0);
    int total = 0;
    for (int b = 0; b < rows; ++b)
    {
        binStart_[b] = total;
        for (int t = 0; t < stripes; ++t)
        {
            int& c = stripeCounts_[(size_t)t * rows + b];
            const int count = c;
            c = total;
            total += count;
        }
    }
    binStart_[rows] = total;
    // The most points a row's band holds: what a worker's buffers of points must take.
    maxBand_ = 0;
    for (int row = 0; row < rows; ++row)
        maxBand_ = std::max(maxBand_, pointsInBins(row - g_.bandBins, row + g_.bandBins + 1));
    parallel_for_(Range(0, stripes), [&](const Range& r) {
        for (int t = r.start; t < r.end; ++t)
        {
            size_t begin, end;
            stripeRange(t, begin, end);
            int* next = stripeCounts_.data() + (size_t)t * rows;
            for (size_t i = begin; i < end; ++i)
            {
                const int k = next[bin_[i]]++;
                sx_[k] = corrected_.x[i];
                sy_[k] = corrected_.y[i];
                sangle_[k] = corrected_.angle[i];
            }
        }
    }, (double)stripes);
    for (size_t k = n; k < n + kPad; ++k)
    {
        sx_[k] = sy_[k] = 0.f;
        sangle_[k] = 1e6f;
    }
    return std::sqrt(*std::max_element(maxR2.begin(), maxR2.end()));
}

/* The votes of the sorted points [begin, end) for the row of angle beta. Vector and scalar paths
do the same float operations in the same order as Algorithm 1 (no fused multiply-add), and the
votes land in the plane in point order, so the plane is the same bit for bit whichever path runs.

The five additions of a point stay scalar: merged into a 4-wide load/add/store at an arbitrary
cell they overlap the previous point's store without matching it, which stalls store-to-load
forwarding (measured: a third of the voting time). Writing the cells and weights of a whole range
first and adding them in a second loop measured 7% slower than this. */
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("no-tree-slp-vectorize")))
#endif
void HoughAccumulatorImpl::voteRange(const float* sx, const float* sy, const float* sa, int begin, int end,
                                 const RowBand& band, float* plane, int& loOut, int& hiOut) const
{
    int lo = loOut, hi = hiOut;
    const float step = (float)g_.distanceStep;
    int k = begin;
#if CV_SIMD128
    const RowBandLanes lanes(band);
    const v_float32x4 vstep = v_setall_f32(step), one = v_setall_f32(1.f), two = v_setall_f32(2.f);
    alignas(16) int d0s[4];
    alignas(16) float w[5][4];
    v_int32x4 vlo = v_setall_s32(lo + 2), vhi = v_setall_s32(hi - 2);
    for (; k < end; k += 4)
    {
        const v_float32x4 inside = lanes.inside(sa, k, end);
        int bits = v_signmask(inside);
        if (!bits)
            continue;
        const v_float32x4 cellPos = lanes.cellPos(sx, sy, k);
        const v_int32x4 d0 = v_floor(cellPos);
        const v_float32x4 frac = cellPos - v_cvt_f32(d0);
        const v_int32x4 in = v_reinterpret_as_s32(inside);
        vlo = v_min(vlo, v_select(in, d0, vlo));
        vhi = v_max(vhi, v_select(in, d0, vhi));
        v_store_aligned(d0s, d0);
        v_store_aligned(w[0], one / (one + (two + frac) * vstep));
        v_store_aligned(w[1], one / (one + (one + frac) * vstep));
        v_store_aligned(w[2], one / (one + frac * vstep));
        v_store_aligned(w[3], one / (one + (one - frac) * vstep));
        v_store_aligned(w[4], one / (one + (two - frac) * vstep));
        auto add = [&](int j) {
            float* cell = plane + d0s[j];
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
            continue;
        }
        do
        {
            add(trailingZeros32((unsigned)bits));
            bits &= bits - 1;
        } while (bits);
    }
    lo = v_reduce_min(vlo) - 2;
    hi = v_reduce_max(vhi) + 2;
#endif
    for (; k < end; ++k)
    {
        if (!band.contains(sa[k]))
            continue;
        const float cellPos = band.cellPos(sx[k], sy[k]);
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
    loOut = lo;
    hiOut = hi;
}

/* Stage A of the bounded vote: the cell and position within it of every point of the band (as
voteRange computes them), stored in point order, and the count of points per nearest cell. A
lane outside the band stores deadCell() and adds 0 to its count. */
template <typename Count>
int HoughAccumulatorImpl::locateRange(Worker& w, Count* counts, const float* sx, const float* sy, const float* sa,
                                  int begin, int end, const RowBand& band, int m, int& loOut, int& hiOut) const
{
    int lo = loOut, hi = hiOut;
    int* pd = w.pairCell.data();
    float* pf = w.pairFrac.data();
    const int dead = deadCell();
    int k = begin;
#if CV_SIMD128
    const RowBandLanes lanes(band);
    const v_int32x4 vdead = v_setall_s32(dead);
    v_int32x4 vlo = v_setall_s32(lo + 2), vhi = v_setall_s32(hi - 2);
    for (; k < end; k += 4)
    {
        const v_float32x4 inside = lanes.inside(sa, k, end);
        if (!v_check_any(inside))
            continue;
        const v_float32x4 cellPos = lanes.cellPos(sx, sy, k);
        const v_int32x4 d0 = v_floor(cellPos);
        const v_int32x4 in = v_reinterpret_as_s32(inside);
        vlo = v_min(vlo, v_select(in, d0, vlo));
        vhi = v_max(vhi, v_select(in, d0, vhi));
        const v_int32x4 vcell = v_select(in, d0, vdead);
        v_store(pd + m, vcell);
        v_store(pf + m, cellPos - v_cvt_f32(d0));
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
    lo = v_reduce_min(vlo) - 2;
    hi = v_reduce_max(vhi) + 2;
#endif
    for (; k < end; ++k)
    {
        if (!band.contains(sa[k]))
            continue;
        const float cellPos = band.cellPos(sx[k], sy[k]);
        const int d0 = (int)std::floor(cellPos);
        pd[m] = d0;
        pf[m] = cellPos - d0;
        ++m;
        ++counts[d0];
        lo = std::min(lo, d0 - 2);
        hi = std::max(hi, d0 + 2);
    }
    loOut = lo;
    hiOut = hi;
    return m;
}

/* Stage B: which cells may reach the threshold. A point adds to the cells d0 - 2 ... d0 + 2 of its
nearest cell d0 at most 1/(1 + 2s), 1/(1 + s), 1, 1, 1/(1 + s) (s the distance step; the weights of
Algorithm 1 at the worst position in the cell), so the counts bound every cell's votes. The
threshold is lowered by the rounding the float sums of the exact votes can accumulate (relative
1.2e-7 per term, at most `pairs` terms) and by 1e-3. hot[d] says that one of d - 2 ... d + 2 may
reach it: the points of nearest cell d must then vote exactly. The counts are cleared. */
template <typename Count>
void HoughAccumulatorImpl::markHot(Worker& w, Count* counts, int lo, int hi, int pairs) const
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

/* Stage C: the exact votes of the points whose nearest cell is hot, in point order, with the
operations of voteRange: every cell that may reach the threshold receives exactly the additions,
in the same order, that the full vote gives it. The other cells receive part of theirs, so they
stay below their bound, hence below the threshold. */
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("no-tree-slp-vectorize")))
#endif
void HoughAccumulatorImpl::voteHot(Worker& w, int pairs, float* plane) const
{
    const int* pd = w.pairCell.data();
    const float* pf = w.pairFrac.data();
    const uchar* hot = w.hot.data();
    const float step = (float)g_.distanceStep;
    int q = 0;
#if CV_SIMD128
    const v_float32x4 vstep = v_setall_f32(step), one = v_setall_f32(1.f), two = v_setall_f32(2.f);
    alignas(16) float wt[5][4];
    for (; q + 4 <= pairs; q += 4)
    {
        const int bits = hot[pd[q]] | (hot[pd[q + 1]] << 1) | (hot[pd[q + 2]] << 2) | (hot[pd[q + 3]] << 3);
        if (!bits)
            continue;
        const v_float32x4 frac = v_load(pf + q);
        v_store_aligned(wt[0], one / (one + (two + frac) * vstep));
        v_store_aligned(wt[1], one / (one + (one + frac) * vstep));
        v_store_aligned(wt[2], one / (one + frac * vstep));
        v_store_aligned(wt[3], one / (one + (one - frac) * vstep));
        v_store_aligned(wt[4], one / (one + (two - frac) * vstep));
        auto add = [&](int j) {
            float* cell = plane + pd[q + j];
            cell[-2] += wt[0][j];
            cell[-1] += wt[1][j];
            cell[0] += wt[2][j];
            cell[1] += wt[3][j];
            cell[2] += wt[4][j];
        };
        if (bits == 15)
        {
            add(0);
            add(1);
            add(2);
            add(3);
            continue;
        }
        for (int b = bits; b; b &= b - 1)
            add(trailingZeros32((unsigned)b));
    }
#endif
    for (; q < pairs; ++q)
    {
        if (!hot[pd[q]])
            continue;
        const float frac = pf[q];
        float* cell = plane + pd[q];
        cell[-2] += 1.f / (1.f + (2.f + frac) * step);
        cell[-1] += 1.f / (1.f + (1.f + frac) * step);
        cell[0] += 1.f / (1.f + frac * step);
        cell[1] += 1.f / (1.f + (1.f - frac) * step);
        cell[2] += 1.f / (1.f + (2.f - frac) * step);
    }
}

/* The bounded vote of one row over the points of @p runs (ranges of the arrays sx, sy, sa, in the
order Algorithm 1 meets them): locate them, mark the cells that may reach the threshold, vote
exactly for those. */
void HoughAccumulatorImpl::boundedVote(Worker& w, const float* sx, const float* sy, const float* sa,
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
    {   /* No cell of the row can reach the threshold (the 1920x1080 facade: half of the rows that get
        this far, with 8 to 45 % of their points): nothing to vote, the row stays zero. Otherwise
        collectPeaks looks only between the first and last cells that may reach it. Measured (cycle
        counters): a p of building.png 2 % fewer cycles, a sampled one 5 %. */
        lo = cells_;
        hi = -1;
        return;
    }
    voteHot(w, pairs, plane);
}

/* One row of the plane. Without a threshold every point of the band votes (voteRange). With one,
only the cells that can reach it need their exact votes, and most points have none near them:
their weights (five divisions) and additions are skipped, at the cost of a first pass that only
locates them (locateRange, markHot). Measured on building.png: a fifth to a third of the points
of a row vote exactly. The rows of a group (prepareGroup) see only the points of their bands
that may vote for a cell able to reach the threshold in one of the group's rows. */
void HoughAccumulatorImpl::voteRow(Worker& w, int row, float* plane, int& lo, int& hi) const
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
        prepareGroup(w, first);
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

/* Rows first ... first + kGroupRows - 1 bounded together, which spares most points of their bands
the per-row work of the bounded vote. From the middle row of the group, a point's distance d moves
by a bounded amount over the group's angles (see below), so in every row of the group it votes
within an interval of cells around its position at the middle row. The number of intervals
covering a cell bounds its votes in each row of the group (a weight is at most 1). Only the points
whose interval touches a cell whose bound reaches the threshold can vote for a cell that reaches
it, or have a nearest cell within 2 of one (the points voteHot votes), and only those are kept for
the rows of the group, in the order of the sorted arrays: each row then votes exactly the
additions, in the same order, that it votes from all the points, and the plane is the same bit
for bit (FastSearch tests compare with votes from scratch). Measured: building.png keeps about
60 % of the points of a group's bands at the earlier hints (0.45 and 0.3 of the N-th line), the
cell loops of markHot and collectPeaks shrink with the rows' ranges (a fifth of the Hough time
before, about 5 % after), and the Hough stage takes 58 ms instead of 91 ms; 24 MP 1.48 s instead of 2.30 s. Groups of 4 rows bound more tightly but cost more passes
(building.png: 86 ms), 16 rows loosely (1920x1080: no faster than 8). */
void HoughAccumulatorImpl::prepareGroup(Worker& w, int first) const
{
    w.groupFirst = first;
    w.grouped = false;
    const int rows = g_.rows, band = g_.bandBins;
    const int last = std::min(rows, first + kGroupRows) - 1;
    const int localBins = last - first + 1 + 2 * band;
    if (last == first || localBins > rows)
        return;
    // The group's bands: local bin j is global bin first - band + j, wrapped.
    int runs[4][2], runLocal[4];
    int nruns = 0, total = 0;
    for (int j = 0; j < localBins && nruns < 4;)
    {
        int b = (first - band + j) % rows;
        if (b < 0)
            b += rows;
        const int len = std::min(localBins - j, rows - b);
        runs[nruns][0] = b;
        runs[nruns][1] = b + len;
        runLocal[nruns] = j;
        total += binStart_[b + len] - binStart_[b];
        ++nruns;
        j += len;
    }
    const int mid = (first + last) / 2;
    const float c = g_.cosTable[mid], s = g_.sinTable[mid];
    const float invStep = (float)(1.0 / g_.distanceStep);
    const float offset = (float)halfCells_;
    /* Over the group's rows, within h of the middle row's angle, d' = -t (t the coordinate along
    the line, |t'| <= radius), so |d - d(mid)| <= |t(mid)| h + radius h^2 / 2, in cells; with the
    plane's half width for the radius (a few tenths of a cell at most) and a margin for the
    rounding of the float positions (relative 1e-6, and 0.05 of a cell). */
    const double h = std::max(mid - first, last - mid) * g_.angleStep;
    const float along = (float)(h / g_.distanceStep * (1.0 + 1e-6));
    const float slack = (float)(halfCells_ * h * h / 2.0 * (1.0 + 1e-6) + 0.05);
    // The float sum of a cell in one row has at most as many terms as that row's band has points.
    const double margin = std::max(1e-3, 1.2e-7 * std::min(total, maxBand_));
    const float level = (float)((w.threshold - 1e-3) / (1.0 + margin));
    const int topCell = stride_ - 1;
    if (w.gLo.size() < (size_t)total + 4)
    {
        w.gLo.resize(total + 4);
        w.gHi.resize(total + 4);
    }
    if (w.coverDiff.size() < (size_t)stride_ + 1)
        w.coverDiff.resize(stride_ + 1, 0);
    if (w.reachPrefix.size() < (size_t)stride_ + 2)
        w.reachPrefix.resize(stride_ + 2);
    int* diff = w.coverDiff.data();
    int* gLo = w.gLo.data();
    int* gHi = w.gHi.data();
    const float* sx = sx_.data();
    const float* sy = sy_.data();
    int minLo = topCell, maxHi = 0;
    int u = 0;
    for (int r = 0; r < nruns; ++r)
    {
        const int end = binStart_[runs[r][1]];
        int k = binStart_[runs[r][0]];
#if CV_SIMD128
        const v_float32x4 vc = v_setall_f32(c), vs = v_setall_f32(s), vinv = v_setall_f32(invStep);
        const v_float32x4 voffset = v_setall_f32(offset), valong = v_setall_f32(along);
        const v_float32x4 vslack = v_setall_f32(slack), zero = v_setzero_f32();
        const v_int32x4 two = v_setall_s32(2), vzero = v_setzero_s32(), vtop = v_setall_s32(topCell - 1);
        v_int32x4 vmin = v_setall_s32(minLo), vmax = v_setall_s32(maxHi);
        for (; k + 4 <= end; k += 4, u += 4)
        {
            const v_float32x4 x = v_load(sx + k), y = v_load(sy + k);
            const v_float32x4 pos = (zero - (vc * x + vs * y)) * vinv + voffset;
            const v_float32x4 reach = v_abs(vc * y - vs * x) * valong + vslack;
            const v_int32x4 lo = v_max(v_floor(pos - reach) - two, vzero);
            const v_int32x4 hi = v_min(v_floor(pos + reach) + two, vtop);
            v_store(gLo + u, lo);
            v_store(gHi + u, hi);
            vmin = v_min(vmin, lo);
            vmax = v_max(vmax, hi);
        }
        minLo = v_reduce_min(vmin);
        maxHi = v_reduce_max(vmax);
#endif
        for (; k < end; ++k, ++u)
        {
            const float pos = -(c * sx[k] + s * sy[k]) * invStep + offset;
            const float reach = std::abs(c * sy[k] - s * sx[k]) * along + slack;
            gLo[u] = std::max(0, (int)std::floor(pos - reach) - 2);
            gHi[u] = std::min(topCell - 1, (int)std::floor(pos + reach) + 2);
            minLo = std::min(minLo, gLo[u]);
            maxHi = std::max(maxHi, gHi[u]);
        }
    }
    for (int q = 0; q < total; ++q)
    {
        ++diff[gLo[q]];
        --diff[gHi[q] + 1];
    }
    // reachPrefix[c - minLo]: cells in minLo .. c - 1 whose cover reaches the level.
    // The cover is an integer: it reaches the level when it reaches the level's ceiling.
    int* prefix = w.reachPrefix.data();
    const int levelCount = (int)std::min(std::ceil((double)level), (double)std::numeric_limits<int>::max());
    int cover = 0, reaching = 0;
    prefix[0] = 0;
    int* prefixOut = prefix + 1;
    int cell = minLo;
#if CV_SIMD128
    /* Four cells at a time: the scalar loop below is a chain of dependent additions through the
    whole width of the plane for every group. Each vector's prefix sums take two shifted
    additions, and the chain from one vector to the next is one addition. The same integer sums.
    Measured (cycle counters per phase): this function 4.27 -> 3.6 M cycles a p on building.png;
    the Hough stage 48.8 -> 46.8 ms, the 1920x1080 facade's 100.5 -> 96.8 ms. */
    {
        const v_int32x4 zero = v_setzero_s32(), one = v_setall_s32(1), vlevel = v_setall_s32(levelCount);
        v_int32x4 carryCover = zero, carryReach = zero;
        for (; cell + 4 <= maxHi + 1; cell += 4)
        {
            v_int32x4 c = v_load(diff + cell);
            v_store(diff + cell, zero);
            c = c + v_extract<3>(zero, c);
            c = c + v_extract<2>(zero, c) + carryCover;
            carryCover = v_broadcast_element<3>(c);
            v_int32x4 r = (c >= vlevel) & one;
            r = r + v_extract<3>(zero, r);
            r = r + v_extract<2>(zero, r) + carryReach;
            carryReach = v_broadcast_element<3>(r);
            v_store(prefixOut + (cell - minLo), r);
        }
        cover = v_extract_n<0>(carryCover);
        reaching = v_extract_n<0>(carryReach);
    }
#endif
    for (; cell <= maxHi; ++cell)
    {
        cover += diff[cell];
        diff[cell] = 0;
        reaching += cover >= levelCount;
        prefixOut[cell - minLo] = reaching;
    }
    diff[maxHi + 1] = 0;
    if (reaching == 0)
    {   // no cell of the group can reach the threshold: its rows receive no point
        w.gBinStart.assign(localBins + 1, 0);
        w.gx.assign(kPad, 0.f);
        w.gy.assign(kPad, 0.f);
        w.gangle.assign(kPad, 1e6f);
        w.grouped = true;
        return;
    }
    w.gBinStart.assign(localBins + 1, 0);
    w.gx.resize(total + kPad);
    w.gy.resize(total + kPad);
    w.gangle.resize(total + kPad);
    // Every point is written and the next slot taken only if it is kept: about half are, at
    // random, and a branch on it would mispredict half the time.
    int kept = 0;
    u = 0;
    float* gxOut = w.gx.data();
    float* gyOut = w.gy.data();
    float* gaOut = w.gangle.data();
    const float* sa = sangle_.data();
    for (int r = 0; r < nruns; ++r)
        for (int b = runs[r][0]; b < runs[r][1]; ++b)
        {
            w.gBinStart[runLocal[r] + (b - runs[r][0])] = kept;
            for (int k = binStart_[b]; k < binStart_[b + 1]; ++k, ++u)
            {
                gxOut[kept] = sx[k];
                gyOut[kept] = sy[k];
                gaOut[kept] = sa[k];
                kept += prefix[gHi[u] - minLo + 1] != prefix[gLo[u] - minLo];
            }
        }
    w.gBinStart[localBins] = kept;
    for (int k = kept; k < kept + (int)kPad; ++k)
    {
        w.gx[k] = w.gy[k] = 0.f;
        w.gangle[k] = 1e6f;
    }
    w.grouped = true;
}

namespace {

//! The order of the greedy selection: more votes first, ties by row then cell (a total order, so
//! the selection does not depend on the order the peaks were found in).
inline bool stronger(const HoughPeak& a, const HoughPeak& b)
{
    if (a.votes != b.votes) return a.votes > b.votes;
    if (a.row != b.row) return a.row < b.row;
    return a.cell < b.cell;
}

} // namespace

void HoughAccumulatorImpl::addPeak(Worker& w, float v, int row, int cell)
{
    w.peaks.push_back(HoughPeak{ v, row, cell });
    if (w.peaks.size() < 2 * w.keep)
        return;
    // Keep the keep strongest and every peak tied with the weakest of them; from now on only
    // peaks at least that strong are collected (see vote()).
    std::nth_element(w.peaks.begin(), w.peaks.begin() + (w.keep - 1), w.peaks.end(), stronger);
    w.threshold = w.peaks[w.keep - 1].votes;
    const float t = w.threshold;
    w.peaks.erase(std::remove_if(w.peaks.begin(), w.peaks.end(), [t](const HoughPeak& q) { return q.votes < t; }),
                  w.peaks.end());
    w.pruned = true;
}

void HoughAccumulatorImpl::collectPeaks(Worker& w, int row, const float* prev, bool prevFlipped, const float* cur,
                                    const float* next, bool nextFlipped, int lo, int hi) const
{
    const int last = cells_ - 1;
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

std::vector<HoughPeak> HoughAccumulatorImpl::selectLines(int maxLines, double minAngleSepDeg, double minDistanceSep)
{
    const int rows = g_.rows;
    const double sepRows = minAngleSepDeg * CV_PI / 180.0 / g_.angleStep - 1e-9;
    const double sepCells = minDistanceSep / g_.distanceStep - 1e-9;
    const int last = cells_ - 1;
    auto separated = [&](const HoughPeak& a, const HoughPeak& b) {
        int drow = std::abs(a.row - b.row);
        int dcell;
        if (2 * drow > rows)
        {   // across the wrap: (alpha + pi, d) is (alpha, -d)
            drow = rows - drow;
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

/* Rows firstRow .. endRow - 1 with a rolling window of three rows: the voted sequence is
firstRow - 1, firstRow, ..., endRow, wrapped, so that each row of the block sees both neighbours
(row -1 is the last row and row `rows` is row 0, each with its distance axis reversed). A block
votes two rows more than it owns: 2 / (rows / blocks) extra work. */
void HoughAccumulatorImpl::voteBlock(Worker& w, int firstRow, int endRow) const
{
    w.peaks.clear();
    // The buffers stay zero between votes (rows and counts are cleared where they were written),
    // so growing them is all a larger plane needs.
    if (w.rowStorage.size() < 3 * (size_t)stride_)
        w.rowStorage.resize(3 * (size_t)stride_, 0.f);
    if (w.counts.size() < (size_t)stride_)
    {
        w.counts.resize(stride_, 0);
        w.counts32.resize(stride_, 0);
        w.reach.resize(stride_, 0);
        w.hot.resize(stride_, 0);
    }
    // The points of the widest band, in whole vectors (locateRange stores four lanes at a time).
    const size_t maxPairs = (size_t)maxBand_ + 4 * 3 + 4;
    if (w.pairCell.size() < maxPairs)
    {
        w.pairCell.resize(maxPairs);
        w.pairFrac.resize(maxPairs);
    }
    // The dead cell may have been a hot cell of a larger plane.
    w.hot[deadCell()] = 0;
    w.groupFirst = -1;
    float* buf[3] = { w.rowStorage.data(), w.rowStorage.data() + stride_, w.rowStorage.data() + 2 * stride_ };
    int lo[3] = { cells_, cells_, cells_ }, hi[3] = { -1, -1, -1 };
    int peakLo[3] = { 0, 0, 0 }, peakHi[3] = { -1, -1, -1 };  // where collectPeaks looks (Worker::peakLo)
    auto voteInto = [&](int slot, int row) {
        lo[slot] = cells_;
        hi[slot] = -1;
        voteRow(w, row, buf[slot], lo[slot], hi[slot]);
        peakLo[slot] = w.peakLo;
        peakHi[slot] = w.peakHi;
    };
    // The rows stay zero between votes: each is cleared over the cells it touched.
    auto clearSlot = [&](int slot) {
        if (hi[slot] >= lo[slot])
            std::fill(buf[slot] + lo[slot], buf[slot] + hi[slot] + 1, 0.f);
        lo[slot] = cells_;
        hi[slot] = -1;
    };
    const int rows = g_.rows;
    const int last = rows - 1;
    voteInto(0, firstRow == 0 ? last : firstRow - 1);
    voteInto(1, firstRow);
    for (int row = firstRow; row < endRow; ++row)
    {
        const int k = row - firstRow;
        const int prevSlot = k % 3, curSlot = (k + 1) % 3, nextSlot = (k + 2) % 3;
        const bool wrapNext = row == last;
        voteInto(nextSlot, wrapNext ? 0 : row + 1);
        if (rows == 1)
            collectPeaks(w, row, buf[curSlot], false, buf[curSlot], buf[curSlot], false, peakLo[curSlot],
                         peakHi[curSlot]);
        else
            collectPeaks(w, row, buf[prevSlot], row == 0, buf[curSlot], buf[nextSlot], wrapNext, peakLo[curSlot],
                         peakHi[curSlot]);
        clearSlot(prevSlot);
    }
    for (int slot = 0; slot < 3; ++slot)
        clearSlot(slot);
}

std::vector<Range> HoughAccumulatorImpl::planeBlocks(int firstRow, int endRow) const
{
    // Four blocks per thread, the heaviest first (votePlane): the strong lines of a photograph
    // gather in a few rows (facades: near 0 and 90 degrees), so blocks of equal rows differ in cost
    // (building.png: 0.12 to 1.96 ms). Blocks of at least 64 rows keep the two extra rows of each
    // under 3 %; eight or sixteen per thread measured slower (those extra rows fall in the heavy
    // rows too).
    const int rows = endRow - firstRow;
    const int blocks = std::max(1, std::min(4 * getNumThreads(), rows / 64));
    std::vector<Range> ranges(blocks);
    for (int b = 0; b < blocks; ++b)
        ranges[b] = Range(firstRow + (int)((int64)rows * b / blocks), firstRow + (int)((int64)rows * (b + 1) / blocks));
    return ranges;
}

int HoughAccumulatorImpl::pointsInBins(int from, int to) const
{
    const int rows = g_.rows;
    int total = 0;
    for (int b = from; b < to;)
    {
        const int start = ((b % rows) + rows) % rows;
        const int len = std::min(to - b, rows - start);
        total += binStart_[start + len] - binStart_[start];
        b += len;
    }
    return total;
}

void HoughAccumulatorImpl::votePlane(size_t keep, float threshold, const std::vector<Range>& blocks, int firstWorker)
{
    const int count = (int)blocks.size();
    if ((int)workers_.size() < firstWorker + count)
        workers_.resize(firstWorker + count);
    /* The blocks in decreasing order of the points their rows' bands hold, each taken by the next
    free thread: the longest job first, so that the last ones to start are short and the threads end
    together. cv::parallel_for_ over the blocks themselves (TBB in Debian's OpenCV) gave each thread
    a contiguous half of them, and the half with the 90-degree lines of a facade finished last.
    Measured: building.png's Hough stage 52.1 -> 49.5 ms, the 1920x1080 facade's 103 -> 100 ms;
    the default search over ld_validate_search's first 100 large and 100 small scenes 5415 + 4562
    -> 5174 + 4337 ms. The order changes no peak: a block's peaks depend on its rows alone. */
    std::vector<std::pair<int, int>> order(count);
    for (int i = 0; i < count; ++i)
        order[i] = { -pointsInBins(blocks[i].start - g_.bandBins - 1, blocks[i].end + g_.bandBins + 1), i };
    std::sort(order.begin(), order.end());
    std::atomic<int> next(0);
    const int tasks = std::max(1, std::min(count, getNumThreads()));
    parallel_for_(Range(0, tasks), [&](const Range& r) {
        for (int t = r.start; t < r.end; ++t)
            for (int k; (k = next.fetch_add(1)) < count;)
            {
                const int i = order[k].second;
                Worker& w = workers_[firstWorker + i];
                w.keep = keep;
                w.threshold = threshold;
                w.pruned = threshold > 0.f;
                voteBlock(w, blocks[i].start, blocks[i].end);
            }
    }, (double)tasks);
    if (firstWorker == 0)
        peaks_.clear();
    for (int i = 0; i < count; ++i)
        peaks_.insert(peaks_.end(), workers_[firstWorker + i].peaks.begin(), workers_[firstWorker + i].peaks.end());
    activeWorkers_ = firstWorker + count;
}

double HoughAccumulatorImpl::vote(const CenteredEdges& edges, double k1, int maxLines, double minAngleSepDeg,
                              double minDistanceSep, std::vector<HoughPeak>& lines, float thresholdHint, bool preview)
{
    lines.clear();
    peaks_.clear();
    const size_t n = edges.size();
    if (n == 0)
        return 0.0;
    const float maxRadius = correctAndSort(edges, k1);
    halfCells_ = (int)std::ceil(maxRadius / g_.distanceStep) + 4;
    cells_ = 2 * halfCells_ + 1;
    stride_ = cells_ + 8;

    /* A plane has some 1e5 local maxima and the selection reaches a few hundred of them, so each
    block keeps only the `keep` strongest it has seen (addPeak), which lets a row be skipped with
    one compare per four cells. The lines are exactly those of keeping every peak when the N-th
    line chosen is at least every block's final threshold: every peak as strong was kept, and the
    greedy order never looks past it. Otherwise (fewer lines than N, or a selection that went
    deep), the plane is voted again keeping all. */
    const size_t keep = std::max<size_t>(1024, (size_t)maxLines * 64);
    /* The collection can also start at a threshold, the caller's hint, which lets voteRow skip
    most exact votes. When the N-th line ends below it, the plane is voted again, first at half
    the hint (a hint off by less than half still saves most exact votes), then keeping all: the
    same lines either way. */
    float threshold = std::max(0.f, thresholdHint);
    const int rows = g_.rows;
    const std::vector<Range> plane = planeBlocks(0, rows);
    for (int attempt = 0;; ++attempt)
    {
        if (preview && attempt == 0 && threshold <= 0.f && rows >= 8 * kPreviewRows)
        {
            /* No hint (the first p of a search): the rows from 0 and from 90 degrees, where the
            lines of most photographs gather, are voted first without a threshold, 32 rows each
            (3.2 degrees by default), one range per thread; 0.8 of the N-th line among their
            peaks then serves the other rows as a hint would. Like a hint, it only changes the
            time: when the N-th line of the whole plane ends below it, the plane is voted again.
            Measured on the first p: building.png 9.1 -> 7.0 ms, the 1920x1080 facade 25.4 ->
            17.1 ms (16 or 64 rows: no better). Two whole blocks (a quarter of the rows) instead:
            6.1 and 23 ms, the unthresholded strong rows costing more than the hint saves. */
            const int half = rows / 2;
            const std::vector<Range> previewBlocks = { Range(0, kPreviewRows), Range(half, half + kPreviewRows) };
            votePlane(keep, 0.f, previewBlocks, 0);
            const std::vector<HoughPeak> seen = selectLines(maxLines, minAngleSepDeg, minDistanceSep);
            if ((int)seen.size() == maxLines)
                threshold = 0.8f * seen.back().votes;
            std::vector<Range> rest = planeBlocks(kPreviewRows, half);
            const std::vector<Range> upper = planeBlocks(half + kPreviewRows, rows);
            rest.insert(rest.end(), upper.begin(), upper.end());
            votePlane(keep, threshold, rest, (int)previewBlocks.size());
        }
        else
            votePlane(keep, threshold, plane, 0);
        lines = selectLines(maxLines, minAngleSepDeg, minDistanceSep);
        bool pruned = false;
        float reached = 0.f;
        for (int b = 0; b < activeWorkers_; ++b)
            if (workers_[b].pruned)
            {
                pruned = true;
                reached = std::max(reached, workers_[b].threshold);
            }
        if (!pruned || ((int)lines.size() == maxLines && lines.back().votes >= reached))
            break;
        ++fallbacks_;
        if (attempt == 0 && threshold > 0.f)
            threshold *= 0.5f;
        else
        {
            votePlane(std::numeric_limits<size_t>::max() / 4, 0.f, plane, 0);
            lines = selectLines(maxLines, minAngleSepDeg, minDistanceSep);
            break;
        }
    }
    double score = 0.0;
    for (const HoughPeak& l : lines)
        score += l.votes;
    return score;
}

std::unique_ptr<HoughAccumulator> createHoughAccumulator(const HoughGeometry& geometry)
{
    return std::unique_ptr<HoughAccumulator>(new HoughAccumulatorImpl(geometry));
}

} // namespace LD_SIMD_NAMESPACE
} // namespace detail
} // namespace ld
} // namespace cv
