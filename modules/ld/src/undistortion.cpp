// Stage 4 of the method (§5, Algorithm 3): the distortion-free image.
#include "precomp.hpp"

namespace cv {
namespace ld {

RadialInverseTable::RadialInverseTable(const DivisionModel& model, double maxCorrectedRadius, double step)
    : model_(model), step_(step), validLimit_(0.0), exactFrom_(std::numeric_limits<double>::infinity())
{
    if (!std::isfinite(step) || step <= 0)
        CV_Error_(Error::StsOutOfRange, ("table step must be positive, got %g", step));
    if (!std::isfinite(maxCorrectedRadius) || maxCorrectedRadius < 0 || maxCorrectedRadius / step > 1e8)
        CV_Error_(Error::StsOutOfRange, ("maxCorrectedRadius must be in [0, 1e8 * step], got %g", maxCorrectedRadius));
    const size_t n = (size_t)std::ceil(maxCorrectedRadius / step) + 2;
    values_.resize(n);
    for (size_t i = 0; i < n; ++i)
    {
        values_[i] = model.distortRadius(i * step);
        if (values_[i] >= 0 && (i == 0 || values_[i - 1] >= 0))
            validLimit_ = i * step;
    }
    // Linear interpolation errs by about step^2 / 8 |r''|. Near the fold of a pincushion model
    // r(rHat) turns vertical and no step is fine enough, so from the first node where that bound
    // passes kInterpolationTolerance the inverse is solved exactly (Equation 13) instead.
    for (size_t i = 1; i + 1 < n && values_[i + 1] >= 0; ++i)
    {
        const double second = std::abs(values_[i + 1] - 2 * values_[i] + values_[i - 1]) / (step * step);
        if (step * step / 8.0 * second > kInterpolationTolerance)
        {
            exactFrom_ = (i - 1) * step;
            break;
        }
    }
}

double RadialInverseTable::operator()(double rHat) const
{
    if (!(rHat >= 0) || rHat > validLimit_)
        return -1.0;
    if (rHat >= exactFrom_)
        return model_.distortRadius(rHat);
    const double pos = rHat / step_;
    const size_t i = std::min((size_t)pos, values_.size() - 2);
    const double w = pos - (double)i;
    return (1.0 - w) * values_[i] + w * values_[i + 1];
}

namespace {

void checkModel(const DivisionModel& model, Size imageSize)
{
    if (imageSize.width <= 0 || imageSize.height <= 0)
        CV_Error_(Error::StsBadSize, ("image size must be positive, got %dx%d", imageSize.width, imageSize.height));
    const double rMax = maxRadius(imageSize, model.center);
    if (!model.isOneToOne(rMax))
        CV_Error_(Error::StsBadArg, ("the model (k1 = %g, k2 = %g, centre (%g, %g)) is not one-to-one on a %dx%d "
                                     "image (p = %g; p must be > -0.5 and the radial map increasing up to r_max = %g)",
                                     model.k1, model.k2, model.center.x, model.center.y, imageSize.width,
                                     imageSize.height, model.toP(rMax), rMax));
}

Size outputSize(Size imageSize, Size newImageSize)
{
    if (newImageSize == Size())
        return imageSize;
    if (newImageSize.width <= 0 || newImageSize.height <= 0)
        CV_Error_(Error::StsBadSize, ("newImageSize must be positive or Size(), got %dx%d", newImageSize.width,
                                      newImageSize.height));
    return newImageSize;
}

//! Distance from @p c to the border of [0, w-1] x [0, h-1] along the unit direction (dx, dy).
double reachInRect(Point2d c, double dx, double dy, Size size)
{
    double t = std::numeric_limits<double>::infinity();
    if (dx > 0) t = std::min(t, (size.width - 1 - c.x) / dx);
    if (dx < 0) t = std::min(t, -c.x / dx);
    if (dy > 0) t = std::min(t, (size.height - 1 - c.y) / dy);
    if (dy < 0) t = std::min(t, -c.y / dy);
    return std::max(t, 0.0);
}

} // namespace

Matx33d getUndistortedFraming(const DivisionModel& model, Size imageSize, double alpha, Size newImageSize)
{
    checkModel(model, imageSize);
    const Size out = outputSize(imageSize, newImageSize);
    if (!std::isfinite(alpha) || alpha > 1.0)
        CV_Error_(Error::StsOutOfRange, ("alpha must be negative (model's own framing) or in [0, 1], got %g", alpha));
    const Point2d c = model.center;
    double scale = 1.0; // corrected pixels per output pixel
    Point2d cOut;
    if (alpha < 0)
    {
        // The paper's framing: output pixel x shows corrected point x; a different output size
        // stays centred on the same point.
        cOut = c + Point2d((out.width - imageSize.width) * 0.5, (out.height - imageSize.height) * 0.5);
    }
    else
    {
        cOut = imageCenter(out);
        // A radial model keeps directions, so along each direction from the centre the corrected
        // image of the input border is at |undistort(b) - c|; compare it with the reach of the
        // output rectangle in that direction. The smallest ratio frames only valid pixels, the
        // largest frames every input pixel.
        double sValid = std::numeric_limits<double>::infinity(), sAll = 0.0;
        auto visit = [&](double x, double y) {
            const Point2d u = model.undistortPoint(Point2d(x, y)) - c;
            const double len = std::hypot(u.x, u.y);
            if (len <= 1e-9)
                return;
            const double reach = reachInRect(cOut, u.x / len, u.y / len, out);
            if (reach <= 1e-9)
                return;
            const double ratio = len / reach;
            sValid = std::min(sValid, ratio);
            sAll = std::max(sAll, ratio);
        };
        for (int x = 0; x < imageSize.width; ++x)
        {
            visit(x, 0);
            visit(x, imageSize.height - 1);
        }
        for (int y = 0; y < imageSize.height; ++y)
        {
            visit(0, y);
            visit(imageSize.width - 1, y);
        }
        if (!(sAll > 0) || !std::isfinite(sValid))
            CV_Error(Error::StsError, "cannot frame the corrected image: the distortion centre is outside the image");
        // Interpolate the zoom (1 / scale), as getOptimalNewCameraMatrix interpolates focal lengths.
        const double zoom = (1.0 - alpha) / sValid + alpha / sAll;
        scale = 1.0 / zoom;
    }
    return Matx33d(1.0 / scale, 0, cOut.x - c.x / scale,
                   0, 1.0 / scale, cOut.y - c.y / scale,
                   0, 0, 1);
}

void initUndistortDivisionMap(const DivisionModel& model, Size imageSize, int m1type, OutputArray map1,
                              OutputArray map2, double alpha, Size newImageSize)
{
    if (m1type != CV_32FC1 && m1type != CV_32FC2 && m1type != CV_16SC2)
        CV_Error_(Error::StsUnsupportedFormat, ("m1type must be CV_32FC1, CV_32FC2 or CV_16SC2, got %s",
                                                typeToString(m1type).c_str()));
    const Matx33d H = getUndistortedFraming(model, imageSize, alpha, newImageSize);
    const Size out = outputSize(imageSize, newImageSize);
    const double scale = 1.0 / H(0, 0);
    // H takes a corrected point x^ to the output pixel q = x^ / scale + H(.,2), so the pixel q
    // shows x^ = scale (q - H(.,2)); rel is x^ minus the centre.
    const double relX0 = -scale * H(0, 2) - model.center.x, relY0 = -scale * H(1, 2) - model.center.y;

    // The farthest corrected radius any output pixel needs bounds the 1-D inverse table (§5).
    double maxRel = 0.0;
    for (int cy = 0; cy < 2; ++cy)
        for (int cx = 0; cx < 2; ++cx)
            maxRel = std::max(maxRel, std::hypot(relX0 + scale * cx * (out.width - 1),
                                                 relY0 + scale * cy * (out.height - 1)));
    // Step 0.5 px keeps the linear interpolation error far below 1e-3 px for any p the Hough
    // space allows; the table costs microseconds.
    const RadialInverseTable table(model, maxRel, 0.5);

    Mat mx(out, CV_32F), my(out, CV_32F);
    const double cxs = model.center.x, cys = model.center.y;
    const float outside = -(float)(imageSize.width + imageSize.height);
    parallel_for_(Range(0, out.height), [&](const Range& rows) {
        for (int y = rows.start; y < rows.end; ++y)
        {
            float* px = mx.ptr<float>(y);
            float* py = my.ptr<float>(y);
            const double ry = relY0 + scale * y;
            for (int x = 0; x < out.width; ++x)
            {
                const double rx = relX0 + scale * x;
                const double rHat = std::sqrt(rx * rx + ry * ry);
                if (rHat < 1e-12)
                {
                    px[x] = (float)cxs;
                    py[x] = (float)cys;
                    continue;
                }
                const double r = table(rHat);
                if (r < 0)
                {
                    px[x] = py[x] = outside;
                    continue;
                }
                const double f = r / rHat;
                px[x] = (float)(cxs + rx * f);
                py[x] = (float)(cys + ry * f);
            }
        }
    });
    if (m1type == CV_32FC1)
    {
        mx.copyTo(map1);
        my.copyTo(map2);
    }
    else if (m1type == CV_32FC2)
    {
        Mat xy;
        merge(std::vector<Mat>{ mx, my }, xy);
        xy.copyTo(map1);
        map2.release();
    }
    else
        convertMaps(mx, my, map1, map2, CV_16SC2);
}

void undistortDivision(InputArray src, OutputArray dst, const DivisionModel& model, double alpha, Size newImageSize,
                       int interpolation, int borderMode, const Scalar& borderValue)
{
    Mat in = src.getMat();
    if (in.empty())
        CV_Error(Error::StsBadArg, "src is empty");
    if (in.dims != 2)
        CV_Error_(Error::StsBadArg, ("src must be a 2-D image, got %d dimensions", in.dims));
    const int depth = in.depth();
    if (in.channels() > 4 || (depth != CV_8U && depth != CV_16U && depth != CV_16S && depth != CV_32F && depth != CV_64F))
        CV_Error_(Error::StsUnsupportedFormat, ("src type %s is not supported; use 1-4 channels of 8U, 16U, 16S, 32F "
                                                "or 64F", typeToString(in.type()).c_str()));
    Mat map1, map2;
    initUndistortDivisionMap(model, in.size(), CV_32FC1, map1, map2, alpha, newImageSize);
    if (in.data == dst.getMat().data)
        in = in.clone(); // remap cannot work in place
    remap(in, dst, map1, map2, interpolation, borderMode, borderValue);
}

} // namespace ld
} // namespace cv
