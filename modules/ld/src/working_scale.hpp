// The photo the estimate works on: a large photo halved until it is the size the method's pixel
// constants describe, and what the estimate found there carried back to the photo's pixels.
#ifndef LD_WORKING_SCALE_HPP
#define LD_WORKING_SCALE_HPP

#include "precomp.hpp"

namespace cv {
namespace ld {
namespace detail {

struct Stage3Outcome;

/** The largest diagonal (px) a photo is estimated at before it is halved (working_scale.cpp says
why): sqrt(2) times the diagonal at which the Hough grid's 0.1 degree and 1 px steps agree. */
const double kMaxWorkingDiagonal = 1621.0;
//! A photo is never halved below this many pixels across (stage 1's smallest image,
//! checkImageSize): a strip that thin is estimated as it is, and its errors name its own size.
const int kMinWorkingSide = 8;

/** The photo of @p frameSize as the estimate sees it: halved (by an exact factor of two, each
working pixel the mean of a 2x2 block) while its diagonal exceeds kMaxWorkingDiagonal, when
@p reduce is set. */
class WorkingScale
{
public:
    WorkingScale(Size frameSize, bool reduce);
    //! the photo's own size, and the size the estimate works at (the same when not reduced)
    Size frameSize() const { return frame_; }
    Size workingSize() const { return working_; }
    //! photo pixels per working pixel: 1, 2, 4, ...
    double factor() const { return factor_; }
    /** What a length in working pixels is multiplied by in the photo's: the geometric mean of the
    two axes' factors (an odd side rounds, so they may differ from factor() by a fraction of a
    pixel), as rescaleDivisionModel scales k1; E (px^2) by its square. */
    double lengthScale() const { return lengthScale_; }
    bool reduced() const { return factor_ > 1; }

    //! The picture at the working size (@p picture itself when not reduced).
    Mat reduce(const Mat& picture) const;

    //! From working pixels to the photo's: x' = s (x + 0.5) - 0.5 (pixel centres at integers).
    Point2f toFrame(Point2f p) const;
    DivisionModel toFrame(const DivisionModel& model) const;
    //! A line cos(a) x + sin(a) y + d = 0 of working pixels, in the photo's pixels.
    HoughLine toFrame(const HoughLine& line) const;
    void toFrame(RefinementResult& result) const;
    void toFrame(std::vector<DetectedLine>& lines) const;
    /** Stage 3's outcome in the photo's pixels: its models, radii, E (px^2), the centre's and k2's
    standard deviations and the corners' and the frame's uncertainty; p, kappa and the lines' own
    p are scale-free and stay. */
    void toFrame(Stage3Outcome& outcome) const;

    //! The note the report carries when the photo was reduced (empty otherwise).
    String note() const;

private:
    Size frame_, working_;
    double factor_ = 1;
    double lengthScale_ = 1;
};

} // namespace detail
} // namespace ld
} // namespace cv

#endif
