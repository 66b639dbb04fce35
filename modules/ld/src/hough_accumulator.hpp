// The (alpha, d) voting plane of the improved Hough transform for one value of p.
#ifndef OPENCV_LD_HOUGH_ACCUMULATOR_HPP
#define OPENCV_LD_HOUGH_ACCUMULATOR_HPP

#include "edge_correction.hpp"

namespace cv {
namespace ld {
namespace detail {

//! A local maximum of the voting plane: angle row, distance cell, votes.
struct HoughPeak
{
    float votes;
    int row;   //!< angle = row * angleStep, in [0, pi)
    int cell;  //!< distance from the centre = (cell - halfCells) * distanceStep
};

//! What every p shares: the angle rows and their cosines. Read-only once made, so one serves all
//! the threads of a search.
struct HoughGeometry
{
    HoughGeometry(double angleStepDeg, double distanceStep, double maxAngleDeg);
    double angleStep;     // radians
    double distanceStep;  // pixels
    double maxAngle;      // radians
    int rows;
    int bandBins;         // angle bins a point's votes can reach on each side
    std::vector<float> cosTable, sinTable;
};

/** Votes of corrected edge points in the (alpha, d) plane, with d measured from the distortion
centre, and the N strongest well-separated lines.

The plane is never stored whole. Each edge point votes only for angles within maxAngle of its own
orientation, so after a counting sort of the points by angle, one row (one angle) at a time
receives the votes of a narrow band of points, contiguous in the sorted arrays. Three consecutive
rows are enough to find the 3x3 local maxima, and a row of a few thousand floats stays in L1
cache: memory is O(rows + points) instead of the O(angles x distances x p) of a stored volume, and
the votes land in cache.

Angles wrap: the line (alpha + pi, d) is the line (alpha, -d), so row -1 is the last row with
its distance axis reversed; the distance axis is symmetric about 0 for that reason.

The rows are split into contiguous blocks voted in parallel (cv::parallel_for_), each block with
its own three rows, so that one p uses every core: a search that needs one p at a time (the
coarse-to-fine one) is not left with idle threads. Within an outer parallel loop the blocks run
one after the other. The peaks found, hence the lines, do not depend on the split.

Given a threshold, the rows are also bounded eight at a time (prepareGroup): one pass over the
points of the eight rows' bands finds those that may vote for a cell able to reach it, and the
rows see only those, with the same exact votes for every cell that matters.

An accumulator keeps its buffers from one vote to the next: a caller scoring several p allocates
once. Not thread-safe: one per concurrent caller. */
class HoughAccumulator
{
public:
    explicit HoughAccumulator(const HoughGeometry& geometry);

    /** Corrects @p edges with the one-parameter model k1 about their centre, votes them and
    returns the summed votes of the @p maxLines best local maxima that are not within
    (minAngleSepDeg, minDistanceSep) of a stronger one; @p lines receives them, strongest first.

    @p thresholdHint, when positive, is a guess of votes the N-th line will have at least (from a
    neighbouring p): the vote then skips the exact votes of the cells that cannot reach it, and if
    the guess proves wrong the plane is voted again without it. Without a hint, @p preview lets
    the vote find one itself from a few rows voted first; false votes the whole plane without a
    threshold, the reference the others are tested against. The lines do not depend on either,
    only the time does. */
    double vote(const CenteredEdges& edges, double k1, int maxLines, double minAngleSepDeg, double minDistanceSep,
                std::vector<HoughPeak>& lines, float thresholdHint = 0.f, bool preview = true);

    int rows() const { return g_.rows; }
    //! How many votes had to be redone without a threshold (for tests and benchmarks).
    int fallbacks() const { return fallbacks_; }
    double angleOfRow(int row) const { return row * g_.angleStep; }
    double distanceOfCell(int cell) const { return (cell - halfCells_) * g_.distanceStep; }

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

} // namespace detail
} // namespace ld
} // namespace cv

#endif
