// The group bound of the Hough row kernels (hough_kernels.cpp): the points of eight rows' bands
// that may vote for a cell able to reach the threshold, found in one pass for the eight rows.
// Compiled for each instruction set with the row kernels (see hough_kernels.cpp and
// hough_kernels_sse41.cpp).
#include "hough_kernels_variant.hpp"

namespace cv::ld::detail::LD_SIMD_NAMESPACE {

/* Rows first ... first + kGroupRows - 1 bounded together, which spares most points of their bands
the per-row work of the bounded vote. From the middle row of the group, a point's distance d moves
by a bounded amount over the group's angles (see below), so in every row of the group it votes
within an interval of cells around its position at the middle row. The number of intervals
covering a cell bounds its votes in each row of the group (a weight is at most 1). Only the points
whose interval touches a cell whose bound reaches the threshold can vote for a cell that reaches
it, or have a nearest cell within 2 of one (the points voteHot votes), and only those are kept for
the rows of the group, in the order of the sorted arrays: each row then votes exactly the
additions, in the same order, that it votes from all the points, and the plane is the same bit
for bit (FastSearch tests compare with votes from scratch). What it saves: doc/performance.md,
"The Hough core's measurements". */
void prepareGroup(HoughWorker& w, const HoughGeometry& g, const SortedEdges& e, int first)
{
    w.groupFirst = first;
    w.grouped = false;
    const int rows = g.rows, band = g.bandBins;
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
        total += e.binStart[b + len] - e.binStart[b];
        ++nruns;
        j += len;
    }
    const int mid = (first + last) / 2;
    const float c = g.cosTable[mid], s = g.sinTable[mid];
    const float invStep = (float)(1.0 / g.distanceStep);
    const float offset = (float)e.halfCells;
    /* Over the group's rows, within h of the middle row's angle, d' = -t (t the coordinate along
    the line, |t'| <= radius), so |d - d(mid)| <= |t(mid)| h + radius h^2 / 2, in cells; with the
    plane's half width for the radius (a few tenths of a cell at most) and a margin for the
    rounding of the float positions (relative 1e-6, and 0.05 of a cell). */
    const double h = std::max(mid - first, last - mid) * g.angleStep;
    const float along = (float)(h / g.distanceStep * (1.0 + 1e-6));
    const float slack = (float)(e.halfCells * h * h / 2.0 * (1.0 + 1e-6) + 0.05);
    // The float sum of a cell in one row has at most as many terms as that row's band has points.
    const double margin = std::max(1e-3, 1.2e-7 * std::min(total, e.maxBand));
    const float level = (float)((w.threshold - 1e-3) / (1.0 + margin));
    const int topCell = e.stride - 1;
    if (w.gLo.size() < (size_t)total + 4)
    {
        w.gLo.resize(total + 4);
        w.gHi.resize(total + 4);
    }
    if (w.coverDiff.size() < (size_t)e.stride + 1)
        w.coverDiff.resize(e.stride + 1, 0);
    if (w.reachPrefix.size() < (size_t)e.stride + 2)
        w.reachPrefix.resize(e.stride + 2);
    int* diff = w.coverDiff.data();
    int* gLo = w.gLo.data();
    int* gHi = w.gHi.data();
    const float* sx = e.x.data();
    const float* sy = e.y.data();
    int minLo = topCell, maxHi = 0;
    int u = 0;
    for (int r = 0; r < nruns; ++r)
    {
        const int end = e.binStart[runs[r][1]];
        int k = e.binStart[runs[r][0]];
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
    additions, and the chain from one vector to the next is one addition. The same integer sums. */
    {
        const v_int32x4 zero = v_setzero_s32(), one = v_setall_s32(1), vlevel = v_setall_s32(levelCount);
        v_int32x4 carryCover = zero, carryReach = zero;
        for (; cell + 4 <= maxHi + 1; cell += 4)
        {
            v_int32x4 covered = v_load(diff + cell);
            v_store(diff + cell, zero);
            covered = covered + v_extract<3>(zero, covered);
            covered = covered + v_extract<2>(zero, covered) + carryCover;
            carryCover = v_broadcast_element<3>(covered);
            v_int32x4 r = (covered >= vlevel) & one;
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
    const float* sa = e.angle.data();
    for (int r = 0; r < nruns; ++r)
        for (int b = runs[r][0]; b < runs[r][1]; ++b)
        {
            w.gBinStart[runLocal[r] + (b - runs[r][0])] = kept;
            for (int k = e.binStart[b]; k < e.binStart[b + 1]; ++k, ++u)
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

} // namespace cv::ld::detail::LD_SIMD_NAMESPACE
