// Defaults (the paper's Tables 2 and 3) and validation of the estimation parameters.
#include "precomp.hpp"

namespace cv {
namespace ld {

EstimationParams::EstimationParams()
    : cannySigma(2.0), cannyLow(0.7), cannyHigh(0.8), subpixelEdges(true),
      maxDistance(3.0), maxAngle(2.0), maxLines(30), angleStep(0.1), distanceStep(1.0),
      pMin(0.0), pMax(3.0), pStep(0.1), minLength(5), minAngleSep(2.0), minDistanceSep(20.0),
      fastSearch(true),
      refineMethod(REFINE_NEWTON), model(MODEL_K1),
      newtonStep(1e-4), newtonTolerance(1e-8), maxIterations(100), crossCheckTolerance(1e-4)
{
}

namespace {

void requireFinite(double v, const char* name)
{
    if (!std::isfinite(v))
        CV_Error_(Error::StsBadArg, ("parameter %s must be a finite number, got %g", name, v));
}

void requireRange(double v, double lo, double hi, const char* name, const char* what)
{
    requireFinite(v, name);
    if (!(v >= lo && v <= hi))
        CV_Error_(Error::StsOutOfRange, ("parameter %s must be %s, got %g", name, what, v));
}

} // namespace

void EstimationParams::validate() const
{
    requireRange(cannySigma, 1e-3, 100.0, "canny-sigma", "in (0, 100]");
    requireRange(cannyLow, 0.0, 1.0, "canny-low", "a fraction in [0, 1)");
    requireRange(cannyHigh, 0.0, 1.0, "canny-high", "a fraction in [0, 1)");
    if (cannyHigh >= 1.0)
        CV_Error_(Error::StsOutOfRange, ("parameter canny-high must be a fraction in [0, 1), got %g", cannyHigh));
    if (cannyLow > cannyHigh)
        CV_Error_(Error::StsBadArg, ("parameter canny-low (%g) must not exceed canny-high (%g)", cannyLow, cannyHigh));
    requireRange(maxDistance, 1e-3, 1000.0, "max-distance", "in (0, 1000] pixels");
    requireRange(maxAngle, 1e-3, 45.0, "max-angle", "in (0, 45] degrees");
    if (maxLines < 1 || maxLines > 10000)
        CV_Error_(Error::StsOutOfRange, ("parameter max-lines must be in [1, 10000], got %d", maxLines));
    // The steps bound the work: 1e-3 deg is 180000 angle rows, 0.01 px a 100x finer distance axis.
    requireRange(angleStep, 1e-3, 10.0, "angle-step", "in [0.001, 10] degrees");
    requireRange(distanceStep, 1e-2, 100.0, "distance-step", "in [0.01, 100] pixels");
    requireFinite(pMin, "p-min");
    requireFinite(pMax, "p-max");
    requireFinite(pStep, "p-step");
    if (pMin <= -0.5)
        CV_Error_(Error::StsOutOfRange, ("parameter p-min must be > -0.5 (Equation 8: the model is not one-to-one "
                                         "below), got %g", pMin));
    if (pMax < pMin)
        CV_Error_(Error::StsBadArg, ("parameter p-max (%g) must not be smaller than p-min (%g)", pMax, pMin));
    if (pMax > 100.0)
        CV_Error_(Error::StsOutOfRange, ("parameter p-max must be <= 100, got %g", pMax));
    if (!(pStep > 0.0))
        CV_Error_(Error::StsOutOfRange, ("parameter p-step must be > 0, got %g", pStep));
    if ((pMax - pMin) / pStep > 10000.0)
        CV_Error_(Error::StsOutOfRange, ("parameter p-step %g makes more than 10000 values of p in [%g, %g]", pStep,
                                         pMin, pMax));
    if (minLength < 2)
        CV_Error_(Error::StsOutOfRange, ("parameter min-length must be >= 2 points, got %d", minLength));
    requireRange(minAngleSep, 0.0, 90.0, "min-angle-sep", "in [0, 90] degrees");
    requireRange(minDistanceSep, 0.0, 1e6, "min-distance-sep", "in [0, 1e6] pixels");
    if (refineMethod < REFINE_NEWTON || refineMethod > REFINE_BOTH)
        CV_Error_(Error::StsOutOfRange, ("parameter refine must be REFINE_NEWTON, REFINE_CERES or REFINE_BOTH, got %d",
                                         refineMethod));
    if (model < MODEL_K1 || model > MODEL_K1K2_CENTER)
        CV_Error_(Error::StsOutOfRange, ("parameter model must be MODEL_K1, MODEL_K1_CENTER or MODEL_K1K2_CENTER, "
                                         "got %d", model));
    requireRange(newtonStep, 1e-12, 0.1, "newton-step", "in [1e-12, 0.1]");
    requireRange(newtonTolerance, 0.0, 1.0, "newton-tolerance", "in [0, 1]");
    if (maxIterations < 1 || maxIterations > 100000)
        CV_Error_(Error::StsOutOfRange, ("parameter max-iterations must be in [1, 100000], got %d", maxIterations));
    requireRange(crossCheckTolerance, 0.0, 1e6, "cross-check-tolerance", "in [0, 1e6]");
}

namespace detail {

void checkImageSize(Size imageSize, const char* argName)
{
    if (imageSize.width < 8 || imageSize.height < 8)
        CV_Error_(Error::StsBadSize, ("%s is %dx%d; ld needs at least 8x8 pixels", argName, imageSize.width,
                                      imageSize.height));
    if ((double)imageSize.width * imageSize.height > 1e9)
        CV_Error_(Error::StsBadSize, ("%s is %dx%d; ld handles at most 1e9 pixels", argName, imageSize.width,
                                      imageSize.height));
}

std::vector<Point2f> readPoints(InputArray points, const char* argName)
{
    Mat m = points.getMat();
    std::vector<Point2f> out;
    if (m.empty())
        return out;
    if (m.checkVector(2, CV_32F, true) >= 0)
        m.reshape(2, (int)(m.total() * m.channels() / 2)).copyTo(out);
    else if (m.checkVector(2, CV_64F, true) >= 0)
        m.reshape(2, (int)(m.total() * m.channels() / 2)).convertTo(out, CV_32FC2);
    else
        CV_Error_(Error::StsUnsupportedFormat, ("%s must hold 2-D points (vector<Point2f>, CV_32FC2 or Nx2), got %s",
                                                argName, typeToString(m.type()).c_str()));
    return out;
}

std::vector<float> readScalars(InputArray values, const char* argName)
{
    Mat m = values.getMat();
    std::vector<float> out;
    if (m.empty())
        return out;
    if (m.channels() != 1 || (m.depth() != CV_32F && m.depth() != CV_64F) || (m.rows != 1 && m.cols != 1))
        CV_Error_(Error::StsUnsupportedFormat, ("%s must be a vector of float or double, got %s of size %dx%d",
                                                argName, typeToString(m.type()).c_str(), m.rows, m.cols));
    m.reshape(1, (int)m.total()).convertTo(out, CV_32F);
    return out;
}

} // namespace detail

} // namespace ld
} // namespace cv
