// Stage 3 with Ceres: the cross-check of the Newton refinement, and the models past one parameter
// (the distortion centre, k2). Built as a stub that throws StsNotImplemented without Ceres.
#include "precomp.hpp"
#include "ld_config.hpp"
#include "ceres_refinement_detail.hpp"
#include "refinement_pipeline.hpp"

#if LD_HAVE_CERES
#include <ceres/ceres.h>
#endif

namespace cv {
namespace ld {

bool haveCeresRefinement() { return LD_HAVE_CERES != 0; }

RefinementComparison compareRefinements(const RefinementResult& a, const RefinementResult& b, double tolerance)
{
    RefinementComparison c;
    c.dp = b.p - a.p;
    c.dk1 = b.model.k1 - a.model.k1;
    c.dError = b.error - a.error;
    const double scale = std::max(std::abs(a.error), std::abs(b.error));
    c.relativeErrorDifference = scale > 0 ? std::abs(c.dError) / scale : 0.0;
    // Written so that a NaN p (a failed refinement) never counts as agreement.
    c.agree = std::abs(c.dp) <= tolerance;
    return c;
}

namespace {

void checkKind(int modelKind)
{
    if (modelKind < MODEL_K1 || modelKind > MODEL_K1K2)
        CV_Error_(Error::StsOutOfRange,
                  ("modelKind must be MODEL_K1, MODEL_K1_CENTER, MODEL_K1K2_CENTER or MODEL_K1K2, got %d", modelKind));
}

} // namespace

#if LD_HAVE_CERES

namespace {

//! The refusal of a model that is not one-to-one on the image (issue: extended models).
void checkNotFolding(const DivisionModel& m, double rMax, const char* what)
{
    if (m.isOneToOne(rMax))
        return;
    const double rFold = m.monotonicRadius();
    CV_Error_(Error::StsBadArg,
              ("%s (k1 = %g, k2 = %g, centre (%g, %g)) would fold the image: its radial map stops increasing at "
               "r = %g px, inside r_max = %g px from that centre, so two image points would map to one. The "
               "lines do not support this model; use a simpler one (e.g. MODEL_K1) or check the lines",
               what, m.k1, m.k2, m.center.x, m.center.y, rFold, rMax));
}

/** Residuals of one line: the distances of its corrected points to the straight line that best
fits them.

The line is eliminated in closed form (Equation 10: total least squares through the centroid),
not made a Ceres parameter block, because
 - Equation 11 defines E(p) with the best line for each p, so every cost Ceres evaluates is
   exactly N E / 2: the same function of the model parameters that Newton minimises, which is what
   a cross-check needs (joint line/model parameters only agree at the optimum);
 - the problem keeps 1 to 4 well-scaled unknowns instead of 2 per line plus the model, with no
   angle wrap or initialisation of the lines;
 - autodiff through the centroid, the scatter matrix and atan2 gives the exact Jacobian of these
   projected residuals (variable projection), so Levenberg-Marquardt converges as fast as on
   the joint problem.

Unknowns, all of order 1 (normalised by R, r_max about the starting centre c0):
x[0] = k1 R^2; x[1], x[2] = (c - c0) / R when K >= 3; x[3] = k2 R^4 when K == 4, x[1] when K == 2
(the centre fixed).
The points are stored as (point - c0) / R; the residuals are scaled back to pixels. */
template <int K>
class LineResiduals
{
public:
    LineResiduals(const std::vector<Point2f>& points, Point2d c0, double R, double fixedK2n, bool wallAtPMinusHalf)
        : R_(R), k2n_(fixedK2n), wall_(wallAtPMinusHalf)
    {
        ux_.resize(points.size());
        uy_.resize(points.size());
        for (size_t i = 0; i < points.size(); ++i)
        {
            ux_[i] = (points[i].x - c0.x) / R;
            uy_[i] = (points[i].y - c0.y) / R;
        }
    }

    template <typename T>
    bool operator()(const T* const x, T* residuals) const
    {
        using std::atan2;
        using std::cos;
        using std::sin;
        const size_t n = ux_.size();
        const T k1 = x[0];
        const T cx = K >= 3 ? x[1] : T(0.0);
        const T cy = K >= 3 ? x[2] : T(0.0);
        const T k2 = K == 4 ? x[3] : K == 2 ? x[1] : T(k2n_);
        // Newton's E(p) is +inf for p <= -0.5 (Equation 8); returning false makes Ceres reject the
        // step the same way. With k2 = 0 and the centre fixed, p > -0.5 is k1 r_max^2 < 1.
        if (wall_ && !(k1 < 1.0))
            return false;
        std::vector<T> hx(n), hy(n);
        T mx(0.0), my(0.0);
        for (size_t i = 0; i < n; ++i)
        {
            const T vx = ux_[i] - cx, vy = uy_[i] - cy;
            const T s = vx * vx + vy * vy;
            const T D = 1.0 + k1 * s + k2 * s * s;
            // A non-positive denominator sends the point through infinity: not a lens.
            if (!(D > 0.0))
                return false;
            hx[i] = vx / D;
            hy[i] = vy / D;
            mx += hx[i];
            my += hy[i];
        }
        mx /= double(n);
        my /= double(n);
        T sxx(0.0), sxy(0.0), syy(0.0);
        for (size_t i = 0; i < n; ++i)
        {
            hx[i] -= mx;
            hy[i] -= my;
            sxx += hx[i] * hx[i];
            sxy += hx[i] * hy[i];
            syy += hy[i] * hy[i];
        }
        const T a = 2.0 * sxy, b = sxx - syy;
        if (a == 0.0 && b == 0.0)
        {
            // An isotropic (or single-point) set has no best line; it is also atan2's singular
            // point, whose derivative would be NaN. Such a set has no straightness to measure.
            for (size_t i = 0; i < n; ++i)
                residuals[i] = T(0.0);
            return true;
        }
        // Direction of the major axis; the residual is the component along its normal.
        const T phi = 0.5 * atan2(a, b);
        const T nx = -sin(phi), ny = cos(phi);
        for (size_t i = 0; i < n; ++i)
            residuals[i] = R_ * (nx * hx[i] + ny * hy[i]);
        return true;
    }

private:
    std::vector<double> ux_, uy_;
    double R_;
    double k2n_;
    bool wall_;
};

/** The robust pre-solve (a Cauchy loss per line) only says which lines agree on a model: the
pipeline drops the lines whose residual at it is over kOutlierFactor (4) times the median, and
starts the fit of E itself from it, which converges to its own tolerance. The unknowns to 1e-4 of
their size move each residual by about that fraction, which changes the 4-times test only for a
line within 1e-4 of its bound. Solving them to 1e-8 instead cost, on building.png, the
estimate's refinement 21-23 ms against 17-20 (interleaved runs). Every estimate of the real sets
and the rendered fisheyes, single or joint, is the same but one: the joint estimate of 8 circular
fisheye renders keeps 167 lines instead of 168, one within that margin of its bound, and measures
0.60 px instead of 0.48 against its truth (floor 1.59; doc/performance.md). */
const double kRobustSolveTolerance = 1e-4;

struct SolveOutcome
{
    double x[4] = { 0, 0, 0, 0 };
    int iterations = 0;
    bool converged = false;
};

template <int K>
SolveOutcome solve(const std::vector<DetectedLine>& lines, Point2d c0, double R, const double* x0, double fixedK2n,
                   bool wall, double robustScale, const EstimationParams& params)
{
    SolveOutcome out;
    for (int i = 0; i < K; ++i)
        out.x[i] = x0[i];
    ceres::Problem problem;
    int blocks = 0;
    for (const DetectedLine& l : lines)
    {
        // straightnessError skips them too: one point has no line.
        if (l.points.size() < 2)
            continue;
        auto* functor = new LineResiduals<K>(l.points, c0, R, fixedK2n, wall);
        // The loss sees a line's sum of squared distances, N(j) times its mean: the scale is the
        // mean squared distance up to which a line counts in full.
        ceres::LossFunction* loss =
            robustScale > 0 ? new ceres::CauchyLoss(std::sqrt(robustScale * (double)l.points.size())) : nullptr;
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<LineResiduals<K>, ceres::DYNAMIC, K>(functor, (int)l.points.size()),
            loss, out.x);
        ++blocks;
    }
    if (blocks == 0)
    {
        out.converged = true;
        return out;
    }
    ceres::Solver::Options options;
    // Tens of thousands of residuals but at most 4 unknowns: a dense QR of the Jacobian is
    // microseconds, and better conditioned than the normal equations.
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = params.maxIterations;
    // The unknowns are of order 1, so Ceres's relative parameter test works like Newton's
    // |p_new - p| <= TOL. The cost tolerances are tight enough never to stop it first on a
    // flat but still moving cost (the cross-check needs agreement to 1e-4 in p). The robust
    // pre-solve stops at kRobustSolveTolerance.
    options.parameter_tolerance =
        std::max(params.refineTolerance, robustScale > 0 ? kRobustSolveTolerance : 1e-14);
    options.function_tolerance = 1e-14;
    options.gradient_tolerance = 1e-16;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    // One thread: the problem is small, and a fixed summation order keeps results reproducible.
    options.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    if (summary.termination_type == ceres::FAILURE || summary.termination_type == ceres::USER_FAILURE ||
        !summary.IsSolutionUsable())
        CV_Error_(Error::StsError, ("the Ceres refinement failed: %s", summary.message.c_str()));
    out.iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
    out.converged = summary.termination_type == ceres::CONVERGENCE;
    return out;
}

SolveOutcome solveKind(int modelKind, const std::vector<DetectedLine>& lines, Point2d c0, double R, const double* x0,
                       double fixedK2n, bool wall, double robustScale, const EstimationParams& params)
{
    switch (modelKind)
    {
    case MODEL_K1: return solve<1>(lines, c0, R, x0, fixedK2n, wall, robustScale, params);
    case MODEL_K1_CENTER: return solve<3>(lines, c0, R, x0, fixedK2n, wall, robustScale, params);
    case MODEL_K1K2: return solve<2>(lines, c0, R, x0, fixedK2n, wall, robustScale, params);
    default: return solve<4>(lines, c0, R, x0, fixedK2n, wall, robustScale, params);
    }
}

} // namespace

RefinementResult refineDivisionCeres(const std::vector<DetectedLine>& lines, double p0, Point2d center, double rMax,
                                     const EstimationParams& params)
{
    detail::checkRefinementStart(p0, rMax, params);
    const double t0 = detail::nowMs();
    RefinementResult res;
    const DivisionModel initial = DivisionModel::fromPWithCenter(p0, center, rMax);
    res.error0 = straightnessError(lines, initial);
    const double x0[1] = { initial.k1 * rMax * rMax };
    const SolveOutcome s = solveKind(MODEL_K1, lines, center, rMax, x0, 0.0, true, 0.0, params);
    res.model = DivisionModel(s.x[0] / (rMax * rMax), center, 0.0);
    res.p = res.model.toP(rMax);
    res.error = straightnessError(lines, res.model);
    res.iterations = s.iterations;
    res.converged = s.converged;
    res.timeMs = detail::nowMs() - t0;
    return res;
}

RefinementResult refineDivisionModelCeres(const std::vector<DetectedLine>& lines, const DivisionModel& initial,
                                          Size imageSize, int modelKind, const EstimationParams& params)
{
    return detail::refineDivisionModelCeres(lines, initial, imageSize, modelKind, params, 0.0);
}

RefinementResult detail::refineDivisionModelCeres(const std::vector<DetectedLine>& lines, const DivisionModel& initial,
                                                  Size imageSize, int modelKind, const EstimationParams& params,
                                                  double robustScale, bool refuseFolding, double discRadius)
{
    params.validate();
    if (!std::isfinite(robustScale) || robustScale < 0)
        CV_Error_(Error::StsOutOfRange, ("robustScale must be finite and >= 0, got %g", robustScale));
    checkKind(modelKind);
    if (imageSize.width <= 0 || imageSize.height <= 0)
        CV_Error_(Error::StsBadSize, ("image size must be positive, got %dx%d", imageSize.width, imageSize.height));
    const Point2d c0 = initial.center;
    const double R = discRadius > 0 ? discRadius : maxRadius(imageSize, c0);
    checkNotFolding(initial, R, "the starting model");
    const double t0 = detail::nowMs();
    RefinementResult res;
    res.error0 = straightnessError(lines, initial);
    const double R2 = R * R;
    // in the layout of LineResiduals<K>: k2 second when the centre is fixed
    double x0[4] = { initial.k1 * R2, 0.0, 0.0, initial.k2 * R2 * R2 };
    if (modelKind == MODEL_K1K2)
        x0[1] = initial.k2 * R2 * R2;
    // Only the fixed-centre one-parameter model has Equation 8 as a simple bound; the others are
    // checked for folding once refined.
    const bool wall = modelKind == MODEL_K1 && initial.k2 == 0.0;
    const SolveOutcome s = solveKind(modelKind, lines, c0, R, x0, initial.k2 * R2 * R2, wall, robustScale, params);
    DivisionModel m(s.x[0] / R2, c0, initial.k2);
    if (modelKind == MODEL_K1_CENTER || modelKind == MODEL_K1K2_CENTER)
        m.center = Point2d(c0.x + R * s.x[1], c0.y + R * s.x[2]);
    if (modelKind == MODEL_K1K2_CENTER)
        m.k2 = s.x[3] / (R2 * R2);
    if (modelKind == MODEL_K1K2)
        m.k2 = s.x[1] / (R2 * R2);
    const double rMax = discRadius > 0 ? discRadius : maxRadius(imageSize, m.center);
    const String what = format("the refined %s model", distortionModelName(modelKind).c_str());
    if (refuseFolding)
        checkNotFolding(m, rMax, what.c_str());
    res.model = m;
    res.p = m.toP(rMax);
    res.error = straightnessError(lines, m);
    res.iterations = s.iterations;
    res.converged = s.converged;
    res.timeMs = detail::nowMs() - t0;
    return res;
}

#else // LD_HAVE_CERES

namespace {

[[noreturn]] void noCeres(const char* what)
{
    CV_Error_(Error::StsNotImplemented,
              ("%s needs Ceres, and this build of ld has none: rebuild ld with -DLD_WITH_CERES=ON and libceres-dev "
               "installed (Ceres >= 2.0)", what));
}

} // namespace

RefinementResult refineDivisionCeres(const std::vector<DetectedLine>&, double, Point2d, double,
                                     const EstimationParams&)
{
    noCeres("refineDivisionCeres (the Ceres refinement)");
}

RefinementResult refineDivisionModelCeres(const std::vector<DetectedLine>& lines, const DivisionModel& initial,
                                          Size imageSize, int modelKind, const EstimationParams& params)
{
    return detail::refineDivisionModelCeres(lines, initial, imageSize, modelKind, params, 0.0);
}

RefinementResult detail::refineDivisionModelCeres(const std::vector<DetectedLine>&, const DivisionModel&, Size,
                                                  int modelKind, const EstimationParams&, double, bool, double)
{
    checkKind(modelKind);
    noCeres("refineDivisionModelCeres (the Ceres refinement and the k1-center / k1k2-center / k1k2 models)");
}

#endif // LD_HAVE_CERES

} // namespace ld
} // namespace cv
