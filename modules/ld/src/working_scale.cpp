/* The photo the estimate works on (WorkingScale).

Why a large photo is halved. The method's constants are in pixels: the Canny Gaussian's sigma
(2 px), the association's max_d (3 px), the separation of lines (20 px), the Hough grid's distance
step (1 px), and ld's own bounds on a model's uncertainty (1 px at the corners). A photo of the
same scene at twice the size holds the same lines in twice the pixels, and every one of those
constants then means half as much in the scene:
- sigma smooths half as much, and the Canny thresholds, percentiles of the gradient's norm, reach
  into texture: the edges are a share of the pixels that halves with the size (their length grows
  with it, the area with its square), so the same percentile admits weaker gradients. Measured on
  action-camera photos at 2000x1500 (doc/accuracy.md): lines of sparse points across bare walls;
- interlace and compression rows, one pixel apart, pass for lines;
- a bound of 1 px at the corners is half as strict, so the uncertainty that decides whether a
  second term is determined decides otherwise.
The paper's steps say which size the constants are for: the Hough grid moves a line by 0.1 degree
in angle and by 1 px in distance, and the two agree (the angle step moves the line's ends by a
pixel) on a line of 2 / tan(0.1 deg) = 1146 px, a diagonal of about a megapixel photo. The
estimate works on the photo halved until its diagonal is at most sqrt(2) times that (1621 px), so
within a factor sqrt(2) of it either way: 1000x750, 1280x960 and 1072x712 stay as they are,
2000x1500 works at 1000x750, 1920x1080 at 960x540. Halving, not an arbitrary factor, makes each
working pixel the mean of a 2x2 block (INTER_AREA), with no interpolation, and keeps every photo the
paper's size applies to untouched. The model and the report come back in the photo's pixels:
the model is the same map of the scene, p and kappa are scale-free, and what is in pixels scales
by the factor. `--full-resolution` (reduceLargeImages off) estimates at the photo's own size. */
#include "working_scale.hpp"
#include "refinement_pipeline.hpp"

#include <cmath>

namespace cv {
namespace ld {
namespace detail {

WorkingScale::WorkingScale(Size frameSize, bool reduce) : frame_(frameSize), working_(frameSize)
{
    if (!reduce)
        return;
    const double diagonal = std::hypot((double)frameSize.width, (double)frameSize.height);
    const int shorter = std::min(frameSize.width, frameSize.height);
    while (diagonal / factor_ > kMaxWorkingDiagonal && shorter / (2 * factor_) >= kMinWorkingSide)
        factor_ *= 2;
    // An odd side rounds: the per-axis factors (rescaleDivisionModel) keep the centres exact.
    working_ = Size(std::max(1, cvRound(frameSize.width / factor_)), std::max(1, cvRound(frameSize.height / factor_)));
    lengthScale_ = std::sqrt(((double)frame_.width / working_.width) * ((double)frame_.height / working_.height));
}

Mat WorkingScale::reduce(const Mat& picture) const
{
    const int depth = picture.depth(), channels = picture.channels();
    // What stage 1 refuses goes to it as it is, for its message.
    if (!reduced() || picture.empty() || picture.dims != 2 || picture.size() != frame_ ||
        !(depth == CV_8U || depth == CV_16U || depth == CV_32F) || !(channels == 1 || channels == 3 || channels == 4))
        return picture;
    /* An 8-bit picture is widened to 16 bits first (x 257, as stage 1 widens it), so that its
    block means keep their fractions and the same picture in 8 and 16 bits (or float, which
    pictureLevels reads as 16 bits) is reduced to the same working picture bit for bit. */
    Mat src = picture, out;
    if (depth == CV_8U)
        picture.convertTo(src, CV_16U, 257.0);
    if (depth == CV_32F)
    {   // summed in double: finite levels near FLT_MAX would overflow a float sum of the block
        picture.convertTo(src, CV_64F);
        resize(src, out, working_, 0, 0, INTER_AREA);
        out.convertTo(out, CV_32F);
        return out;
    }
    resize(src, out, working_, 0, 0, INTER_AREA);
    return out;
}

Point2f WorkingScale::toFrame(Point2f p) const
{
    const double sx = (double)frame_.width / working_.width, sy = (double)frame_.height / working_.height;
    return Point2f((float)(sx * (p.x + 0.5) - 0.5), (float)(sy * (p.y + 0.5) - 0.5));
}

DivisionModel WorkingScale::toFrame(const DivisionModel& model) const
{
    return reduced() ? rescaleDivisionModel(model, working_, frame_) : model;
}

HoughLine WorkingScale::toFrame(const HoughLine& line) const
{
    if (!reduced())
        return line;
    // cos(a) x + sin(a) y + d = 0 with x = (x' + 0.5) / sx - 0.5, y likewise.
    const double sx = (double)frame_.width / working_.width, sy = (double)frame_.height / working_.height;
    const double c = std::cos(line.angle), s = std::sin(line.angle);
    const double nx = c / sx, ny = s / sy, n = std::hypot(nx, ny);
    const double d = line.distance + c * (0.5 / sx - 0.5) + s * (0.5 / sy - 0.5);
    HoughLine out = line;
    out.angle = std::atan2(ny, nx);
    out.distance = d / n;
    return out;
}

void WorkingScale::toFrame(RefinementResult& result) const
{
    if (!reduced())
        return;
    const double s2 = lengthScale_ * lengthScale_;
    result.model = toFrame(result.model);
    result.error0 *= s2;
    result.error *= s2;
    // p about the photo's r_max: a pixel centre's image is not the corner's (x' = 2x + 0.5), so
    // r_max is not exactly the working one's times the factor (1100.8 px, not 2 x 550.0)
    if (std::isfinite(result.p))
        result.p = result.model.pForImage(frame_);
}

void WorkingScale::toFrame(std::vector<DetectedLine>& lines) const
{
    if (!reduced())
        return;
    for (DetectedLine& l : lines)
    {
        l.line = toFrame(l.line);
        for (Point2f& p : l.points)
            p = toFrame(p);
    }
}

void WorkingScale::toFrame(Stage3Outcome& o) const
{
    if (!reduced())
        return;
    const double s = lengthScale_;
    toFrame(o.chosen);
    toFrame(o.newton);
    toFrame(o.ceres);
    // r_max about the chosen centre in the photo, exactly; a disc's radius scales
    if (o.searchRadius > 0)
    {
        o.rMax *= s;
        for (RefinementResult* r : { &o.chosen, &o.newton, &o.ceres })
            if (std::isfinite(r->p))
                r->p = r->model.toP(o.rMax);
    }
    else
        o.rMax = maxRadius(frame_, o.chosen.model.center);
    o.searchRadius *= s;
    o.imageCircleRadius *= s;
    o.centerStd *= s;
    o.k2Std /= s * s * s * s;
    if (o.cornerStd > 0) // -1: not computed (stays); infinite stays infinite
        o.cornerStd *= s;
    if (o.imageStd > 0)
        o.imageStd *= s;
    o.imageSize = frame_;
}

String WorkingScale::note() const
{
    if (!reduced())
        return String();
    return format("the photo (%dx%d) was estimated at %dx%d, reduced %.0f times, the size the method's pixel "
                  "constants are for (its diagonal at most %.0f px); every figure in pixels is in the photo's "
                  "pixels, and the verdict's bound on the corners is %.0f px (1 px of the working size); "
                  "--full-resolution estimates at full size",
                  frame_.width, frame_.height, working_.width, working_.height, factor_, kMaxWorkingDiagonal,
                  factor_);
}

} // namespace detail
} // namespace ld
} // namespace cv
