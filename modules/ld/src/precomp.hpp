// Private header shared by the ld sources (opencv_contrib habit).
#ifndef OPENCV_LD_PRECOMP_HPP
#define OPENCV_LD_PRECOMP_HPP

#include "opencv2/ld.hpp"
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace cv {
namespace ld {
namespace detail {

//! Milliseconds since an arbitrary origin, for stage timings.
inline double nowMs() { return static_cast<double>(getTickCount()) * 1000.0 / getTickFrequency(); }

/** An uninitialised image-sized buffer whose pages the system is asked to map huge (see
large_buffers.cpp); small buffers come from OpenCV's default allocator. Mats created through a
Mat whose allocator is largeBufferAllocator() (convertTo, a filter's output) get the same. */
Mat largeBuffer(Size size, int type);
MatAllocator* largeBufferAllocator();

//! Reads an InputArray of 2-D points (vector<Point2f>, CV_32FC2 or Nx2 CV_32F) as Point2f.
std::vector<Point2f> readPoints(InputArray points, const char* argName);
//! Reads an InputArray of scalars (vector<float>, CV_32F or CV_64F) as float.
std::vector<float> readScalars(InputArray values, const char* argName);

//! The straight line that best fits the corrected points (the minimiser of Equation 10), in
//! corrected image coordinates; votes are left 0.
HoughLine fitCorrectedLine(const std::vector<Point2f>& points, const DivisionModel& model);

/** Drops the edge points of the frame's own border strips (flat near-black or near-white bars
along a side: a car camera's one-pixel border, letterbox bars), those parallel to that side within
@p maxAngleDeg and within the strip's width plus the reach of stage 1's Gaussian (3 sigma + 1).
They are exactly straight at every p and would pull the estimate to p = 0 (frame_edges.cpp).
Returns how many were dropped. */
int dropFrameEdges(InputArray image, std::vector<Point2f>& points, std::vector<float>& orientations, double sigma,
                   double maxAngleDeg);

/** The radius of the largest disc about the image centre inside a circular fisheye's image circle,
or 0 when the frame has none: the frame's corners are flat and dark, and the dark surround, marched
inwards along rays from the centre, ends on a circle (frame_edges.cpp gives the tests). Inside that
circle lies the picture; its rim is no scene edge. */
double imageCircleRadius(InputArray image, double sigma);
//! Keeps the edge points closer than @p radius to @p center (a circular fisheye's disc).
void keepDisc(std::vector<Point2f>& points, std::vector<float>& orientations, Point2d center, double radius);

/** How much of a detected image circle's radius the estimate uses: the disc whose edge points
it keeps and whose radius stands for r_max in p (frame_edges.cpp says why 0.8). */
const double kImageCircleDisc = 0.8;

/** The image as stage 1 reads its grey levels: 8- and 16-bit images as they are; a float image
holding an 8- or 16-bit picture's levels (steps of 1/65535 in [0, 1], which k/255 also is, or
whole numbers up to 65535) as that 16-bit picture (x 257 for whole numbers up to 255), so that
the same picture gives the same answer bit for bit whatever its depth; any other float image as it
is (edge_detection.cpp). */
Mat pictureLevels(InputArray image);

//! Validates the parameters and the image size the Hough stage works on.
void checkImageSize(Size imageSize, const char* argName);

/** The edge points as the association (stage 2b) reads them, prepared once: an estimate
associates them nine times or more (once at p0, then in every round of stage 3). */
struct AssociationInput
{
    //! Validates and copies; the cosine and sine of each orientation, and the edge density and
    //! diagonal of the region the points cover (for the significance test), are computed here.
    AssociationInput(InputArray points, InputArray orientations);
    //! From points already validated and the cosine and sine of their orientations (the estimate
    //! takes them from the Hough stage's input, which computed the same values).
    AssociationInput(std::vector<Point2f> points, std::vector<float> cosines, std::vector<float> sines);
    std::vector<Point2f> pts;
    std::vector<float> cosAngle, sinAngle;
    double density = 0.0, diagonal = 0.0;
    /** The order associate reads the points in (SIMD builds; empty otherwise): by square cells of
    the image, rows of cells, each cell's points in their own order, so that the blocks of
    consecutive points associate tests together lie close together. cellOrder holds the index in
    pts of each, padded to whole blocks with the last point again; cellPoints, cellCos and cellSin
    the points and their cosines and sines in that order; cellIndex the place in it of each point. */
    std::vector<int> cellOrder, cellIndex;
    std::vector<Point2f> cellPoints;
    std::vector<float> cellCos, cellSin;

private:
    //! The density and diagonal, and the cell order.
    void prepare();
};

//! associateEdgePoints on prepared points; @p params must be valid.
std::vector<DetectedLine> associate(const AssociationInput& in, const DivisionModel& model,
                                    const std::vector<HoughLine>& lines, const EstimationParams& params);

} // namespace detail
} // namespace ld
} // namespace cv

#endif
