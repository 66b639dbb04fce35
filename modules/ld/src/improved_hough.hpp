// Internal interface of stage 2a, shared with the coarse-to-fine search and the association.
#ifndef OPENCV_LD_IMPROVED_HOUGH_HPP
#define OPENCV_LD_IMPROVED_HOUGH_HPP

#include "edge_correction.hpp"
#include <functional>

namespace cv {
namespace ld {
namespace detail {

//! Validated Hough input: points, orientations and their centred form.
struct HoughInput
{
    HoughInput(InputArray points, InputArray orientations, Size imageSize);
    //! Every @p step-th point of this input, in order (the coarse pass of coarseToFineSearch).
    HoughInput everyNthPoint(int step) const;
    Size imageSize;
    Point2d center;
    double rMax;
    std::vector<Point2f> pts;
    std::vector<float> angles;
    CenteredEdges centered;

private:
    HoughInput() = default;
};

std::vector<double> pGrid(const EstimationParams& params);

//! houghDivisionLines on a prepared input; @p params must be valid.
HoughResult houghDivisionLines(const HoughInput& in, const EstimationParams& params);

class HoughAccumulator;

//! One slice of Algorithm 1: the score of p and its N best lines (image coordinates), from the
//! whole plane voted without a threshold (the reference of the tests).
double scoreAtP(const HoughInput& in, double p, const EstimationParams& params, std::vector<HoughLine>& lines);
//! The same with a caller's accumulator, whose buffers serve from one p to the next, a threshold
//! hint for it and whether it may find one itself without (HoughAccumulator::vote).
double scoreAtP(const HoughInput& in, double p, const EstimationParams& params, HoughAccumulator& acc,
                std::vector<HoughLine>& lines, float thresholdHint = 0.f, bool preview = true);

/** Which edge points the coarse pass of coarseToFineSearch votes: every fourth, and on images of
more than 62500 edge points every (points / 12500)-th up to every eighth: some 12500 points or
more, whose lines have as many points as the quarter of a smaller image's (hough_search.cpp gives
the errors measured). */
inline int coarseSampleStep(size_t points) { return std::max(4, std::min(8, (int)(points / 12500))); }

/** Coarse-to-fine search for the best p of the grid: calls @p scoreGridIndices for the indices it
wants scored (they land in scores / lines) and leaves the rest NaN. Its coarse pass ranks values
of p by @p coarseScores, which returns, for the indices given, the scores of every
coarseSampleStep()-th edge point (the search's own estimates: never reported). */
void coarseToFineSearch(const HoughInput& in, const std::vector<double>& grid, const EstimationParams& params,
                        std::vector<double>& scores, std::vector<std::vector<HoughLine>>& lines,
                        const std::function<void(const std::vector<int>&)>& scoreGridIndices,
                        const std::function<std::vector<double>(const std::vector<int>&)>& coarseScores);

} // namespace detail
} // namespace ld
} // namespace cv

#endif
