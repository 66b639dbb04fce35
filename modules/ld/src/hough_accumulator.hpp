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

/** Votes of corrected edge points in the (alpha, d) plane, with d measured from the distortion
centre, and the N strongest well-separated lines.

The plane is never stored whole. Each edge point votes only for angles within maxAngle of its own
orientation, so after a counting sort of the points by angle, one row (one angle) at a time
receives the votes of a narrow band of points. Three consecutive rows are enough to find the 3x3
local maxima, and a row of a few thousand floats stays in L1 cache: memory is O(rows + points)
instead of the O(angles x distances x p) of a stored volume, and the votes land in cache.

Angles wrap: the line (alpha + pi, d) is the line (alpha, -d), so row -1 is the last row with
its distance axis reversed; the distance axis is symmetric about 0 for that reason. */
class HoughAccumulator
{
public:
    HoughAccumulator(double angleStepDeg, double distanceStep, double maxAngleDeg);

    /** Votes @p edges and returns the summed votes of the @p maxLines best local maxima that are
    not within (minAngleSepDeg, minDistanceSep) of a stronger one; @p lines receives them,
    strongest first. */
    double vote(const CorrectedEdges& edges, int maxLines, double minAngleSepDeg, double minDistanceSep,
                std::vector<HoughPeak>& lines);

    int rows() const { return rows_; }
    double angleOfRow(int row) const { return row * angleStep_; }
    double distanceOfCell(int cell) const { return (cell - halfCells_) * distanceStep_; }

private:
    void sortByAngle(const CorrectedEdges& edges);
    void voteRow(int row, float* plane, int& lo, int& hi) const;
    void collectPeaks(int row, const float* prev, bool prevFlipped, const float* cur, const float* next,
                      bool nextFlipped, int lo, int hi);
    std::vector<HoughPeak> selectLines(int maxLines, double minAngleSepDeg, double minDistanceSep);

    double angleStep_;     // radians
    double distanceStep_;  // pixels
    double maxAngle_;      // radians
    int rows_;
    int halfCells_ = 0;
    int cells_ = 0;
    int bandBins_;         // angle bins a point's votes can reach on each side

    std::vector<float> cosTable_, sinTable_;
    // points sorted by angle bin: bin b holds [binStart_[b], binStart_[b+1])
    std::vector<int> binStart_;
    std::vector<float> sx_, sy_, sangle_;
    std::vector<HoughPeak> peaks_;
};

} // namespace detail
} // namespace ld
} // namespace cv

#endif
