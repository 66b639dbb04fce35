// The edge points of one p as the Hough voting reads them: corrected (by the kernel of
// hough_correction.cpp) and sorted by angle bin, a counting sort in parallel stripes. Compiled once.
#include "hough_kernels.hpp"

namespace cv {
namespace ld {
namespace detail {

/* The points corrected with k1 and sorted by angle bin (a counting sort, stable: within a bin
the points keep their order), in stripes of points done in parallel: each stripe counts its own
bins, takes its offsets in each bin after the stripes before it, and places its points there,
which is the order of the serial sort. Returns the largest corrected radius. */
float SortedEdges::correctAndSort(const CenteredEdges& edges, double k1, const HoughGeometry& g,
                                  const HoughKernels& kernels)
{
    const size_t n = edges.size();
    const int rows = g.rows;
    const double step = g.angleStep;
    corrected.resize(n);
    bin.resize(n);
    x.resize(n + kPad);
    y.resize(n + kPad);
    angle.resize(n + kPad);
    const int stripes = (int)std::max<size_t>(1, std::min<size_t>((size_t)getNumThreads(), n / 16384));
    stripeCounts.assign((size_t)stripes * rows, 0);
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
            maxR2[t] = kernels.correct(edges, k1, begin, end, corrected);
            int* counts = stripeCounts.data() + (size_t)t * rows;
            const float* angles = corrected.angle.data();
            for (size_t i = begin; i < end; ++i)
            {
                int b = (int)(angles[i] / step + 0.5);
                if (b >= rows)
                    b -= rows;
                bin[i] = b;
                ++counts[b];
            }
        }
    }, (double)stripes);
    // Bin b starts after the smaller bins; within it, stripe t after the stripes before it.
    binStart.assign(rows + 1, 0);
    int total = 0;
    for (int b = 0; b < rows; ++b)
    {
        binStart[b] = total;
        for (int t = 0; t < stripes; ++t)
        {
            int& c = stripeCounts[(size_t)t * rows + b];
            const int count = c;
            c = total;
            total += count;
        }
    }
    binStart[rows] = total;
    // The most points a row's band holds: what a worker's buffers of points must take.
    maxBand = 0;
    for (int row = 0; row < rows; ++row)
        maxBand = std::max(maxBand, pointsInBins(row - g.bandBins, row + g.bandBins + 1, rows));
    parallel_for_(Range(0, stripes), [&](const Range& r) {
        for (int t = r.start; t < r.end; ++t)
        {
            size_t begin, end;
            stripeRange(t, begin, end);
            int* next = stripeCounts.data() + (size_t)t * rows;
            for (size_t i = begin; i < end; ++i)
            {
                const int k = next[bin[i]]++;
                x[k] = corrected.x[i];
                y[k] = corrected.y[i];
                angle[k] = corrected.angle[i];
            }
        }
    }, (double)stripes);
    for (size_t k = n; k < n + kPad; ++k)
    {
        x[k] = y[k] = 0.f;
        angle[k] = 1e6f;
    }
    return std::sqrt(*std::max_element(maxR2.begin(), maxR2.end()));
}

int SortedEdges::pointsInBins(int from, int to, int rows) const
{
    int total = 0;
    for (int b = from; b < to;)
    {
        const int start = ((b % rows) + rows) % rows;
        const int len = std::min(to - b, rows - start);
        total += binStart[start + len] - binStart[start];
        b += len;
    }
    return total;
}

} // namespace detail
} // namespace ld
} // namespace cv
