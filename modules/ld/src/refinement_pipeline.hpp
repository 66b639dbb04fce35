// Stage 3 as the estimates run it: refinement alternated with stage 2b, the lines that disagree
// left out, the solver cross-check, the extended models, the runaway rule and the model's
// uncertainty. One definition for the estimate of one image and the joint estimate, so that the
// estimate of one image is the joint estimate of that image by construction.
#ifndef OPENCV_LD_REFINEMENT_PIPELINE_HPP
#define OPENCV_LD_REFINEMENT_PIPELINE_HPP

#include "precomp.hpp"
#include <functional>

namespace cv {
namespace ld {
namespace detail {

/** Rounds of re-association and refinement after the first refinement, at most. They stop when p
settles or comes back to the p of an earlier round (AssociationRounds; refineStage3 says why a
cycle ends them), so this bound only ends a slow creep. Measured over the 17 evaluation sets
(doc/accuracy.md), with the cycles ended: 82 % of 322 one-parameter runs settle within 8 rounds
and 91 % within 12. The earlier bound of 8 stopped p where it still moved by 0.01 a round
(building.png: 2.625 -> 2.650 in its last two). */
const int kMaxAssociationRounds = 12;
//! They stop when p moves less than this between two rounds, or returns within it to an earlier p.
const double kAssociationTolerance = 1e-6;

/** When the rounds of re-association and refinement end (refineStage3): when a round's p comes
within kAssociationTolerance of the p of any round before it, the one just before (p settled) or
an earlier one (a cycle), or after kMaxAssociationRounds rounds. */
class AssociationRounds
{
public:
    //! @p p the refinement's p before the first round
    explicit AssociationRounds(double p) : ps_{ p } {}
    //! Records the p of the next round; true when the rounds end with it.
    bool endAt(double p)
    {
        bool back = false;
        for (double q : ps_)
            back = back || std::abs(p - q) <= kAssociationTolerance;
        ps_.push_back(p);
        return back || rounds() >= kMaxAssociationRounds;
    }
    int rounds() const { return (int)ps_.size() - 1; }

private:
    std::vector<double> ps_;
};

/** A one-parameter kappa = k1 r_max^2 at or below this is a lens one parameter cannot follow to
the corners: fitted to an equidistant or equisolid fisheye projection (r = f theta, r = 2 f sin
theta/2; most fisheyes and action cameras are close to one of them), the best division model leaves
0.1 % of r_max of residual at kappa = -0.4 (60 degrees from the axis to the corner), about the edge
points' own noise at r_max = 600 px, growing as kappa^2 beyond (0.2 % at -0.56, 0.4 % at -0.75).
Such a lens is fitted with k2 and the centre too, in one photo or several, and they are kept where
its lines determine them and predict held-out lines better than one parameter (refineStage3). A
stereographic lens is a division model exactly: its held-out lines prefer the extension only by
chance, and then it costs the extended model's noise. */
const double kStrongBarrelKappa = -0.4;
/** A lens of any other strength is fitted with the second term about the image centre
(MODEL_K1K2) too: a rectilinear lens's distortion is the polynomial of its optics (Brown's model,
OpenCV's k1, k2), which no one-parameter division model is; their r^4 terms differ (by a factor 3
for OpenCV's k1 alone), and action-camera photos re-lensed to k1 = -0.1 over 100 degrees put the
best division model 0.98 px from it (doc/accuracy.md). Over at least this many photos the term is
kept on the strong lenses' terms (the held-out photos' lines prefer it, z > 0): across photos the
lens is what they share, and the cross-validation holds out whole photos (refineStage3). The
centre stays fixed: a mild lens's lines barely determine it (one photo's corner uncertainty 1.8 to
3.1 px with it, 0.3 without). */
const int kSecondTermPhotos = 2;
/** In one photo the term is kept only when its held-out lines prefer it beyond chance: the
signed-rank z of their gains above this, a one-sided test at 2.5 %. The halves of one photo are
alternate lines of one scene: a bent sheet or a curved facade that the term straightens lies in
both halves, so a z merely above 0 follows the scene about as often as the lens. Measured on the
re-lensed action-camera photos (21 each, doc/accuracy.md), median (worst) whole-image error with
one parameter / with z > 0 / with this bar: k1 = -0.1 (floor 0.98 px) 2.47 (4.18) / 1.22 (8.32) /
1.22 (3.12); no distortion 0.32 / 0.51 / 0.32; pincushion k1 = 0.05 (floor 0.18) 0.77 / 0.96 /
0.86; barrel k1 = -0.05 (floor 0.22) 0.77 / 0.88 / 0.88. The same bar keeps the term of a lens that
is not strong barrel, in one photo or several, where its corners are not determined
(kMaxExtendedCornerStd): lines that tell the models apart beyond chance show the one-parameter
model's bias, and the verdict flags the model by its corners (refineStage3). */
const double kSinglePhotoSecondTermZ = 1.96;
/** A joint estimate of a lens that is not strong barrel frees the centre too where the held-out
photos' lines prefer it beyond chance: the signed-rank z of their gains over the model without it
above this, a one-sided test at 2.5 %, as for one photo's second term. A camera's optical axis
misses the image centre by a few pixels to a few percent of the frame (OpenCV's 640x480 stereo
samples: 23 px and 11 px), which a fixed centre turns into an error of p that several photos' lines see.
But a mild lens moves its lines little for a move of its centre, so the centre's own noise there
is large beside the bias it removes: a lens centred exactly (re-lensed photos) gained nothing and
lost up to 0.3 px whenever the z merely leaned positive. */
const double kJointCentreZ = 1.96;
/** A strong lens's extended model replaces the one-parameter one only while one standard deviation
of it moves no corner by more than this (px): the verdict's bound on a model's uncertainty
(estimate_confidence.cpp), so the second term never trades the one-parameter model's bias for an
extrapolation the lines do not support. Such a lens's lines want the term as a rule (its floor), so
their preference alone does not decide; a milder lens's lines want it beyond chance only when one
parameter misses what they see, and then that decides (kSinglePhotoSecondTermZ). The extended
model asked for (`--model`) is kept whatever its corners, with its verdict. */
const double kMaxExtendedCornerStd = 1.0;

//! One image's part in stage 3: its edge points, prepared once, and its lines.
struct ImageLines
{
    const AssociationInput* edges = nullptr;
    std::vector<DetectedLine> lines; //!< in: associated at p0; out: the final ones, fitted at the model
};

//! What stage 3 found, for the report.
struct Stage3Outcome
{
    RefinementResult chosen;        //!< the model returned, its E(p0) and E over the final lines
    RefinementResult newton, ceres; //!< each solver's run (iterations 0 when it did not run)
    int producedBy = REFINE_NEWTON; //!< REFINE_NEWTON or REFINE_CERES: the solver of `chosen`
    int modelKind = MODEL_K1;       //!< the model of `chosen` (MODEL_K1 after a fallback)
    double rMax = 0;                //!< r_max about the chosen model's centre (the disc's radius in a disc)
    double searchRadius = 0;        //!< the disc's radius p was measured about (0: the whole frame)
    double imageCircleRadius = 0;   //!< the circular fisheye's image circle it lies in (0: none)
    //! Each final line's own preferred p (NaN where it has no minimum),
    //! over all images in order.
    std::vector<double> lineP;
    double pStd = 0;                //!< standard deviation of p (see uncertainty in the .cpp)
    Point2d centerStd;              //!< of the centre (extended models; 0 for k1)
    double k2Std = 0;               //!< of k2 (MODEL_K1K2_CENTER, MODEL_K1K2; 0 otherwise)
    //! Extended models: what their uncertainty moves the farthest corner by, px (-1: not computed,
    //! the one-parameter figure of estimate_confidence.cpp applies)
    double cornerStd = -1;
    //! What the model's uncertainty moves the photo's pixels by, RMS over the frame (the grid of
    //! FrameDisplacement, refinement_pipeline.cpp), px: the unit of the whole-image error
    double imageStd = -1;
    Size imageSize;
    double agreement = 1;           //!< sqrt of the reduced chi-square of the lines' own p
    //! the extended model was chosen by the rule for strong barrel lenses (not asked for), or that
    //! rule fitted one and kept the one-parameter model
    bool automaticModel = false;
    //! with searchFurther: the p beyond the searched range the refinement went to (NaN: it did not);
    //! the rest of the outcome is then unset
    double searchFurtherTo = std::numeric_limits<double>::quiet_NaN();
    //! with restartOnRunaway: the p inside the searched range the refinement ran away to (NaN: it
    //! did not), and the "no lines found" message it would have thrown; the rest is then unset
    double ranAwayTo = std::numeric_limits<double>::quiet_NaN();
    String runawayMessage;
    std::vector<String> warnings;
};

/** Refuses, before any work, what a build without Ceres cannot do (the Ceres refinement, the models
past k1), saying what to do: so that such a build fails fast. */
void refuseWithoutCeres(const EstimationParams& params);

/** Stage 3 on the lines of every image together, starting from the grid value @p p0 about the
image centre of @p size: see refinement_pipeline.cpp for the rules. @p pSearched is the range of p
the Hough stage searched (the runaway rule); p is about @p searchRadius (a circular fisheye's disc,
see HoughInput), or about the image's r_max when it is 0. Throws "no lines found" (StsObjectNotFound) when the
lines are not straight lines under one distortion. With the one-parameter model asked for and
Ceres there, a lens with kappa <= kStrongBarrelKappa is fitted with k2 and the centre as well,
which are kept when they are determined (corner uncertainty at most kMaxExtendedCornerStd),
predict held-out lines better than one parameter does (cross-validation) and the fit does not run
off; so is any other lens, with k2 about the image centre, on the same terms over kSecondTermPhotos
images or more and in one image when its held-out lines want it significantly
(kSinglePhotoSecondTermZ), and, determined or not, wherever they want it that much; a joint
estimate of such a lens then tries the centre as well, kept where determined and wanted at
kJointCentreZ;
Stage3Outcome::automaticModel says the rule ran. With @p searchFurther, a refinement that runs
past the end of a searched range that
could still grow (below kMaxSearchedP) returns at once with searchFurtherTo set, instead of
"no lines found": the caller searches up to there and calls again. With @p restartOnRunaway, a
refinement that runs away inside the range returns at once with ranAwayTo set: the caller starts
again from the scored p nearest to it (restartAfterRunaway), once. */
Stage3Outcome refineStage3(std::vector<ImageLines>& images, double p0, Size size, Vec2d pSearched,
                           const EstimationParams& params, double searchRadius = 0, bool searchFurther = false,
                           bool restartOnRunaway = false);

/** Where stage 3 starts again after its lines ran away from the Hough peak @p p0 to
out.ranAwayTo inside the searched range (refineStage3 says why): the scored value of @p grid
nearest to where they went, with in @p note the warning the estimate then carries. Throws "no lines
found" (out.runawayMessage) when that value is p0 itself. The single and the joint estimate both
restart through it, once. */
double restartAfterRunaway(const Stage3Outcome& out, const std::vector<double>& grid, const std::vector<double>& scores,
                           double p0, String& note);

/** Fills @p report from stage 3's outcome: the model's fields (p, k1, E, lines' counts, which
solver and model produced it), its uncertainty, the evidence and the verdict (estimate_confidence.cpp).
report.lines (final), p0, pValues, houghScores and imageSize must already be set, and
report.evidence.peakProminence, when the caller knows the curve better than houghScores shows it
(the coarse pass), else -1. @p out is in the photo's pixels; @p workingPixel is how many of them
one pixel of the size the estimate worked at spans (WorkingScale::factor, working_scale.cpp): the
verdict's bound in pixels is one of those. */
void fillReport(EstimationReport& report, const Stage3Outcome& out, const EstimationParams& params,
                double workingPixel = 1.0);

/** The note an estimate of a circular fisheye carries: the image circle found, the disc used,
kappa, and where the model's singular circle lies (inside the frame: no p, the correction is
defined inside it and framed to a field of view). */
String imageCircleNote(const EstimationReport& report, const DivisionModel& model);

/** The note an estimate made in the frame's inscribed disc carries (a full-frame fisheye beyond
the division model of the whole frame, estimation.cpp): why, the disc, kappa, and where the model's
singular circle lies. */
String inscribedDiscNote(const EstimationReport& report, const DivisionModel& model);

/** The relief of a Hough score curve, 1 - lowest / best (0 for an empty one); where @p scores has
gaps (the coarse-to-fine search), @p coarse (HoughResult::coarseScores) and interpolation fill them. */
double peakProminence(const std::vector<double>& scores, const std::vector<double>& coarse);
//! A score curve flat within this fraction over the searched range has no real peak: the relief
//! under which the coarse-to-fine search too stops trusting a curve (hough_search.cpp).
const double kMinProminence = 0.15;

/** Where else stage 3 starts when the Hough score curve has no real peak (relief under
kMinProminence, peakProminence): the other local maxima of the scored values of @p grid, strongest
first, each more than 3 steps from p0 and from those taken, at most kMaxAlternativeStarts of them.
Empty when the curve has a peak: then p0 is the estimate's only start. The caller runs stage 3 from
each (associating the lines of that value of p) and keeps the run mostConsistentRun chooses. */
std::vector<double> flatCurveStarts(const std::vector<double>& grid, const std::vector<double>& scores,
                                    const std::vector<double>& coarse, double p0, const EstimationParams& params);
//! At most this many starts besides p0 (flatCurveStarts): a flat curve has a maximum of noise
//! every few steps, and the lines' p lies within the runaway distance of one of the strongest.
const int kMaxAlternativeStarts = 4;

/** Stage 3 from the other starts of a flat curve (flatCurveStarts): @p runs and @p ran hold the
run from p0 and its start; @p runFrom(start) associates the lines of one more start and returns
stage 3's outcome from it (the caller keeps those lines, in the order of the runs). A start whose
lines are not lines ("no lines found") is left out. Returns the index of the run that
mostConsistentRun chooses. */
size_t runFromFlatCurveStarts(std::vector<Stage3Outcome>& runs, std::vector<double>& ran,
                              const std::vector<double>& others,
                              const std::function<Stage3Outcome(double)>& runFrom);

/** Of stage 3's runs from the starts @p starts (runs[0] from the grid's best p0, flatCurveStarts
for the rest), the one whose lines agree best with one distortion: the smallest Birge ratio
(Stage3Outcome::agreement), among the runs with at least kMinLinesToCompare lines (runs[0] always
counts). Its warnings get a note of the starts and the choice. Returns its index. */
size_t mostConsistentRun(std::vector<Stage3Outcome>& runs, const std::vector<double>& starts);
/** A run's Birge ratio is compared only over this many lines or more: the reduced chi-square of
nu = lines - 1 degrees of freedom scatters by sqrt(2 / nu) of itself, half of it at nu = 8, so
that two runs' ratios that differ by a factor of 2 (their chi-squares by 4) differ beyond it. */
const int kMinLinesToCompare = 9;

/** How far stage 3 may move p from the Hough value p0 before it declares the lines not lines:
max(0.5, 3 grid steps) of 1 + p0. The grid puts p0 within half a step of the best p when the
lines are lines, so a refinement that travels several steps found something else to straighten;
the move is measured relative to the corrected frame, since p is the relative growth of r_max
(Equation 5): the same bound holds for an action camera at p = 0.5 and a fisheye at p = 5. */
double runawayShift(double p0, const EstimationParams& params);

/** The start of a one-parameter refinement (refineDivisionNewton, refineDivisionCeres) checked:
@p params valid, @p p0 finite and > -0.5, @p rMax finite and positive (StsOutOfRange). */
void checkRefinementStart(double p0, double rMax, const EstimationParams& params);

//! Throws the "no lines found" exception (StsObjectNotFound) with its reason.
[[noreturn]] void throwNoLinesFound(const char* why);

} // namespace detail
} // namespace ld
} // namespace cv

#endif
