// Stage 2b (end of §3 and start of §4): which edge points belong to each detected line.
#include "improved_hough.hpp"
#include <opencv2/core/hal/intrin.hpp>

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

//! Index of the lowest set bit of a non-zero mask.
inline int lowestBit(uint64 m)
{
#if defined(__GNUC__) || defined(__clang__)
    return __builtin_ctzll(m);
#else
    int n = 0;
    for (; !(m & 1); m >>= 1)
        ++n;
    return n;
#endif
}

#if CV_SIMD128
/* associate tests the points in blocks of kBlock consecutive ones of AssociationInput::cellOrder,
in cells of kCell px. On building.png the boxes of the blocks come near 3.5 % of the pairs of
points and lines (cells of 16 px: 3.7 %; blocks of 8 points: 2.5 %, of 32: 5.0 %); blocks of 8
were slower (more boxes to test), of 32 no faster. */
const int kBlock = 16;
const float kCell = 32.f;
//! See AssociationInput::prepare.
const int kSortLanes = 4;
#endif

} // namespace

namespace detail {

AssociationInput::AssociationInput(InputArray points, InputArray orientations)
    : pts(readPoints(points, "points"))
{
    const std::vector<float> angles = readScalars(orientations, "orientations");
    if (pts.size() != angles.size())
        CV_Error_(Error::StsUnmatchedSizes, ("points (%d) and orientations (%d) must have the same length",
                                             (int)pts.size(), (int)angles.size()));
    cosAngle.resize(angles.size());
    sinAngle.resize(angles.size());
    for (size_t i = 0; i < angles.size(); ++i)
    {
        cosAngle[i] = std::cos(angles[i]);
        sinAngle[i] = std::sin(angles[i]);
    }
    prepare();
}

AssociationInput::AssociationInput(std::vector<Point2f> points, std::vector<float> cosines, std::vector<float> sines)
    : pts(std::move(points)), cosAngle(std::move(cosines)), sinAngle(std::move(sines))
{
    CV_Assert(pts.size() == cosAngle.size() && pts.size() == sinAngle.size());
    prepare();
}

void AssociationInput::prepare()
{
    if (pts.empty())
        return;
    // Edge density over the region the edges cover (the image, as far as the association knows).
    const Rect2f box = boundingRect(pts);
    const double area = std::max(1.0, (double)box.width * box.height);
    density = (double)pts.size() / area;
    diagonal = std::hypot(box.width, box.height);
#if CV_SIMD128
    /* A counting sort by cell, stable, once for all the associations of these points. Cells grow
    where the points are spread far and thin: at most about four a point. Consecutive points often
    share a cell, and counting them one after the other would wait on the count just stored: four
    stretches of the points are sorted side by side, each with its own counts. */
    const size_t n = pts.size();
    float size = kCell;
    while (((double)box.width / size + 1.0) * ((double)box.height / size + 1.0) > 4.0 * (double)n + 4096.0)
        size *= 2.f;
    const int cols = (int)(box.width / size) + 1, rows = (int)(box.height / size) + 1;
    const size_t cells = (size_t)cols * rows;
    const float scale = 1.f / size;
    std::vector<int> cellOf(n), offset(kSortLanes * cells, 0);
    for (size_t i = 0; i < n; ++i)
    {   // std::max(0.f, NaN) is 0: a point that is not finite goes anywhere, no test accepts it
        const float x = (pts[i].x - box.x) * scale, y = (pts[i].y - box.y) * scale;
        cellOf[i] = (int)std::min(rows - 1.f, std::max(0.f, y)) * cols + (int)std::min(cols - 1.f, std::max(0.f, x));
    }
    size_t stretch[kSortLanes + 1];
    for (int l = 0; l <= kSortLanes; ++l)
        stretch[l] = n * l / kSortLanes;
    const size_t longest = n - stretch[kSortLanes - 1];
    for (size_t k = 0; k < longest; ++k)
        for (int l = 0; l < kSortLanes; ++l)
            if (stretch[l] + k < stretch[l + 1])
                ++offset[l * cells + cellOf[stretch[l] + k]];
    // Each cell's points: those of the first stretch, then of the second...
    int total = 0;
    for (size_t c = 0; c < cells; ++c)
        for (int l = 0; l < kSortLanes; ++l)
        {
            const int count = offset[l * cells + c];
            offset[l * cells + c] = total;
            total += count;
        }
    const size_t padded = (n + kBlock - 1) / kBlock * kBlock;
    cellOrder.resize(padded);
    for (size_t k = 0; k < longest; ++k)
        for (int l = 0; l < kSortLanes; ++l)
            if (stretch[l] + k < stretch[l + 1])
                cellOrder[offset[l * cells + cellOf[stretch[l] + k]]++] = (int)(stretch[l] + k);
    // The last block is filled with its last point again, which changes none of its tests.
    std::fill(cellOrder.begin() + n, cellOrder.end(), cellOrder[n - 1]);
    cellPoints.resize(padded);
    cellCos.resize(padded);
    cellSin.resize(padded);
    cellIndex.resize(n);
    for (size_t at = 0; at < padded; ++at)
    {
        const int i = cellOrder[at];
        cellPoints[at] = pts[i];
        cellCos[at] = cosAngle[i];
        cellSin[at] = sinAngle[i];
        if (at < n)
            cellIndex[i] = (int)at;
    }
#endif
}

std::vector<DetectedLine> associate(const AssociationInput& in, const DivisionModel& model,
                                    const std::vector<HoughLine>& lines, const EstimationParams& params)
{
    const std::vector<Point2f>& pts = in.pts;
    const std::vector<float>& cosAngle = in.cosAngle;
    const std::vector<float>& sinAngle = in.sinAngle;
    std::vector<DetectedLine> result;
    if (lines.empty() || pts.empty())
        return result;

    // Lines in centred coordinates: n . u + e = 0 with e = d + n . c.
    const size_t nl = lines.size();
    std::vector<double> nx(nl), ny(nl), e(nl);
    for (size_t j = 0; j < nl; ++j)
    {
        nx[j] = std::cos(lines[j].angle);
        ny[j] = std::sin(lines[j].angle);
        e[j] = lines[j].distance + nx[j] * model.center.x + ny[j] * model.center.y;
    }
    const double sinMaxAngle = std::sin(params.maxAngle * CV_PI / 180.0);
    const double sinMaxAngle2 = sinMaxAngle * sinMaxAngle;
    const double density = in.density, diagonal = in.diagonal;
    const double tests = (180.0 / params.angleStep) * (2.0 * diagonal / params.distanceStep) *
                         (std::floor((params.pMax - params.pMin) / params.pStep) + 1.0);
    const float fk1 = (float)model.k1, fk2 = (float)model.k2;

    /* Most points are far from every line. A float test finds the few that may be within max_d
    (with a margin that covers its rounding: under 3e-7 of the magnitudes added, taken 30 times
    over), and only those go through the exact test in double below, which decides alone: the
    result is that of the exact test on every point. */
    std::vector<float> fnx(nl), fny(nl), fe(nl);
    double magnitude = 0.0;
    for (size_t j = 0; j < nl; ++j)
    {
        fnx[j] = (float)nx[j];
        fny[j] = (float)ny[j];
        fe[j] = (float)e[j];
        magnitude = std::max(magnitude, std::abs(e[j]));
    }
    // The exact test of point i against the lines of @p candidates (a bit per line, or all):
    // lines left out are those the float tests put beyond max_d or max_angle, which the exact
    // loop would skip. Returns the line the point joins, or -1.
    auto exactTest = [&](size_t i, float ux, float uy, float r2, float g, float hxf, float hyf, uint64 candidates) {
        const double hx = hxf, hy = hyf;
        // The corrected normal (Update_orientation, see correctRangeForVoting in
        // hough_correction.cpp) matters only for points within max_d of some line: it is computed
        // for those alone. Its orientation is within max_angle of the line's, modulo pi, when the
        // sine of the angle between them is at most sin(max_angle): no arctangent needed.
        double cnx = 0.0, cny = 0.0, cnorm2 = -1.0;
        // The paper leaves open whether a point may join several lines; it joins the nearest
        // only, so that no point weighs twice in E(p) (Equation 11).
        int bestLine = -1;
        double bestDist = params.maxDistance;
        auto test = [&](size_t j) {
            const double dist = std::abs(nx[j] * hx + ny[j] * hy + e[j]);
            if (dist > bestDist)
                return;
            if (cnorm2 < 0.0)
            {
                const double ut = -(double)ux * sinAngle[i] + (double)uy * cosAngle[i];
                const double mu = -(2.0 * fk1 + 4.0 * fk2 * r2) * g * ut;
                cnx = cosAngle[i] + mu * uy;
                cny = sinAngle[i] - mu * ux;
                cnorm2 = cnx * cnx + cny * cny;
            }
            // |cross| > sin(max_angle) |n|, squared: no square root (hypot was a quarter of the
            // association's time in a profile of building.png).
            const double cross = cnx * ny[j] - cny * nx[j];
            if (cross * cross > sinMaxAngle2 * cnorm2)
                return;
            bestDist = dist;
            bestLine = (int)j;
        };
        if (nl <= 64)
        {   // the candidate lines in increasing order, as the full loop meets them
            for (uint64 m = candidates; m; m &= m - 1)
                test((size_t)lowestBit(m));
        }
        else
            for (size_t j = 0; j < nl; ++j)
                test(j);
        return bestLine;
    };
    const uint64 allLines = ~(uint64)0;
    const size_t n = pts.size();
    /* Stripes of points in parallel, each with its own member lists, concatenated in stripe
    order: every line's members are in point order, as a serial pass gives them. Stripes of
    at least 8192 points (a multiple of 4, for the vector loops) keep the overhead small. */
    const int stripes = (int)std::max<size_t>(1, std::min<size_t>((size_t)getNumThreads(), n / 8192));
    auto stripeBegin = [&](int t) { return t == stripes ? n : ((n * t / stripes) & ~(size_t)3); };
    std::vector<std::vector<std::vector<int>>> stripeMembers(stripes, std::vector<std::vector<int>>(nl));
#if CV_SIMD128
    // The corrected points u / (1 + k1 r^2 + k2 r^4) of p[0..3], in float as the exact test reads
    // them (u in float from the difference in double, as there).
    const v_float32x4 one = v_setall_f32(1.f), vk1 = v_setall_f32(fk1), vk2 = v_setall_f32(fk2);
#if CV_SIMD128_64F
    const v_float64x2 centerX = v_setall_f64(model.center.x), centerY = v_setall_f64(model.center.y);
#endif
    struct Corrected4
    {
        v_float32x4 ux, uy, r2, g, hx, hy;
    };
    auto correct4 = [&](const Point2f* p) {
#if CV_SIMD128_64F
        v_float32x4 px, py;
        v_load_deinterleave(&p->x, px, py);
        const v_float32x4 ux = v_cvt_f32(v_cvt_f64(px) - centerX, v_cvt_f64_high(px) - centerX);
        const v_float32x4 uy = v_cvt_f32(v_cvt_f64(py) - centerY, v_cvt_f64_high(py) - centerY);
#else
        alignas(16) float bux[4], buy[4];
        for (int k = 0; k < 4; ++k)
        {
            bux[k] = (float)(p[k].x - model.center.x);
            buy[k] = (float)(p[k].y - model.center.y);
        }
        const v_float32x4 ux = v_load_aligned(bux), uy = v_load_aligned(buy);
#endif
        const v_float32x4 r2 = ux * ux + uy * uy;
        const v_float32x4 g = one / (one + vk1 * r2 + vk2 * r2 * r2);
        return Corrected4{ ux, uy, r2, g, ux * g, uy * g };
    };
    /* The corrected points for the exact test: by index past 64 lines, else in the cell order
    (cellIndex finds them). Buffers of a few bytes a point are fresh memory at every call, whose
    page faults a virtual machine makes expensive (see large_buffers.cpp): no more than before. */
    const size_t padded = nl > 64 ? n : in.cellPoints.size();
    AutoBuffer<float> hxBuf(padded), hyBuf(padded);
    float* hxs = hxBuf.data();
    float* hys = hyBuf.data();
    const int* cellIndex = nl > 64 ? nullptr : in.cellIndex.data();
    std::vector<uint64> candidates(n, nl > 64 ? allLines : 0);
    if (nl > 64)
    {   // Past 64 lines the bits cannot name them all: every point takes the full loop.
        parallel_for_(Range(0, stripes), [&](const Range& range) {
            for (int t = range.start; t < range.end; ++t)
            {
                const size_t end = stripeBegin(t + 1);
                size_t i = stripeBegin(t);
                for (; i + 4 <= end; i += 4)
                {
                    const Corrected4 q = correct4(&pts[i]);
                    v_store(hxs + i, q.hx);
                    v_store(hys + i, q.hy);
                }
                for (; i < end; ++i)
                {
                    const float ux = (float)(pts[i].x - model.center.x), uy = (float)(pts[i].y - model.center.y);
                    const float r2 = ux * ux + uy * uy;
                    const float g = 1.f / (1.f + fk1 * r2 + fk2 * r2 * r2);
                    hxs[i] = ux * g;
                    hys[i] = uy * g;
                }
            }
        }, (double)stripes);
    }
    else
    {
        /* The points in blocks of kBlock consecutive ones of the cell order (compact, see
        AssociationInput::cellOrder), and a block tested against a line only when the box of
        its corrected points comes within the float test's limit of the line, with a margin for
        the rounding of the box's test (under 1.1e-6 of the magnitudes added): a block left out
        has no point the float test accepts, so the candidates are the same. On building.png 3.5 %
        of the pairs of points and lines are tested. */
        const std::vector<Point2f>& cellPoints = in.cellPoints;
        const std::vector<int>& cellOrder = in.cellOrder;
        const size_t blocks = padded / kBlock;
        auto blockBegin = [&](int t) { return blocks * t / stripes; };
        std::vector<Vec4f> boxes(blocks); // centre and half sizes
        std::vector<float> stripeReach(stripes, 0.f);
        parallel_for_(Range(0, stripes), [&](const Range& range) {
            const v_float32x4 inf = v_setall_f32(std::numeric_limits<float>::infinity());
            for (int t = range.start; t < range.end; ++t)
            {
                v_float32x4 vreach = v_setzero_f32();
                bool stripeNaN = false;
                for (size_t b = blockBegin(t); b < blockBegin(t + 1); ++b)
                {
                    v_float32x4 xlo = inf, ylo = inf, xhi = v_setzero_f32() - inf, yhi = xhi, nan = v_setzero_f32();
                    for (int k = 0; k < kBlock; k += 4)
                    {
                        const size_t i = b * kBlock + k;
                        const Corrected4 q = correct4(&cellPoints[i]);
                        v_store(hxs + i, q.hx);
                        v_store(hys + i, q.hy);
                        xlo = v_min(xlo, q.hx);
                        xhi = v_max(xhi, q.hx);
                        ylo = v_min(ylo, q.hy);
                        yhi = v_max(yhi, q.hy);
                        vreach = v_max(vreach, v_max(v_abs(q.hx), v_abs(q.hy)));
                        nan = nan | (q.hx != q.hx) | (q.hy != q.hy);
                    }
                    const float x0 = v_reduce_min(xlo), x1 = v_reduce_max(xhi);
                    const float y0 = v_reduce_min(ylo), y1 = v_reduce_max(yhi);
                    const float qnan = std::numeric_limits<float>::quiet_NaN();
                    // v_min and v_max do not say which operand they return with NaN: a block with
                    // NaN (a point no test accepts) gets a box of NaN, tested against every line
                    const bool hasNaN = v_signmask(nan) != 0;
                    stripeNaN |= hasNaN;
                    boxes[b] = hasNaN ? Vec4f(qnan, qnan, qnan, qnan)
                                      : Vec4f(x0 * 0.5f + x1 * 0.5f, y0 * 0.5f + y1 * 0.5f, x1 * 0.5f - x0 * 0.5f,
                                              y1 * 0.5f - y0 * 0.5f);
                }
                float reach = v_reduce_max(vreach);
                if (stripeNaN)
                {   // v_max may have lost values next to NaN: again, leaving NaN out
                    reach = 0.f;
                    for (size_t i = blockBegin(t) * kBlock; i < blockBegin(t + 1) * kBlock; ++i)
                        if (hxs[i] == hxs[i] && hys[i] == hys[i])
                            reach = std::max(reach, std::max(std::abs(hxs[i]), std::abs(hys[i])));
                }
                stripeReach[t] = reach;
            }
        }, (double)stripes);
        const float reach = *std::max_element(stripeReach.begin(), stripeReach.end());
        const float limitValue = (float)(params.maxDistance + 1e-5 * (2.0 * reach + magnitude) + 1e-3);
        const v_float32x4 limit = v_setall_f32(limitValue);
        const v_float32x4 boxLimit = v_setall_f32(limitValue + (float)(4e-6 * (2.0 * reach + magnitude)));
        // The lines in groups of four for the boxes' test; the padding's bits are masked.
        const size_t groups = (nl + 3) / 4;
        std::vector<float> gnx(4 * groups, 0.f), gny(gnx), ge(gnx);
        for (size_t j = 0; j < nl; ++j)
        {
            gnx[j] = fnx[j];
            gny[j] = fny[j];
            ge[j] = fe[j];
        }
        const uint64 lineMask = nl == 64 ? allLines : ((uint64)1 << nl) - 1;
        const v_float32x4 maxFloat = v_setall_f32(std::numeric_limits<float>::max());
        /* The float test of orientation. The exact test's corrected normal in float differs
        from its own (in double, from the same floats) by at most E = 1e-6 (1 + Q) a coordinate,
        Q = (|2 k1| + |4 k2| r^2) |g| (|ux| + |uy|)^2 (under 9 eps (1 + Q), from a few roundings),
        and its cross product with the line's normal by at most 2 E + 3e-7 (|cnx| + |cny|) (with
        the float normal of the line): a point whose float cross product exceeds
        sin(max_angle) |cn| by more than 4 E + 1e-6 (|cnx| + |cny|) is one the exact test turns
        away for its orientation, and needs no exact test for that line. A normal too short to
        have a direction in float passes, as NaN does. On building.png 5960 points are left of
        the 11337 the test of distance alone passes, and nearly all of them join a line. */
        const v_float32x4 twoK1 = v_setall_f32(2.f * fk1), fourK2 = v_setall_f32(4.f * fk2);
        const v_float32x4 sizeK1 = v_setall_f32(std::abs(2.f * fk1)), sizeK2 = v_setall_f32(std::abs(4.f * fk2));
        const v_float32x4 sinAngleUp = v_setall_f32((float)(sinMaxAngle * (1.0 + 1e-5)));
        const v_float32x4 roundingQ = v_setall_f32(4e-6f), roundingN = v_setall_f32(1e-6f);
        /* One block at a time: the lines its box comes near, then those lines' float tests on its
        points. A point's bits are all set by the stripe of its block, and the points of one
        cache line of candidates are neighbours in the image, in one stripe nearly always. */
        parallel_for_(Range(0, stripes), [&](const Range& range) {
            alignas(16) float blockNx[kBlock], blockNy[kBlock], blockSlack[kBlock];
            for (int t = range.start; t < range.end; ++t)
                for (size_t b = blockBegin(t); b < blockBegin(t + 1); ++b)
                {
                    const v_float32x4 cx = v_setall_f32(boxes[b][0]), cy = v_setall_f32(boxes[b][1]);
                    const v_float32x4 hw = v_setall_f32(boxes[b][2]), hh = v_setall_f32(boxes[b][3]);
                    uint64 near = 0;
                    for (size_t q = 0; q < groups; ++q)
                    {
                        const v_float32x4 lnx = v_load(gnx.data() + 4 * q), lny = v_load(gny.data() + 4 * q);
                        const v_float32x4 gap = v_abs(lnx * cx + lny * cy + v_load(ge.data() + 4 * q)) -
                                                (v_abs(lnx) * hw + v_abs(lny) * hh);
                        // a gap past the float range may be one that only rounded up to infinity
                        near |= (uint64)(~v_signmask((gap > boxLimit) & (gap <= maxFloat)) & 15) << (4 * q);
                    }
                    near &= lineMask;
                    if (!near)
                        continue;
                    const size_t first = b * kBlock;
                    for (int k = 0; k < kBlock; k += 4)
                    {   // the exact test's mu of opposite sign
                        const Corrected4 q = correct4(&cellPoints[first + k]);
                        const v_float32x4 c = v_load(in.cellCos.data() + first + k), s = v_load(in.cellSin.data() + first + k);
                        const v_float32x4 mu = (twoK1 + fourK2 * q.r2) * q.g * (q.uy * c - q.ux * s);
                        const v_float32x4 cnx = c - mu * q.uy, cny = s + mu * q.ux;
                        const v_float32x4 spread = v_abs(q.ux) + v_abs(q.uy);
                        const v_float32x4 size = (sizeK1 + sizeK2 * q.r2) * v_abs(q.g) * spread * spread;
                        v_store(blockNx + k, cnx);
                        v_store(blockNy + k, cny);
                        v_store(blockSlack + k, sinAngleUp * v_sqrt(cnx * cnx + cny * cny) + roundingQ * (one + size) +
                                                    roundingN * (v_abs(cnx) + v_abs(cny)));
                    }
                    for (uint64 m = near; m; m &= m - 1)
                    {
                        const int j = lowestBit(m);
                        const v_float32x4 lnx = v_setall_f32(fnx[j]), lny = v_setall_f32(fny[j]), le = v_setall_f32(fe[j]);
                        const uint64 bit = (uint64)1 << j;
                        for (int k = 0; k < kBlock; k += 4)
                        {
                            const size_t at = first + k;
                            const v_float32x4 dist = v_abs(lnx * v_load(hxs + at) + lny * v_load(hys + at) + le);
                            const v_float32x4 cross = v_abs(v_load(blockNx + k) * lny - v_load(blockNy + k) * lnx);
                            int bits = v_signmask(dist <= limit) & ~v_signmask(cross > v_load(blockSlack + k));
                            for (; bits; bits &= bits - 1)
                                candidates[cellOrder[at + lowestBit((uint64)bits)]] |= bit;
                        }
                    }
                }
        }, (double)stripes);
    }
    parallel_for_(Range(0, stripes), [&](const Range& range) {
        for (int t = range.start; t < range.end; ++t)
            for (size_t i = stripeBegin(t); i < stripeBegin(t + 1); ++i)
            {
                if (!candidates[i])
                    continue;
                const float ux = (float)(pts[i].x - model.center.x), uy = (float)(pts[i].y - model.center.y);
                const float r2 = ux * ux + uy * uy;
                const float g = 1.f / (1.f + fk1 * r2 + fk2 * r2 * r2);
                const size_t at = cellIndex ? (size_t)cellIndex[i] : i;
                const int best = exactTest(i, ux, uy, r2, g, hxs[at], hys[at], candidates[i]);
                if (best >= 0)
                    stripeMembers[t][best].push_back((int)i);
            }
    }, (double)stripes);
#else
    parallel_for_(Range(0, stripes), [&](const Range& range) {
        for (int t = range.start; t < range.end; ++t)
            for (size_t i = stripeBegin(t); i < stripeBegin(t + 1); ++i)
            {
                const float ux = (float)(pts[i].x - model.center.x), uy = (float)(pts[i].y - model.center.y);
                const float r2 = ux * ux + uy * uy;
                const float g = 1.f / (1.f + fk1 * r2 + fk2 * r2 * r2);
                const int best = exactTest(i, ux, uy, r2, g, ux * g, uy * g, allLines);
                if (best >= 0)
                    stripeMembers[t][best].push_back((int)i);
            }
    }, (double)stripes);
#endif
    std::vector<std::vector<int>> members(nl);
    for (size_t j = 0; j < nl; ++j)
        for (int t = 0; t < stripes; ++t)
            members[j].insert(members[j].end(), stripeMembers[t][j].begin(), stripeMembers[t][j].end());
    std::vector<char> side;
    for (size_t j = 0; j < nl; ++j)
    {
        // A straight edge has one polarity (dark to light on the same side). The two borders of
        // a thin stripe have the same orientation modulo pi and can both lie within max_d of one
        // line; they are told apart by the sign of the gradient along the line's normal, and the
        // minority side is dropped (the paper works modulo pi and does not say).
        const std::vector<int>& m = members[j];
        side.resize(m.size());
        int positive = 0;
        for (size_t q = 0; q < m.size(); ++q)
        {
            side[q] = nx[j] * cosAngle[m[q]] + ny[j] * sinAngle[m[q]] > 0;
            positive += side[q];
        }
        const bool keepPositive = 2 * positive >= (int)m.size();
        DetectedLine dl;
        dl.line = lines[j];
        dl.points.reserve(keepPositive ? positive : m.size() - positive);
        for (size_t q = 0; q < m.size(); ++q)
            if ((side[q] != 0) == keepPositive)
                dl.points.push_back(pts[m[q]]);
        if ((int)dl.points.size() < params.minLength)
            continue;
        if (!isSignificant(dl, density, diagonal, tests, params))
            continue;
        result.push_back(std::move(dl));
    }
    return result;
}

} // namespace detail

std::vector<DetectedLine> associateEdgePoints(InputArray points, InputArray orientations, const DivisionModel& model,
                                              const std::vector<HoughLine>& lines, const EstimationParams& params)
{
    params.validate();
    return detail::associate(detail::AssociationInput(points, orientations), model, lines, params);
}

} // namespace ld
} // namespace cv
