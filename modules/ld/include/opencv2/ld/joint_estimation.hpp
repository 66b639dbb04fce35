#ifndef OPENCV_LD_JOINT_ESTIMATION_HPP
#define OPENCV_LD_JOINT_ESTIMATION_HPP

#include <opencv2/core.hpp>
#include <opencv2/ld/division_model.hpp>
#include <opencv2/ld/estimation.hpp>
#include <opencv2/ld/params.hpp>

namespace cv {
namespace ld {

//! @addtogroup ld
//! @{

/** @brief What a joint estimate over several images found out: the estimate as a whole, and
each image's share in it. */
struct CV_EXPORTS_W_SIMPLE JointEstimationReport
{
    CV_WRAP JointEstimationReport() {}
    /** The joint estimate, with the fields of a single image's report: p0 maximises the Hough
    score summed over the images, houghScores is that sum for every p, p / k1 / error0 / error are
    those of the one model over all the lines, lines holds every image's lines (image order),
    numEdgePoints / numLines / numPoints are totals, warnings and timings are the whole estimate's. */
    CV_PROP_RW EstimationReport joint;
    //! For each line of joint.lines, the index of the image it was found in.
    CV_PROP_RW std::vector<int> lineImage;
    /** One report per input image, in input order. Model fields are the joint model's (p, k1);
    p0 and houghScores are the image's own (the grid p that image alone would choose, its own
    score curve); error0 / error are E (Equation 11) of the image's lines at the joint p0 / p;
    numEdgePoints, numLines, numPoints, lines and timings.edges are the image's. linesFound says
    whether the image contributed any line. */
    CV_PROP_RW std::vector<EstimationReport> images;
};

/** @brief Estimates one division model from several images taken with the same camera and lens
(same size, same distortion): the lines of every image feed one estimate.

An image with few straight lines (a corridor, a landscape with one horizon, a cropped frame)
gives a poor or no estimate alone; several such frames of one video, or several photographs of one
camera, together give as many lines as a rich scene. The stages are those of
estimateDivisionModel, with the images pooled where the paper's method pools lines:
1. edges of each image (detectOrientedEdges);
2. the Hough score curve of each image over the whole p grid (houghDivisionLines), summed: p0 is
   the p with the largest sum; then the params.maxLines best lines of each image at p0, and their
   points (associateEdgePoints), per image;
3. Newton (or Ceres, as params.refineMethod says) on E(p) over all the lines of all the images,
   alternated with re-association of each image's points at the refined model, as
   estimateDivisionModel does. With params.model = MODEL_K1, two images or more and a strong
   barrel lens (kappa = k1 r_max^2 <= -0.4, about 60 degrees from the axis to the corner, beyond
   which one parameter cannot follow a fisheye's projection), the second term k2 and the centre
   are fitted too (MODEL_K1K2_CENTER) and kept when the lines determine them (one standard
   deviation of the model moves no corner by more than 1 px), they predict the lines of photos
   they were not fitted to better than one parameter does (cross-validation over the photos) and
   the fit does not run off; any other lens is tried with k2 about the image centre
   (MODEL_K1K2) on the same terms, since a rectilinear lens's polynomial distortion is no
   one-parameter division model and across photos its second term can be told from each scene's
   own curved things. The joint report's fittedModel says which model was returned. The paper's
   method fits one parameter; its authors name the two-parameter model as the extension.
   params.model = MODEL_K1_CENTER, MODEL_K1K2_CENTER or MODEL_K1K2 fits that model (needs Ceres),
   as estimateDivisionModel does.

A point belongs to lines of its own image only; images count in proportion to their lines and
points, as a larger single image would.

@param images a std::vector<Mat> (or other array of arrays) of images of one size, each as
  estimateDivisionModel takes (1, 3 or 4 channels of CV_8U, CV_16U or CV_32F, at least 8x8).
  One image gives the same model as estimateDivisionModel.
@param params estimation parameters (validated). The p grid is always searched exhaustively
  (params.fastSearch is ignored: a coarse-to-fine search of the summed curve would need each
  image's curve at points chosen jointly).
@param report optional, see JointEstimationReport.
@return the model, centred on the common image centre.

@throws cv::Exception StsBadArg for an empty list or one that is not an array of images,
StsBadSize when the images do not all have the same size (the message names the first that
differs), StsNotImplemented for the extended models and the Ceres refinements in a build without
Ceres, StsObjectNotFound ("no lines found") when no image has a usable line, and
whatever estimateDivisionModel throws for a bad image (the message says which image).
*/
CV_EXPORTS DivisionModel estimateDivisionModelJoint(InputArrayOfArrays images,
                                                    const EstimationParams& params = EstimationParams(),
                                                    JointEstimationReport* report = nullptr);

/** @overload
The report is an output argument here, which the Python bindings return:
`model, report = cv2.ld.estimateDivisionModelJoint([img1, img2], cv2.ld.EstimationParams())`. */
CV_EXPORTS_W DivisionModel estimateDivisionModelJoint(InputArrayOfArrays images, const EstimationParams& params,
                                                      CV_OUT JointEstimationReport& report);

//! @}

} // namespace ld
} // namespace cv

#endif
