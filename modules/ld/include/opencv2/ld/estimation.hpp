#ifndef OPENCV_LD_ESTIMATION_HPP
#define OPENCV_LD_ESTIMATION_HPP

#include <opencv2/core.hpp>
#include <opencv2/ld/division_model.hpp>
#include <opencv2/ld/hough.hpp>
#include <opencv2/ld/params.hpp>
#include <opencv2/ld/refinement.hpp>

namespace cv {
namespace ld {

//! @addtogroup ld
//! @{

//! Wall time of each stage of an estimate, in milliseconds (stage 4, the correction, is the
//! caller's: ld_correct times it itself).
struct CV_EXPORTS_W_SIMPLE StageTimings
{
    CV_WRAP StageTimings() : edges(0), hough(0), association(0), refine(0), total(0) {}
    CV_PROP_RW double edges;       //!< stage 1
    CV_PROP_RW double hough;       //!< stage 2, voting and line selection
    CV_PROP_RW double association; //!< stage 2, points to lines
    CV_PROP_RW double refine;      //!< stage 3
    CV_PROP_RW double total;       //!< the whole estimate (stages 1-3), image I/O excluded
};

/** @brief What an estimate rests on (doc/confidence.md explains each figure and what to do about it). */
struct CV_EXPORTS_W_SIMPLE EstimationEvidence
{
    CV_WRAP EstimationEvidence()
        : reach(0), lineAgreement(1), lineSpreadP(0), peakProminence(0), pSearchedMin(0),
          pSearchedMax(0), atRangeEnd(false)
    {
    }
    /** How far from the distortion centre the lines' points reach, as a fraction of r_max (the 90th
    percentile of their radii): lines near the centre say little about p, since a radial distortion
    displaces a point by about r^3. */
    CV_PROP_RW double reach;
    /** How much the lines agree: the square root of the reduced chi-square of each line's own p about
    the model's, each in units of its own standard deviation. 1: they agree as well as their noise
    allows; 3 and more: they disagree (curved structures, a lens the model fits poorly). */
    CV_PROP_RW double lineAgreement;
    //! The spread of the p each line alone prefers (1.4826 x their median absolute deviation).
    CV_PROP_RW double lineSpreadP;
    /** How much the Hough peak stands out of its score curve: its relief, 1 - (lowest score / best
    score) over the searched range. Under 0.15 the curve is flat and its maximum says little. */
    CV_PROP_RW double peakProminence;
    CV_PROP_RW double pSearchedMin; //!< the range of p the Hough stage searched (it extends the
    CV_PROP_RW double pSearchedMax; //!< parameters' range while the best p is at its end)
    CV_PROP_RW bool atRangeEnd;     //!< the best p of the grid is at the end of the searched range
};

/** @brief Everything an estimate found out, for reports, plots and debugging. */
struct CV_EXPORTS_W_SIMPLE EstimationReport
{
    CV_WRAP EstimationReport();
    CV_PROP_RW bool linesFound;     //!< false: no usable line, the estimate threw "no lines found"
    CV_PROP_RW Size imageSize;
    /** the size the estimate worked at: imageSize, or a large photo halved until its diagonal is
    at most 1621 px (EstimationParams::reduceLargeImages); every figure in pixels is imageSize's */
    CV_PROP_RW Size workingSize;
    CV_PROP_RW double rMax;         //!< r_max of the image about the centre
    CV_PROP_RW double p0;           //!< best p of the Hough grid (p about searchRadius)
    /** refined p (Equation 5, about rMax); NaN when the lens has no p: its singular circle lies
    inside the frame (kappa <= -1, a circular fisheye), see kappa */
    CV_PROP_RW double p;
    CV_PROP_RW double k1;           //!< refined k1
    CV_PROP_RW double kappa;        //!< k1 r_max^2 about rMax: defined for every lens (p = -kappa / (1 + kappa))
    CV_PROP_RW double kappaStd;     //!< standard deviation of kappa
    /** the radius p0, pValues, the Hough curve and the evidence's p are measured about: rMax, or
    for a circular fisheye the disc of 0.8 of its image circle that the estimate used */
    CV_PROP_RW double searchRadius;
    CV_PROP_RW double imageCircleRadius; //!< a circular fisheye's image circle (px about the centre); 0 when none
    CV_PROP_RW double error0;       //!< E(p0), px^2 (Equation 11)
    CV_PROP_RW double error;        //!< E(p), px^2
    CV_PROP_RW int numEdgePoints;   //!< edge points from stage 1
    CV_PROP_RW int numLines;        //!< lines kept after association (Nl)
    CV_PROP_RW int numPoints;       //!< points on those lines
    CV_PROP_RW std::vector<DetectedLine> lines; //!< the kept lines, corrected at p, with their points
    CV_PROP_RW std::vector<double> pValues;     //!< the Hough p grid
    CV_PROP_RW std::vector<double> houghScores; //!< Figure 1: summed votes of the N best lines per p
    CV_PROP_RW RefinementResult newton;         //!< Newton's refinement (when it ran)
    CV_PROP_RW RefinementResult ceres;          //!< Ceres's refinement (when it ran)
    CV_PROP_RW std::vector<String> warnings;    //!< each reason to doubt the result, as a sentence, and
                                                //!< other notes (e.g. the two refinements disagree)
    CV_PROP_RW StageTimings timings;
    CV_PROP_RW int refinedBy;      //!< the RefineMethod whose solver produced the model (NEWTON or CERES)
    CV_PROP_RW int fittedModel;    //!< the DistortionModelKind of the model returned (MODEL_K1 after a fallback)
    CV_PROP_RW double pStd;        //!< standard deviation of p (doc/confidence.md); NaN where p is
    CV_PROP_RW double cornerStd;   //!< what one pStd moves the farthest corner's source pixel by, px
    //! the same over the frame: RMS over a 9x7 grid (rings over a circular fisheye's disc), px; the
    //! figure the verdict judges a strong lens's extended model by (doc/confidence.md)
    CV_PROP_RW double imageStd;
    CV_PROP_RW Point2d centerStd;  //!< standard deviation of the centre (extended models; 0 for k1)
    CV_PROP_RW double k2Std;       //!< standard deviation of k2 (MODEL_K1K2_CENTER, MODEL_K1K2; 0 otherwise)
    CV_PROP_RW EstimationEvidence evidence;
    /** false when a reason to doubt the model was found; each reason is a sentence in warnings. */
    CV_PROP_RW bool reliable;
};

/** @brief Estimates the division model of a photograph from its distorted straight lines: the
whole method of the paper (stages 1-3 of Table 1).

@param image 1, 3 or 4 channels (gray, BGR, BGRA) of CV_8U, CV_16U or CV_32F, at least 8x8. The
       same picture gives the same model in every depth: a CV_32F image holding an 8- or 16-bit
       picture's levels (x/255 or x/65535, or the whole numbers themselves) is read as that picture.
@param params estimation parameters (validated first: a bad one throws, naming it).
@param report optional; filled with p0, p, E(p0), E(p), the lines, the score curve, timings.
@return the model: centred on the image centre ((w-1)/2, (h-1)/2) for MODEL_K1 (the paper), with
the refined centre (and k2) for MODEL_K1_CENTER / MODEL_K1K2_CENTER, with k2 about the image
centre for MODEL_K1K2.

@throws cv::Exception with code cv::Error::StsObjectNotFound and a message starting with
"no lines found" when the image holds no usable straight line (uniform image, noise, ...): the
caller cannot mistake an arbitrary model for a correction. The report, if given, is filled as far
as the estimate went, with linesFound = false.
@throws cv::Exception StsBadArg / StsOutOfRange / StsBadSize / StsUnsupportedFormat for bad
input, with a message that names the problem.
*/
CV_EXPORTS DivisionModel estimateDivisionModel(InputArray image, const EstimationParams& params = EstimationParams(),
                                               EstimationReport* report = nullptr);

/** @overload
For the Python bindings: the report is returned. */
CV_EXPORTS_W DivisionModel estimateDivisionModel(InputArray image, const EstimationParams& params,
                                                 CV_OUT EstimationReport& report);

//! @}

} // namespace ld
} // namespace cv

#endif
