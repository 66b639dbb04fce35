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
    /** @p searchRadius: the radius that stands for r_max in p (a circular fisheye's disc,
    kImageCircleDisc of its image circle); 0 (default) is the r_max of the image. */
    HoughInput(InputArray points, InputArray orientations, Size imageSize, double searchRadius = 0);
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

//! houghDivisionLines on a prepared input; @p params must be valid. @p linesPerP, when given,
//! receives the N best lines of every p of the grid that was scored in full (empty elsewhere): the
//! joint estimate takes the lines of its p0 from them instead of voting that p again.
HoughResult houghDivisionLines(const HoughInput& in, const EstimationParams& params,
                               std::vector<std::vector<HoughLine>>* linesPerP = nullptr);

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
                        std::vector<double>& scores,
                        const std::function<void(const std::vector<int>&)>& scoreGridIndices,
                        const std::function<std::vector<double>(const std::vector<int>&)>& coarseScores);

/** The searched range of p grows while its best value lies at one of its ends: a lens whose p
lies past p_max (a full-frame fisheye: p of 4 to 6) or below p_min (pincushion, p < 0) is found
without the user guessing the range. Given the grid searched so far and its best p, fills
@p chunk with the parameters of the next stretch to vote (the range's own length past the end it
touches, on the same steps) and returns true, or returns false when the best p is inside the
range or the range has reached kMinSearchedP / kMaxSearchedP. */
bool nextSearchChunk(const std::vector<double>& grid, double best, const EstimationParams& params,
                     EstimationParams& chunk);
/** The stretch above the searched range (its own length, as nextSearchChunk's) when the curve is
a plateau over the range's top 0.5 in p, every score there within kPlateau (2 %) of the best,
though the best lies inside: the callers vote
it once, then grow the range by nextSearchChunk again; false otherwise. Why: values within 2 % of
the best are not told apart by the votes (the coarse-to-fine search scores every neighbour of such
a value for that reason, hough_search.cpp), so a plateau that reaches the top does not show where
the curve ends, and a full-frame fisheye's curve flattens into one from p of about 2.5 on
(fisheye640's 11-11-47: 4053 at 2.7, 4044 at 3.0; searched on, 4217 at 5.3, and p = 4.62 for a
lens of 4.2 where p = 2.70 stopped before: 1.61 -> 0.80 px). The curve of an image of noise rises
slowly with p, and chasing values within 2 % of the best took the search to p = 20
(doc/accuracy.md), but it does not level off: its top 0.5 dips more than 2 % below the best (a
320x240 image of uniform noise: 264 against 273), or it levels off far beyond the range asked for
(the same image: 333 to 335 from 11 to 12, the range grown to 12 by its best at the end). So only
at the top of the range asked for (params.pMax), and only once: past the stretch, only a best at
the end grows the range. */
bool plateauChunkAbove(const std::vector<double>& grid, const std::vector<double>& scores, double best,
                       const EstimationParams& params, EstimationParams& chunk);
//! The lowest p searched: p = -0.4 is kappa = 0.67, a pincushion stronger than any lens's (the fold
//! is at p = -0.5, Equation 8).
const double kMinSearchedP = -0.4;
/** The highest p searched: p = 20 is kappa = k1 r_max^2 = -0.95, the model's singular circle at
1.03 r_max. A lens that needs more has its singular circle inside the frame (a circular fisheye),
which no p expresses. */
const double kMaxSearchedP = 20.0;
//! Whether the search over @p grid (a grid of @p params's step) has reached kMaxSearchedP.
inline bool searchedToTheTop(const std::vector<double>& grid, const EstimationParams& params)
{
    return !grid.empty() && grid.back() >= kMaxSearchedP - 0.5 * params.pStep;
}
/** The disc a full-frame fisheye beyond the reach of p is estimated in when the whole frame's
search reached its top (estimation.cpp says why): the frame's inscribed disc, half its short side. */
inline double inscribedDiscRadius(Size size)
{
    return 0.5 * std::min(size.width, size.height);
}
//! How far past the largest p searched a refinement may go (refineStage3's runaway rule).
const double kBeyondSearchedP = 1.0;

/** The stretch of the grid above @p grid up to @p p (and kBeyondSearchedP more, at most
kMaxSearchedP), on the same spacing, in @p chunk; false when there is none. */
bool searchChunkUpTo(const std::vector<double>& grid, double p, const EstimationParams& params,
                     EstimationParams& chunk);

/** Extends the search of @p hough (on @p in, with @p params's grid) upwards to cover @p p (up to
kMaxSearchedP, and one p more, as far as the refinement may go past the range), then on while its
best lies at the end (nextSearchChunk). For a refinement that ran past the searched range. */
void extendSearchTo(HoughResult& hough, const HoughInput& in, const EstimationParams& params, double p);

/** Appends (or prepends) the scores of @p more to @p into, a stretch next to it on the same grid,
and takes its best p and lines when they beat the best so far. */
void mergeSearchChunk(HoughResult& into, const HoughResult& more);

} // namespace detail

/** Summed votes of the N best lines at one value of p (one slice of Algorithm 1), and those lines:
what houghDivisionLines evaluates for each p of its grid, voted over the whole plane without the
thresholds houghDivisionLines prunes its votes with. The reference the tests compare
houghDivisionLines's scores with (the same bit for bit).
Exported for the tests, not part of the public API. */
CV_EXPORTS double houghScoreAtP(InputArray points, InputArray orientations, Size imageSize, double p,
                                const EstimationParams& params, std::vector<HoughLine>& lines);

} // namespace ld
} // namespace cv

#endif
