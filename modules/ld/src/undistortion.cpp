// Stage 4 of the method (§5, Algorithm 3): the distortion-free image.
#include "precomp.hpp"
#include "radial_inverse_table.hpp"
#include <opencv2/core/hal/intrin.hpp>

namespace cv {
namespace ld {

detail::RadialInverseTable::RadialInverseTable(const DivisionModel& model, double maxCorrectedRadius, double step)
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

double detail::RadialInverseTable::operator()(double rHat) const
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

//! Cap on the size of the inverse table of a map (see initUndistortDivisionMap).
const double kMaxTableEntries = 1 << 20;

/** A model whose singular circle lies inside the frame (a circular fisheye) corrects the picture
inside that circle: accepted when its radial map increases all the way to the circle, so that every
corrected radius has one source there. */
bool correctsInsideHorizon(const DivisionModel& model, double rMax)
{
    const double horizon = singularRadius(model);
    return std::isfinite(model.k1) && std::isfinite(model.k2) && std::isfinite(model.center.x) &&
           std::isfinite(model.center.y) && horizon <= rMax && model.monotonicRadius() >= horizon * (1 - 1e-12);
}

void checkModel(const DivisionModel& model, Size imageSize)
{
    if (imageSize.width <= 0 || imageSize.height <= 0)
        CV_Error_(Error::StsBadSize, ("image size must be positive, got %dx%d", imageSize.width, imageSize.height));
    const double rMax = maxRadius(imageSize, model.center);
    if (!model.isOneToOne(rMax) && !correctsInsideHorizon(model, rMax))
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

Matx33d getUndistortedFraming(const DivisionModel& model, Size imageSize, double alpha, Size newImageSize,
                              double fovDeg)
{
    checkModel(model, imageSize);
    const Size out = outputSize(imageSize, newImageSize);
    if (!std::isfinite(alpha) || alpha > 1.0)
        CV_Error_(Error::StsOutOfRange, ("alpha must be negative (model's own framing) or in [0, 1], got %g", alpha));
    if (!(fovDeg > 0.0 && fovDeg < 180.0))
        CV_Error_(Error::StsOutOfRange, ("the field of view must be in (0, 180) degrees, got %g", fovDeg));
    if (singularRadius(model) <= maxRadius(imageSize, model.center))
        return getUndistortedFramingFov(model, imageSize, fovDeg, newImageSize);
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

Matx33d getUndistortedFramingFov(const DivisionModel& model, Size imageSize, double fovDeg, Size newImageSize)
{
    checkModel(model, imageSize);
    const Size out = outputSize(imageSize, newImageSize);
    if (!(fovDeg > 0.0 && fovDeg < 180.0))
        CV_Error_(Error::StsOutOfRange, ("the field of view must be in (0, 180) degrees, got %g", fovDeg));
    const double horizon = singularRadius(model);
    if (!std::isfinite(horizon))
        CV_Error_(Error::StsBadArg, ("the model (k1 = %g, k2 = %g) has no singular circle, so no horizon to measure a "
                                     "field of view from: frame it with getUndistortedFraming (alpha)",
                                     model.k1, model.k2));
    // The pinhole focal length of an equidistant lens whose 90 degrees fall on the horizon.
    const double f = 2.0 * horizon / CV_PI;
    const double shown = f * std::tan(0.5 * fovDeg * CV_PI / 180.0); // corrected radius at the half diagonal
    const Point2d cOut = imageCenter(out), c = model.center;
    const double scale = shown / std::hypot(cOut.x, cOut.y); // corrected pixels per output pixel
    return Matx33d(1.0 / scale, 0, cOut.x - c.x / scale,
                   0, 1.0 / scale, cOut.y - c.y / scale,
                   0, 0, 1);
}

void initUndistortDivisionMap(const DivisionModel& model, Size imageSize, int m1type, OutputArray map1,
                              OutputArray map2, double alpha, Size newImageSize, double fovDeg)
{
    initUndistortDivisionMapWithFraming(model, imageSize,
                                        getUndistortedFraming(model, imageSize, alpha, newImageSize, fovDeg),
                                        newImageSize, m1type, map1, map2);
}

void initUndistortDivisionMapWithFraming(const DivisionModel& model, Size imageSize, const Matx33d& H,
                                         Size newImageSize, int m1type, OutputArray map1, OutputArray map2)
{
    if (m1type != CV_32FC1 && m1type != CV_32FC2 && m1type != CV_16SC2)
        CV_Error_(Error::StsUnsupportedFormat, ("m1type must be CV_32FC1, CV_32FC2 or CV_16SC2, got %s",
                                                typeToString(m1type).c_str()));
    checkModel(model, imageSize);
    const Size out = outputSize(imageSize, newImageSize);
    if (!(H(0, 0) > 0) || !std::isfinite(H(0, 0)) || H(1, 1) != H(0, 0) || H(0, 1) != 0 || H(1, 0) != 0 ||
        H(2, 0) != 0 || H(2, 1) != 0 || H(2, 2) != 1 || !std::isfinite(H(0, 2)) || !std::isfinite(H(1, 2)))
        CV_Error(Error::StsBadArg, "the framing must be a positive scale and a shift, [s 0 tx; 0 s ty; 0 0 1] (as "
                                   "getUndistortedFraming makes)");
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
    // Step 0.5 px (or half an output pixel when the framing zooms out) keeps the interpolation
    // error far below 1e-3 px; the table costs microseconds. A framing that reaches far out
    // (a model close to its pole, alpha = 1) would need millions of entries, so the step grows
    // to cap the table; where that makes interpolation too coarse, RadialInverseTable solves
    // Equation 13 exactly instead.
    const double inverseStep = std::max({ 0.5, 0.5 * scale, maxRel / kMaxTableEntries });
    const detail::RadialInverseTable table(model, maxRel, inverseStep);

    const double cxs = model.center.x, cys = model.center.y;
    const float outside = -(float)(imageSize.width + imageSize.height);
    // One output pixel, exactly as the table defines it: the reference of the vector loop below.
    auto pixel = [&](double rx, double ry, float& px, float& py) {
        const double rHat = std::sqrt(rx * rx + ry * ry);
        if (rHat < 1e-12)
        {
            px = (float)cxs;
            py = (float)cys;
            return;
        }
        const double r = table(rHat);
        if (r < 0)
        {
            px = py = outside;
            return;
        }
        const double f = r / rHat;
        px = (float)(cxs + rx * f);
        py = (float)(cys + ry * f);
    };
    // Row y of the maps, as floats; the vector loop does the table's operations in double, in
    // the same order, so it writes the same floats.
    const std::vector<double>& tv = table.values();
    const double tableStep = table.step(), validLimit = table.validLimit(), exactFrom = table.exactFrom();
    const int lastNode = (int)tv.size() - 2;
    auto mapRow = [&](int y, float* px, float* py) {
        const double ry = relY0 + scale * y;
        int x = 0;
#if CV_SIMD128_64F
        const v_float64x2 vry = v_setall_f64(ry), vscale = v_setall_f64(scale), vrelX0 = v_setall_f64(relX0);
        const v_float64x2 tiny = v_setall_f64(1e-12), vvalid = v_setall_f64(validLimit);
        const v_float64x2 vexact = v_setall_f64(exactFrom), vstep = v_setall_f64(tableStep);
        // Dividing by a power of two is multiplying by its inverse, exactly (the table's 0.5).
        int exponent = 0;
        const bool stepIsPowerOfTwo = std::frexp(tableStep, &exponent) == 0.5;
        const v_float64x2 vinvStep = v_setall_f64(1.0 / tableStep);
        const v_float64x2 one = v_setall_f64(1.0), zero = v_setzero_f64();
        const v_float64x2 vcx = v_setall_f64(cxs), vcy = v_setall_f64(cys);
        alignas(16) int node[4];
        for (; x + 4 <= out.width; x += 4)
        {
            v_float64x2 rx[2], rHat[2], r[2];
            bool plain = true;
            for (int h = 0; h < 2; ++h)
            {
                rx[h] = vrelX0 + vscale * v_float64x2((double)(x + 2 * h), (double)(x + 2 * h + 1));
                rHat[h] = v_sqrt(rx[h] * rx[h] + vry * vry);
                // The table's interpolation applies: not the centre, inside the valid range, before
                // the exact inverse takes over. Anything else goes through the scalar reference.
                plain = plain && v_check_all((rHat[h] >= tiny) & (rHat[h] <= vvalid) & (rHat[h] < vexact));
            }
            if (!plain)
            {
                for (int k = 0; k < 4; ++k)
                    pixel(relX0 + scale * (x + k), ry, px[x + k], py[x + k]);
                continue;
            }
            for (int h = 0; h < 2; ++h)
            {
                const v_float64x2 pos = stepIsPowerOfTwo ? rHat[h] * vinvStep : rHat[h] / vstep;
                v_int32x4 i = v_min(v_trunc(pos), v_setall_s32(lastNode));
                v_store_aligned(node, i);
                const v_float64x2 w = pos - v_cvt_f64(i);
                const v_float64x2 v0(tv[node[0]], tv[node[1]]), v1(tv[node[0] + 1], tv[node[1] + 1]);
                r[h] = (one - w) * v0 + w * v1;
            }
            if (!v_check_all((r[0] >= zero) & (r[1] >= zero)))
            {
                for (int k = 0; k < 4; ++k)
                    pixel(relX0 + scale * (x + k), ry, px[x + k], py[x + k]);
                continue;
            }
            const v_float64x2 f0 = r[0] / rHat[0], f1 = r[1] / rHat[1];
            v_store(px + x, v_cvt_f32(vcx + rx[0] * f0, vcx + rx[1] * f1));
            v_store(py + x, v_cvt_f32(vcy + vry * f0, vcy + vry * f1));
        }
#endif
        for (; x < out.width; ++x)
            pixel(relX0 + scale * x, ry, px[x], py[x]);
    };

    // The maps are written in place, row by row: no full-size temporary for CV_32FC1 and
    // CV_32FC2, and for CV_16SC2 the float rows are converted while they are in cache.
    Mat m1, m2;
    if (m1type == CV_32FC1)
    {
        map1.create(out, CV_32FC1);
        map2.create(out, CV_32FC1);
        m1 = map1.getMat();
        m2 = map2.getMat();
    }
    else if (m1type == CV_32FC2)
    {
        map1.create(out, CV_32FC2);
        map2.release();
        m1 = map1.getMat();
    }
    else
    {
        map1.create(out, CV_16SC2);
        map2.create(out, CV_16UC1);
        m1 = map1.getMat();
        m2 = map2.getMat();
    }
    const int stripes = std::max(1, std::min(out.height, getNumThreads() * 4));
    parallel_for_(Range(0, stripes), [&](const Range& range) {
        std::vector<float> bx(out.width), by(out.width);
        for (int t = range.start; t < range.end; ++t)
        {
            const int y0 = (int)((int64)out.height * t / stripes), y1 = (int)((int64)out.height * (t + 1) / stripes);
            for (int y = y0; y < y1; ++y)
            {
                if (m1type == CV_32FC1)
                {
                    mapRow(y, m1.ptr<float>(y), m2.ptr<float>(y));
                    continue;
                }
                mapRow(y, bx.data(), by.data());
                if (m1type == CV_32FC2)
                {
                    float* xy = m1.ptr<float>(y);
                    for (int x = 0; x < out.width; ++x)
                    {
                        xy[2 * x] = bx[x];
                        xy[2 * x + 1] = by[x];
                    }
                }
                else
                {
                    // convertMaps is elementwise: a row at a time gives the full call's values.
                    Mat rowX(1, out.width, CV_32F, bx.data()), rowY(1, out.width, CV_32F, by.data());
                    Mat dst1 = m1.row(y), dst2 = m2.row(y);
                    convertMaps(rowX, rowY, dst1, dst2, CV_16SC2);
                }
            }
        }
    }, (double)stripes);
}

void undistortDivision(InputArray src, OutputArray dst, const DivisionModel& model, double alpha, Size newImageSize,
                       int interpolation, int borderMode, const Scalar& borderValue, double fovDeg)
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
    initUndistortDivisionMap(model, in.size(), CV_32FC1, map1, map2, alpha, newImageSize, fovDeg);
    if (in.data == dst.getMat().data)
        in = in.clone(); // remap cannot work in place
    remap(in, dst, map1, map2, interpolation, borderMode, borderValue);
}

} // namespace ld
} // namespace cv
