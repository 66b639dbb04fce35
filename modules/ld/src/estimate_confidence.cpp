// How far to trust an estimate: its uncertainty in pixels, the evidence it rests on, and the
// verdict with its reasons (doc/confidence.md). Stage 3 (refinement_pipeline.cpp) computes the
// standard deviation of p; this file turns the outcome into the report a user reads.
#include "refinement_pipeline.hpp"
#include "improved_hough.hpp"

namespace cv {
namespace ld {
namespace detail {

namespace {

/** Evidence only near the centre: the lines' points reach less than this fraction of r_max. A
radial distortion moves a point by about r^3, so at half of r_max it shows an eighth of what it
does at the corners: the correction there is an eight-fold extrapolation of what the lines saw. */
const double kMinReach = 0.5;
/** Lines that disagree: their own p scatter more than this many times what their noise explains
(the square root of the reduced chi-square; 3 is where a normal scatter would have a 0.3 % tail). */
const double kMaxDisagreement = 3.0;
/** A refinement that moved far from the Hough value: more than half of the move at which stage 3
gives up on the lines (its runaway rule, refinement_pipeline.cpp: max(0.5, 3 grid steps) of
1 + p0). The grid puts the best p within half a step of p0 when the Hough peak is the lines'
peak, so half-way to the runaway limit the two clearly disagree. */
const double kFarFraction = 0.5;

/** The model is uncertain when one standard deviation of it moves the corner by more than this
many pixels: its 3-sigma band at the corner is then wider than 3 px, more than the residual
curvature any user accepts from a correction. It is a pixel of the size the estimate worked at
(working_scale.cpp): a photo of the same scene at twice that size is judged by 2 px of its own, as
the whole-image error of a correction and its floor double with the pixels. */
const double kMaxCornerStd = 1.0;

//! The region a lens's centre may lie in, as a fraction of r_max about the image centre (the
//! extended models' fallback bound, refinement_pipeline.cpp).
const double kCentreRegion = 0.2;

double medianOf(std::vector<double> v)
{
    if (v.empty())
        return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

/** What a change of the model by @p kappaStd (in k1 r_max^2) does at the farthest corner: how far
the photo's pixel that a corrected position shows moves, beyond a change of zoom. A zoom bends no
line and any framing of the corrected image absorbs it, so the displacement profile d(r) over
[0, r_max] is reduced by its least-squares zoom (d ~ a r, weighted by r as pixels are spread over
the disc) and what is left at r_max is reported; the larger of the two signs of the change. */
double cornerDisplacement(const DivisionModel& model, double rMax, double kappaStd)
{
    if (!std::isfinite(kappaStd))
        return std::numeric_limits<double>::infinity();
    double worst = 0;
    for (double sign : { -1.0, 1.0 })
    {
        DivisionModel m = model;
        m.k1 += sign * kappaStd / (rMax * rMax);
        const int samples = 32;
        std::vector<double> r(samples + 1), d(samples + 1);
        double num = 0, den = 0;
        for (int i = 1; i <= samples; ++i)
        {
            r[i] = rMax * i / samples;
            const double src = m.distortRadius(model.undistortRadius(r[i]));
            if (!(src >= 0) || !std::isfinite(src))
                return std::numeric_limits<double>::infinity();
            d[i] = src - r[i];
            num += d[i] * r[i] * r[i];
            den += r[i] * r[i] * r[i];
        }
        const double zoom = num / den;
        worst = std::max(worst, std::abs(d[samples] - zoom * rMax));
    }
    return worst;
}

} // namespace

double peakProminence(const std::vector<double>& scores, const std::vector<double>& coarse)
{
    /* The relief of the whole curve, 1 - lowest / best: a curve flat within 15 % over the whole
    range (the night photo) has a maximum that is noise, while a broad hump with a clear
    top (building.png: 0.33) does single out a region of p. Where the coarse-to-fine search left a
    value unscored, the coarse pass's scaled estimate stands in, and values neither scored nor
    estimated are interpolated between their neighbours: the search scores mostly near the peak,
    so the scored values alone would see a flat top where the curve has a clear peak. */
    const size_t n = scores.size();
    std::vector<double> v(n, std::numeric_limits<double>::quiet_NaN());
    double best = 0;
    for (size_t i = 0; i < n; ++i)
    {
        if (std::isfinite(scores[i]))
        {
            v[i] = scores[i];
            best = std::max(best, scores[i]);
        }
        else if (i < coarse.size() && std::isfinite(coarse[i]))
            v[i] = coarse[i];
    }
    if (!(best > 0))
        return 0.0;
    std::vector<double> filled;
    for (size_t i = 0; i < n; ++i)
    {
        if (std::isfinite(v[i]))
        {
            filled.push_back(v[i]);
            continue;
        }
        long l = (long)i - 1, r = (long)i + 1;
        while (l >= 0 && !std::isfinite(v[l]))
            --l;
        while (r < (long)n && !std::isfinite(v[r]))
            ++r;
        if (l >= 0 && r < (long)n)
            filled.push_back(v[l] + (v[r] - v[l]) * double((long)i - l) / double(r - l));
        else if (l >= 0)
            filled.push_back(v[l]);
        else if (r < (long)n)
            filled.push_back(v[r]);
    }
    return 1.0 - std::min(1.0, *std::min_element(filled.begin(), filled.end()) / best);
}

String imageCircleNote(const EstimationReport& report, const DivisionModel& model)
{
    String note = format("circular fisheye: its image circle (radius %.0f px) was found; the model was estimated "
                         "from the lines inside %.0f px of the centre, and p0 and the Hough curve are p about that "
                         "radius; kappa = k1 r_max^2 = %.4g",
                         report.imageCircleRadius, report.searchRadius, report.kappa);
    const double horizon = singularRadius(model);
    if (!std::isfinite(report.p))
        note += format("; the model's singular circle (the horizon, 90 degrees from the axis) lies %.0f px from the "
                       "centre, inside the frame, so the lens has no p and the correction is defined inside that "
                       "circle: the corrected image shows a field of view (ld_correct --fov, default %.0f degrees)",
                       horizon, kDefaultFovDeg);
    if (model.k2 != 0.0)
        note += "; k2 and the centre were fitted too (model k1k2-center): one parameter cannot follow a fisheye's "
                "projection out to its rim (doc/accuracy.md)";
    else
        note += "; a one-parameter model cannot follow a fisheye's projection out to its rim: --joint over several "
                "photos brings it closer (doc/accuracy.md)";
    return note;
}

String inscribedDiscNote(const EstimationReport& report, const DivisionModel& model)
{
    String note = format("full-frame fisheye beyond the reach of p: over the whole frame the lines wanted more "
                         "distortion than p = %.0f expresses (the singular circle of the best division model lies "
                         "inside the frame's corners), so the model was estimated from the lines inside the frame's "
                         "inscribed disc (%.0f px from the centre), and p0 and the Hough curve are p about that radius; "
                         "kappa = k1 r_max^2 = %.4g",
                         kMaxSearchedP, report.searchRadius, report.kappa);
    const double horizon = singularRadius(model);
    if (std::isfinite(horizon) && horizon <= maxRadius(report.imageSize, model.center))
        note += format("; the model's singular circle (the horizon) lies %.0f px from the centre, so the correction "
                       "is defined inside that circle: the corrected image shows a field of view (ld_correct --fov, "
                       "default %.0f degrees)",
                       horizon, kDefaultFovDeg);
    if (model.k2 != 0.0)
        note += "; k2 and the centre were fitted too (model k1k2-center)";
    return note;
}

void fillReport(EstimationReport& report, const Stage3Outcome& out, const EstimationParams& params,
                double workingPixel)
{
    const RefinementResult& chosen = out.chosen;
    report.newton = out.newton;
    report.ceres = out.ceres;
    report.refinedBy = out.producedBy;
    report.fittedModel = out.modelKind;
    // p, pStd and the verdicts are about the radius stage 2 and 3 worked in (out.rMax): the
    // image's r_max, or a circular fisheye's disc (then the frame's figures follow at the end).
    const double pSearch = chosen.p;
    report.rMax = out.rMax;
    report.searchRadius = out.rMax;
    report.p = chosen.p;
    report.k1 = chosen.model.k1;
    report.error0 = chosen.error0;
    report.error = chosen.error;
    report.numLines = (int)report.lines.size();
    report.numPoints = 0;
    for (const DetectedLine& l : report.lines)
        report.numPoints += (int)l.points.size();
    report.warnings.insert(report.warnings.end(), out.warnings.begin(), out.warnings.end());
    report.linesFound = true;

    // Uncertainty
    report.pStd = out.pStd;
    // kappa = k1 r_max^2 = -p / (1 + p), so d kappa = -d p / (1 + p)^2
    const double kappaStd = out.pStd / ((1 + pSearch) * (1 + pSearch));
    report.cornerStd = out.cornerStd >= 0 ? out.cornerStd : cornerDisplacement(chosen.model, out.rMax, kappaStd);
    report.imageStd = out.imageStd >= 0 ? out.imageStd : std::numeric_limits<double>::quiet_NaN();
    report.centerStd = out.centerStd;
    report.k2Std = out.k2Std;

    // Evidence
    EstimationEvidence& ev = report.evidence;
    std::vector<double> radii;
    for (const DetectedLine& l : report.lines)
        for (const Point2f& p : l.points)
            radii.push_back(norm(Point2d(p) - chosen.model.center) / out.rMax);
    if (!radii.empty())
    {
        const size_t k = (size_t)(0.9 * (radii.size() - 1));
        std::nth_element(radii.begin(), radii.begin() + k, radii.end());
        ev.reach = radii[k];
    }
    ev.lineAgreement = out.agreement;
    std::vector<double> lp;
    for (double v : out.lineP)
        if (std::isfinite(v))
            lp.push_back(v);
    if (lp.size() >= 2)
    {
        const double m = medianOf(lp);
        std::vector<double> dev;
        for (double v : lp)
            dev.push_back(std::abs(v - m));
        ev.lineSpreadP = 1.4826 * medianOf(dev);
    }
    if (ev.peakProminence < 0) // not given by the caller: the reported curve alone
        ev.peakProminence = peakProminence(report.houghScores, {});
    if (!report.pValues.empty())
    {
        ev.pSearchedMin = report.pValues.front();
        ev.pSearchedMax = report.pValues.back();
        ev.atRangeEnd = report.p0 >= ev.pSearchedMax - 1e-9 ||
                        (report.p0 <= ev.pSearchedMin + 1e-9 && ev.pSearchedMin > -0.5 + params.pStep);
    }

    // Verdict: each reason as a sentence a user can act on.
    std::vector<String> reasons;
    if (ev.atRangeEnd)
        reasons.push_back(format("the best p of the Hough search (%.2f) lies at the end of the searched range "
                                 "[%.2f, %.2f]: the lens may be beyond what the division model about the image "
                                 "centre expresses (a circular fisheye?)",
                                 report.p0, ev.pSearchedMin, ev.pSearchedMax));
    if (ev.peakProminence < kMinProminence)
        reasons.push_back(format("the Hough score curve has no clear peak (it is flat within %.0f %% over the "
                                 "searched range, under %.0f %%): the lines do not single out one distortion; check "
                                 "the corrected image, or estimate from several photos of the camera with --joint",
                                 100 * ev.peakProminence, 100 * kMinProminence));
    if (ev.reach < kMinReach)
        reasons.push_back(format("the lines lie near the centre (their points reach %.0f %% of the way to the "
                                 "corners): the correction of the borders is an extrapolation; use photos with "
                                 "straight lines near the borders, or --joint",
                                 100 * ev.reach));
    const double far = kFarFraction * runawayShift(report.p0, params);
    if (out.modelKind == MODEL_K1 && std::abs(pSearch - report.p0) > far)
        reasons.push_back(format("the refinement moved p from the Hough value %.2f to %.3f, more than %.2f (half the "
                                 "move at which the lines are rejected): the Hough peak and the lines' straightness "
                                 "disagree; check the lines (--lines) and the score curve (--score-plot)",
                                 report.p0, pSearch, far));
    if (!out.automaticModel && out.modelKind != params.model)
        reasons.push_back("the extended model's centre (or k2) is not determined by these lines (see the warning "
                          "above): the one-parameter model was returned instead");
    // A centre whose 3-sigma range covers the whole region a lens's centre may lie in (the
    // fallback's bound, a fifth of r_max about the image centre) is not determined by the lines.
    const double centreSd = std::hypot(report.centerStd.x, report.centerStd.y);
    if ((out.modelKind == MODEL_K1_CENTER || out.modelKind == MODEL_K1K2_CENTER) &&
        !(3 * centreSd <= kCentreRegion * out.rMax))
        reasons.push_back(format("the %s model's centre is not determined by these lines (standard deviation %.0f px): "
                                 "use --model k1, or add photos with --joint",
                                 distortionModelName(out.modelKind).c_str(), centreSd));
    if (!(report.cornerStd <= kMaxCornerStd * workingPixel))
        reasons.push_back(format("the model is uncertain: one standard deviation of p (%.3g) %s%s; add photos with "
                                 "--joint",
                                 out.pStd,
                                 std::isfinite(report.cornerStd)
                                     ? format("moves the corners by %.1f px", report.cornerStd).c_str()
                                     // cornerDisplacement: the changed model has no distorted position for the
                                     // corner (a pincushion near the fold p = -0.5)
                                     : "takes the model to one that folds the image before its corners",
                                 ev.lineAgreement > kMaxDisagreement
                                     ? format(" (the lines disagree: each alone wants a different p, spread %.3f, %.1f "
                                              "times what their noise explains; some may be curved, or the lens may "
                                              "need --model k1-center)",
                                              ev.lineSpreadP, ev.lineAgreement).c_str()
                                     : ""));
    report.reliable = reasons.empty();
    for (String& r : reasons)
        report.warnings.push_back("unreliable: " + r);

    /* kappa = k1 r_max^2 about the image's own r_max, defined for every lens; p = -kappa / (1 +
    kappa) only while kappa > -1, i.e. while the singular circle lies beyond the frame's corners.
    A circular fisheye's model was estimated in a disc (out.searchRadius), where p is defined; for
    the frame its p is NaN ("not defined") when its singular circle is inside the frame. */
    report.imageCircleRadius = out.imageCircleRadius;
    if (out.searchRadius > 0)
        report.rMax = maxRadius(out.imageSize, chosen.model.center);
    const double toFrame = (report.rMax / out.rMax) * (report.rMax / out.rMax);
    report.kappa = chosen.model.k1 * report.rMax * report.rMax;
    report.kappaStd = kappaStd * toFrame;
    if (out.searchRadius > 0)
    {   // toP is NaN where the singular circle lies within r_max (k2 included)
        report.p = chosen.model.toP(report.rMax);
        report.pStd = std::isfinite(report.p) ? report.kappaStd * (1.0 + report.p) * (1.0 + report.p)
                                              : std::numeric_limits<double>::quiet_NaN();
    }
}

} // namespace detail
} // namespace ld
} // namespace cv
