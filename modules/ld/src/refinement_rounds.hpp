// Stage 3's rounds of re-association (refinement alternated with stage 2b) and the rules that
// judge their result: shared by the estimate of one image and the joint estimate, so that a joint
// estimate of one image is that image's estimate.
#ifndef OPENCV_LD_REFINEMENT_ROUNDS_HPP
#define OPENCV_LD_REFINEMENT_ROUNDS_HPP

#include "precomp.hpp"

namespace cv {
namespace ld {
namespace detail {

//! Rounds of re-association and refinement after the first refinement (see estimation.cpp).
const int kMaxAssociationRounds = 8;
//! They stop when p moves less than this between two rounds.
const double kAssociationTolerance = 1e-6;
//! A refined p this close to the fold -0.5, or this far above p_max, means the lines were not lines.
const double kFoldMargin = 0.01;
const double kBeyondRange = 1.0;
//! ... and so does a refined p farther than this from the Hough's p0 (or 3 grid steps if more).
const double kMaxRefineShift = 0.5;
//! A line whose residual is this many times the median one is inconsistent (dropInconsistentLines).
const double kOutlierFactor = 4.0;
//! Residual (px^2) below which no line is rejected: 0.14 px RMS, straight for any purpose.
const double kStraightEnough = 0.02;

//! The lines of @p lines refitted to their points at @p model, with their Hough votes: where the
//! next round's association looks for points.
inline std::vector<HoughLine> refittedLines(const std::vector<DetectedLine>& lines, const DivisionModel& model)
{
    std::vector<HoughLine> refitted;
    refitted.reserve(lines.size());
    for (const DetectedLine& l : lines)
    {
        HoughLine h = fitCorrectedLine(l.points, model);
        h.votes = l.line.votes;
        refitted.push_back(h);
    }
    return refitted;
}

} // namespace detail
} // namespace ld
} // namespace cv

#endif
