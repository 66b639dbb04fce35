// The C API gives what the C++ API gives: same model, report, lines, score curve, corrected
// pixels and points, for every image format it accepts and for strided views.
#include <ld/ld.h>
#include "capi_test_mat.hpp"
#include "ld_c_param_field.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/ld.hpp>
#include "synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace {

cv::Mat scene(double p, cv::Size size, int seed, bool color = false, cv::ld::DivisionModel* truth = nullptr)
{
    cv::ld::SyntheticSceneParams sp;
    sp.p = p;
    sp.size = size;
    sp.seed = seed;
    sp.color = color;
    cv::ld::DivisionModel m;
    cv::Mat img = cv::ld::renderDistortedScene(sp, m);
    if (truth)
        *truth = m;
    return img;
}

//! A view of @p m inside a larger buffer, rows padded by @p pad bytes of @p fill.
struct Padded
{
    cv::Mat storage, roi;
    Padded(const cv::Mat& m, int padElems, uchar fill)
    {
        storage.create(m.rows, m.cols + padElems, m.type());
        storage.setTo(cv::Scalar::all(fill));
        roi = storage(cv::Rect(0, 0, m.cols, m.rows));
        m.copyTo(roi);
    }
};

ld_params defaults()
{
    ld_params p;
    p.struct_size = sizeof p;
    EXPECT_EQ(ld_params_init(&p), LD_OK);
    return p;
}

void expectSameEstimate(const cv::Mat& img, const ld_params& cp, const cv::ld::EstimationParams& ep)
{
    cv::ld::EstimationReport ref;
    const cv::ld::DivisionModel m = cv::ld::estimateDivisionModel(img, ep, &ref);

    const ld_image v = viewOf(img);
    ld_model model;
    model.struct_size = sizeof model;
    ld_report rep;
    rep.struct_size = sizeof rep;
    ld_result* res = nullptr;
    ASSERT_EQ(ld_estimate(&v, &cp, &model, &rep, &res), LD_OK) << ld_last_error_message();
    EXPECT_STREQ(ld_last_error_message(), "");
    EXPECT_EQ(model.k1, m.k1);
    EXPECT_EQ(model.k2, m.k2);
    EXPECT_EQ(model.cx, m.center.x);
    EXPECT_EQ(model.cy, m.center.y);
    EXPECT_EQ(model.p, ref.p);
    EXPECT_EQ(rep.p0, ref.p0);
    EXPECT_EQ(rep.p, ref.p);
    EXPECT_EQ(rep.k1, ref.k1);
    EXPECT_EQ(rep.error0, ref.error0);
    EXPECT_EQ(rep.error, ref.error);
    EXPECT_EQ(rep.r_max, ref.rMax);
    EXPECT_EQ(rep.num_edge_points, ref.numEdgePoints);
    EXPECT_EQ(rep.num_lines, ref.numLines);
    EXPECT_EQ(rep.num_points, ref.numPoints);
    EXPECT_EQ(rep.lines_found, 1);
    EXPECT_EQ(rep.width, img.cols);
    EXPECT_EQ(rep.height, img.rows);
    EXPECT_EQ(rep.iterations, ref.refinedBy == cv::ld::REFINE_CERES ? ref.ceres.iterations : ref.newton.iterations);
    EXPECT_GT(rep.time_total_ms, 0.0);
    // how far to trust it, as the C++ report says
    EXPECT_EQ(rep.refined_by, ref.refinedBy);
    EXPECT_EQ(rep.fitted_model, ref.fittedModel);
    EXPECT_EQ(rep.p_std, ref.pStd);
    EXPECT_EQ(rep.corner_px, ref.cornerStd);
    EXPECT_EQ(rep.image_px, ref.imageStd);
    EXPECT_EQ(rep.working_width, ref.workingSize.width);
    EXPECT_EQ(rep.working_height, ref.workingSize.height);
    EXPECT_GT(rep.image_px, 0.0);
    EXPECT_EQ(rep.reach, ref.evidence.reach);
    EXPECT_EQ(rep.line_agreement, ref.evidence.lineAgreement);
    EXPECT_EQ(rep.line_spread_p, ref.evidence.lineSpreadP);
    EXPECT_EQ(rep.peak_prominence, ref.evidence.peakProminence);
    EXPECT_EQ(rep.p_searched_min, ref.evidence.pSearchedMin);
    EXPECT_EQ(rep.p_searched_max, ref.evidence.pSearchedMax);
    EXPECT_EQ(rep.at_range_end, ref.evidence.atRangeEnd ? 1 : 0);
    EXPECT_EQ(rep.reliable, ref.reliable ? 1 : 0);
    EXPECT_EQ(rep.center_std_x, ref.centerStd.x);
    EXPECT_EQ(rep.center_std_y, ref.centerStd.y);
    EXPECT_EQ(rep.k2_std, ref.k2Std);

    size_t n = 0;
    ASSERT_EQ(ld_result_line_count(res, &n), LD_OK);
    ASSERT_EQ(n, ref.lines.size());
    for (size_t i = 0; i < n; ++i)
    {
        double angle, distance, votes;
        size_t np = 0;
        ASSERT_EQ(ld_result_line(res, i, &angle, &distance, &votes, &np), LD_OK);
        EXPECT_EQ(angle, ref.lines[i].line.angle);
        EXPECT_EQ(distance, ref.lines[i].line.distance);
        EXPECT_EQ(votes, ref.lines[i].line.votes);
        ASSERT_EQ(np, ref.lines[i].points.size());
        std::vector<double> xy(2 * np);
        size_t got = 0;
        ASSERT_EQ(ld_result_line_points(res, i, xy.data(), np, &got), LD_OK);
        ASSERT_EQ(got, np);
        const float* fxy = nullptr;
        ASSERT_EQ(ld_result_line_points_ptr(res, i, &fxy, &got), LD_OK);
        for (size_t k = 0; k < np; ++k)
        {
            EXPECT_EQ(xy[2 * k], ref.lines[i].points[k].x);
            EXPECT_EQ(xy[2 * k + 1], ref.lines[i].points[k].y);
            EXPECT_EQ(fxy[2 * k], ref.lines[i].points[k].x);
            EXPECT_EQ(fxy[2 * k + 1], ref.lines[i].points[k].y);
        }
    }
    size_t ns = 0;
    ASSERT_EQ(ld_result_scores(res, nullptr, nullptr, 0, &ns), LD_OK);
    ASSERT_EQ(ns, ref.pValues.size());
    std::vector<double> pv(ns), sc(ns);
    ASSERT_EQ(ld_result_scores(res, pv.data(), sc.data(), ns, &ns), LD_OK);
    for (size_t k = 0; k < ns; ++k)
    {
        EXPECT_EQ(pv[k], ref.pValues[k]);
        if (std::isnan(ref.houghScores[k]))
            EXPECT_TRUE(std::isnan(sc[k]));
        else
            EXPECT_EQ(sc[k], ref.houghScores[k]);
    }
    size_t nw = 0;
    ASSERT_EQ(ld_result_warning_count(res, &nw), LD_OK);
    ASSERT_EQ(nw, ref.warnings.size());
    for (size_t k = 0; k < nw; ++k)
    {
        const char* text = nullptr;
        ASSERT_EQ(ld_result_warning(res, k, &text), LD_OK);
        EXPECT_EQ(ref.warnings[k], text);
    }
    // The handle's own copies of the model and the report agree with the direct outputs.
    ld_model m2;
    m2.struct_size = sizeof m2;
    ld_report r2;
    r2.struct_size = sizeof r2;
    ASSERT_EQ(ld_result_model(res, &m2), LD_OK);
    ASSERT_EQ(ld_result_report(res, &r2), LD_OK);
    EXPECT_EQ(std::memcmp(&m2, &model, sizeof m2), 0);
    EXPECT_EQ(r2.p, rep.p);
    EXPECT_EQ(r2.num_points, rep.num_points);
    ld_result_destroy(res);
}

} // namespace

TEST(CapiEstimate, SameAsCppApiGray)
{
    const cv::Mat img = scene(1.0, cv::Size(400, 300), 1);
    expectSameEstimate(img, defaults(), cv::ld::EstimationParams());
}

TEST(CapiEstimate, SameAsCppApiEveryFormatAndStride)
{
    const cv::Mat gray = scene(0.8, cv::Size(320, 240), 7, false);
    const cv::Mat bgr = scene(0.8, cv::Size(320, 240), 7, true);
    cv::Mat bgra, g16, g32;
    cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
    gray.convertTo(g16, CV_16U, 257.0);
    gray.convertTo(g32, CV_32F, 1.0 / 255.0);
    ld_params cp = defaults();
    cp.p_max = 1.5;
    cv::ld::EstimationParams ep;
    ep.pMax = 1.5;
    for (const cv::Mat* m : std::vector<const cv::Mat*>{ &gray, &bgr, &bgra, &g16, &g32 })
    {
        SCOPED_TRACE(cv::typeToString(m->type()));
        expectSameEstimate(*m, cp, ep);
        const Padded padded(*m, 13, 0x5a);
        expectSameEstimate(padded.roi, cp, ep);
    }
}

TEST(CapiEstimate, RecoversTruth)
{
    cv::ld::DivisionModel truth;
    const cv::Mat img = scene(1.5, cv::Size(480, 360), 3, false, &truth);
    const ld_image v = viewOf(img);
    ld_model model;
    model.struct_size = sizeof model;
    ASSERT_EQ(ld_estimate(&v, nullptr, &model, nullptr, nullptr), LD_OK) << ld_last_error_message();
    EXPECT_NEAR(model.p, 1.5, 0.05);
}

TEST(CapiEstimate, EveryParameterReachesTheCore)
{
    // Set each field to a valid non-default value: the C and C++ estimates must still agree, which
    // they cannot if a field is dropped or mapped to the wrong core parameter.
    const cv::Mat img = scene(0.6, cv::Size(320, 240), 5);
    ld_params cp = defaults();
    cp.canny_sigma = 1.5;
    cp.canny_low = 0.6;
    cp.canny_high = 0.85;
    cp.max_distance = 2.5;
    cp.max_angle = 3.0;
    cp.max_lines = 20;
    cp.angle_step = 0.2;
    cp.distance_step = 1.5;
    cp.p_min = 0.1;
    cp.p_max = 1.2;
    cp.p_step = 0.05;
    cp.min_length = 8;
    cp.min_angle_sep = 3.0;
    cp.min_distance_sep = 15.0;
    cp.newton_step = 2e-4;
    cp.newton_tolerance = 1e-7;
    cp.max_iterations = 50;
    cp.cross_check_tolerance = 1e-3;
    cp.subpixel_edges = 0;
    cp.refine_tolerance = 1e-9;
    cp.extend_strong_lenses = 0;
    cv::ld::EstimationParams ep;
    ep.cannySigma = 1.5;
    ep.cannyLow = 0.6;
    ep.cannyHigh = 0.85;
    ep.maxDistance = 2.5;
    ep.maxAngle = 3.0;
    ep.maxLines = 20;
    ep.angleStep = 0.2;
    ep.distanceStep = 1.5;
    ep.pMin = 0.1;
    ep.pMax = 1.2;
    ep.pStep = 0.05;
    ep.minLength = 8;
    ep.minAngleSep = 3.0;
    ep.minDistanceSep = 15.0;
    ep.newtonStep = 2e-4;
    ep.newtonTolerance = 1e-7;
    ep.maxIterations = 50;
    ep.crossCheckTolerance = 1e-3;
    ep.subpixelEdges = false;
    ep.refineTolerance = 1e-9;
    ep.extendStrongLenses = false;
    expectSameEstimate(img, cp, ep);
    cp.fast_search = 1;
    ep.fastSearch = true;
    expectSameEstimate(img, cp, ep);
}

TEST(CapiEstimate, NoLinesFillsReport)
{
    cv::Mat flat(120, 160, CV_8UC1, cv::Scalar(77));
    const ld_image v = viewOf(flat);
    ld_report rep;
    rep.struct_size = sizeof rep;
    ld_model model;
    model.struct_size = sizeof model;
    model.k1 = 5;
    ld_result* res = reinterpret_cast<ld_result*>(&rep);
    EXPECT_EQ(ld_estimate(&v, nullptr, &model, &rep, &res), LD_ERROR_NO_LINES);
    EXPECT_NE(std::strstr(ld_last_error_message(), "no lines found"), nullptr);
    EXPECT_EQ(res, nullptr);
    EXPECT_EQ(model.k1, 0.0);
    EXPECT_EQ(rep.lines_found, 0);
    EXPECT_EQ(rep.width, 160);
    EXPECT_EQ(rep.num_edge_points, 0);
}

namespace {

void expectSameUndistort(const cv::Mat& src, const cv::ld::DivisionModel& m, double alpha, cv::Size outSize,
                         int interpolation)
{
    ld_model model;
    model.struct_size = sizeof model;
    model.k1 = m.k1;
    model.k2 = m.k2;
    model.cx = m.center.x;
    model.cy = m.center.y;
    model.p = 12345; // output only: must be ignored
    ld_undistort_options o;
    o.struct_size = sizeof o;
    ASSERT_EQ(ld_undistort_options_init(&o), LD_OK);
    o.alpha = alpha;
    o.output_width = outSize.width;
    o.output_height = outSize.height;
    o.interpolation = interpolation;
    o.border_value = 3;
    const cv::Size out = outSize.width ? outSize : src.size();

    cv::Mat ref;
    cv::ld::undistortDivision(src, ref, m, alpha, outSize, interpolation, cv::BORDER_CONSTANT, cv::Scalar::all(3));

    // A padded destination: the padding must survive.
    const cv::Mat blank(out, src.type(), cv::Scalar::all(0));
    Padded dst(blank, 5, 0xa5);
    const ld_image sv = viewOf(src), dv = viewOf(dst.roi);
    ASSERT_EQ(ld_undistort(&sv, &dv, &model, &o), LD_OK) << ld_last_error_message();
    cv::Mat diff;
    cv::absdiff(dst.roi, ref, diff);
    double maxDiff = 0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &maxDiff);
    // remap rounds float maps to 1/32 px itself; the C API's precomputed fixed-point maps give the
    // same pixels but for rounding ties.
    const double tol = src.depth() == CV_32F ? 1e-3 : 1.0;
    EXPECT_LE(maxDiff, tol);
    EXPECT_LT(cv::countNonZero(diff.reshape(1) > tol * 0.5), (int)(diff.total() / 1000) + 1);
    cv::Mat pad = dst.storage(cv::Rect(out.width, 0, 5, out.height));
    EXPECT_EQ(cv::countNonZero(pad.reshape(1) != 0xa5), 0) << "the padding of dst was written";

    // The undistorter gives exactly the same pixels, frame after frame.
    ld_undistorter* u = nullptr;
    ASSERT_EQ(ld_undistorter_create(&model, src.cols, src.rows, &o, &u), LD_OK) << ld_last_error_message();
    for (int frame = 0; frame < 2; ++frame)
    {
        cv::Mat again(out, src.type(), cv::Scalar::all(0));
        const ld_image av = viewOf(again);
        ASSERT_EQ(ld_undistorter_apply(u, &sv, &av), LD_OK) << ld_last_error_message();
        cv::Mat d2;
        cv::absdiff(again, dst.roi, d2);
        EXPECT_EQ(cv::countNonZero(d2.reshape(1)), 0);
    }
    ld_undistorter_destroy(u);
}

} // namespace

TEST(CapiUndistort, SameAsCppApi)
{
    cv::ld::DivisionModel truth;
    const cv::Mat gray = scene(1.0, cv::Size(320, 240), 2, false, &truth);
    const cv::Mat bgr = scene(1.0, cv::Size(320, 240), 2, true);
    cv::Mat bgra, g16, g32;
    cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
    gray.convertTo(g16, CV_16U, 257.0);
    gray.convertTo(g32, CV_32F, 1.0 / 255.0);
    for (const cv::Mat* m : std::vector<const cv::Mat*>{ &gray, &bgr, &bgra, &g16, &g32 })
    {
        SCOPED_TRACE(cv::typeToString(m->type()));
        expectSameUndistort(*m, truth, -1.0, cv::Size(), LD_INTERP_LINEAR);
    }
    expectSameUndistort(gray, truth, 0.0, cv::Size(), LD_INTERP_LINEAR);
    expectSameUndistort(gray, truth, 1.0, cv::Size(400, 200), LD_INTERP_CUBIC);
    expectSameUndistort(bgr, truth, 0.5, cv::Size(160, 120), LD_INTERP_LANCZOS4);
    expectSameUndistort(gray, truth, -1.0, cv::Size(), LD_INTERP_NEAREST);
}

TEST(CapiUndistort, InPlaceAndOverlapping)
{
    cv::ld::DivisionModel truth;
    const cv::Mat gray = scene(0.7, cv::Size(200, 150), 4, false, &truth);
    ld_model model;
    model.struct_size = sizeof model;
    ASSERT_EQ(ld_model_from_p(0.7, 200, 150, &model), LD_OK);
    cv::Mat ref;
    const ld_image sv = viewOf(gray);
    ref.create(gray.size(), gray.type());
    const ld_image rv = viewOf(ref);
    ASSERT_EQ(ld_undistort(&sv, &rv, &model, nullptr), LD_OK);

    cv::Mat inplace = gray.clone();
    const ld_image iv = viewOf(inplace);
    ASSERT_EQ(ld_undistort(&iv, &iv, &model, nullptr), LD_OK);
    EXPECT_EQ(cv::countNonZero(inplace != ref), 0);

    // dst starts one row into src's buffer
    cv::Mat big(gray.rows + 1, gray.cols, CV_8UC1);
    gray.copyTo(big.rowRange(0, gray.rows));
    const ld_image s2 = viewOf(big.rowRange(0, gray.rows)), d2 = viewOf(big.rowRange(1, gray.rows + 1));
    ASSERT_EQ(ld_undistort(&s2, &d2, &model, nullptr), LD_OK);
    EXPECT_EQ(cv::countNonZero(big.rowRange(1, gray.rows + 1) != ref), 0);
}

TEST(CapiPoints, SameAsCppApi)
{
    const cv::ld::DivisionModel m = cv::ld::DivisionModel::fromP(1.2, cv::Size(640, 480));
    ld_model model;
    model.struct_size = sizeof model;
    ASSERT_EQ(ld_model_from_p(1.2, 640, 480, &model), LD_OK);
    EXPECT_EQ(model.k1, m.k1);
    EXPECT_EQ(model.cx, m.center.x);
    std::vector<cv::Point2d> pts;
    for (int i = 0; i < 200; ++i)
        pts.emplace_back((i * 37) % 640, (i * 53) % 480);
    std::vector<cv::Point2d> refU, refD;
    cv::ld::undistortPointsDivision(pts, refU, m);
    cv::ld::distortPointsDivision(refU, refD, m);
    std::vector<double> u(2 * pts.size()), d(2 * pts.size());
    ASSERT_EQ(ld_undistort_points(&model, &pts[0].x, u.data(), pts.size()), LD_OK);
    ASSERT_EQ(ld_distort_points(&model, u.data(), d.data(), pts.size()), LD_OK);
    for (size_t i = 0; i < pts.size(); ++i)
    {
        EXPECT_EQ(u[2 * i], refU[i].x);
        EXPECT_EQ(u[2 * i + 1], refU[i].y);
        EXPECT_EQ(d[2 * i], refD[i].x);
        EXPECT_NEAR(d[2 * i + 1], pts[i].y, 1e-9);
    }
}

TEST(CapiStructs, AReportOfTheFirstLayoutIsStillFilled)
{
    // ABI rule 2: a caller built before the confidence fields were appended passes the first
    // layout's size; the library fills that much and nothing past it.
    const size_t first = offsetof(ld_report, time_total_ms) + sizeof(double);
    struct
    {
        ld_report report;
        unsigned char guard[8];
    } s;
    std::memset(&s, 0xcc, sizeof s);
    s.report.struct_size = first;
    const cv::Mat img = scene(1.0, cv::Size(320, 240), 1);
    const ld_image v = viewOf(img);
    ASSERT_EQ(ld_estimate(&v, nullptr, nullptr, &s.report, nullptr), LD_OK) << ld_last_error_message();
    EXPECT_EQ(s.report.struct_size, first);
    EXPECT_EQ(s.report.lines_found, 1);
    EXPECT_GT(s.report.time_total_ms, 0.0);
    const unsigned char* past = reinterpret_cast<const unsigned char*>(&s.report) + first;
    for (size_t i = 0; i < sizeof(ld_report) - first; ++i)
        EXPECT_EQ(past[i], 0xcc) << "byte " << i << " past the first layout was written";
    // a size below the first layout is refused, naming the struct
    s.report.struct_size = first - 8;
    EXPECT_EQ(ld_estimate(&v, nullptr, nullptr, &s.report, nullptr), LD_ERROR_STRUCT_SIZE);
    EXPECT_NE(std::string(ld_last_error_message()).find("report->struct_size"), std::string::npos)
        << ld_last_error_message();
}

TEST(CapiStructs, OutputsWriteNoFurtherThanStructSize)
{
    // The library writes an output struct only up to its struct_size, whatever else lies beyond.
    struct
    {
        ld_model model;
        unsigned char guard[32];
    } s;
    std::memset(&s, 0xcc, sizeof s);
    s.model.struct_size = sizeof(ld_model);
    ASSERT_EQ(ld_model_from_p(0.3, 100, 100, &s.model), LD_OK);
    for (unsigned char g : s.guard)
        EXPECT_EQ(g, 0xcc);
}

// ---- the table of parameters: every row has its field in ld_params, with the core's default ------

namespace {

// The field a row describes, read and written through its offset as a C caller would.
double fieldAt(const ld_params& p, const ld_param_info& info)
{
    return ld_c_internal::paramField(p, info.offset, info.type == LD_PARAM_DOUBLE);
}

void setFieldAt(ld_params& p, const ld_param_info& info, double value)
{
    ld_c_internal::setParamField(p, info.offset, info.type == LD_PARAM_DOUBLE, value);
}

ld_param_info describe(size_t i)
{
    ld_param_info info;
    info.struct_size = sizeof info;
    EXPECT_EQ(ld_param_describe(i, &info), LD_OK) << ld_last_error_message();
    return info;
}

} // namespace

TEST(CapiParams, EveryRowOfTheTableHasItsCField)
{
    ASSERT_EQ(ld_param_count(), cv::ld::paramCount());
    const ld_params init = defaults();
    const cv::ld::EstimationParams core;
    std::vector<std::pair<size_t, size_t>> spans; // offset, size: every field of ld_params but struct_size
    for (size_t i = 0; i < ld_param_count(); ++i)
    {
        const ld_param_info info = describe(i);
        const cv::ld::ParamInfo& c = cv::ld::paramInfo(i);
        SCOPED_TRACE(info.name);
        EXPECT_STREQ(info.name, c.cName);
        EXPECT_STREQ(info.cli_flag, c.flag);
        EXPECT_STREQ(info.cxx_name, c.name);
        EXPECT_STREQ(info.help, c.help);
        EXPECT_STREQ(info.choices, c.choices);
        EXPECT_EQ(info.type, c.type);
        EXPECT_EQ(info.stage, c.stage);
        EXPECT_EQ(info.min_value, c.minValue);
        EXPECT_EQ(info.max_value, c.maxValue);
        EXPECT_EQ(info.min_exclusive != 0, c.minExclusive);
        EXPECT_EQ(info.max_exclusive != 0, c.maxExclusive);
        const size_t size = info.type == LD_PARAM_DOUBLE ? sizeof(double) : sizeof(int);
        ASSERT_LE(info.offset + size, sizeof(ld_params));
        spans.emplace_back(info.offset, size);
        // ld_params_init sets what the C++ constructor sets
        EXPECT_EQ(info.default_value, cv::ld::getParam(core, i));
        EXPECT_EQ(fieldAt(init, info), info.default_value);
    }
    // ...and ld_params has no field the table lacks: the fields tile the struct up to padding.
    std::sort(spans.begin(), spans.end());
    size_t end = offsetof(ld_params, canny_sigma);
    for (const auto& s : spans)
    {
        EXPECT_GE(s.first, end) << "fields overlap at offset " << s.first;
        EXPECT_LT(s.first - end, s.second) << "a gap before offset " << s.first << " holds a field the table lacks";
        end = s.first + s.second;
    }
    EXPECT_LT(sizeof(ld_params) - end, sizeof(double)) << "a field past the table's last";
    ld_param_info info;
    info.struct_size = sizeof info;
    EXPECT_EQ(ld_param_describe(ld_param_count(), &info), LD_ERROR_OUT_OF_RANGE);
    info.struct_size = 3;
    EXPECT_EQ(ld_param_describe(0, &info), LD_ERROR_STRUCT_SIZE);
}

TEST(CapiParams, ABadValueOfEveryFieldIsNamed)
{
    // Each field, spoiled alone, fails the estimate naming that field: the field reaches the
    // core's parameter of the same row (whose validation names it), not another one.
    const cv::Mat img(16, 16, CV_8UC1, cv::Scalar(0));
    const ld_image v = viewOf(img);
    for (size_t i = 0; i < ld_param_count(); ++i)
    {
        const ld_param_info info = describe(i);
        SCOPED_TRACE(info.name);
        ld_params p = defaults();
        double bad = std::isfinite(info.min_value) ? info.min_value - 1 : info.max_value + 1;
        if (info.type == LD_PARAM_DOUBLE)
            bad = std::nan("");
        setFieldAt(p, info, bad);
        const ld_status st = ld_estimate(&v, &p, nullptr, nullptr, nullptr);
        EXPECT_TRUE(st == LD_ERROR_INVALID_ARGUMENT || st == LD_ERROR_OUT_OF_RANGE) << ld_status_string(st);
        EXPECT_EQ(std::string(ld_last_error_message()).find("ld_estimate: params->" + std::string(info.name)), 0u)
            << ld_last_error_message();
    }
}

TEST(CapiParams, TheFirstLayoutKeepsTheAppendedDefaults)
{
    // ABI rule 2: a caller built before subpixel_edges and refine_tolerance passes the first
    // layout's size, one built before extend_strong_lenses the size that ends at refine_tolerance;
    // what lies past it is never read (0xcc would be invalid), and those fields take their defaults.
    const size_t first = offsetof(ld_params, cross_check_tolerance) + sizeof(double);
    const size_t second = offsetof(ld_params, refine_tolerance) + sizeof(double);
    const cv::Mat img = scene(0.8, cv::Size(320, 240), 3);
    const ld_image v = viewOf(img);
    const cv::ld::DivisionModel ref = cv::ld::estimateDivisionModel(img, cv::ld::EstimationParams());
    ld_params p;
    for (const size_t size : { first, second })
    {
        SCOPED_TRACE(size);
        std::memset(&p, 0xcc, sizeof p);
        p.struct_size = size;
        ASSERT_EQ(ld_params_init(&p), LD_OK);
        const unsigned char* past = reinterpret_cast<const unsigned char*>(&p) + size;
        for (size_t i = 0; i < sizeof(ld_params) - size; ++i)
            EXPECT_EQ(past[i], 0xcc) << "byte " << i << " past the caller's layout was written";
        if (size == second)
        {
            EXPECT_EQ(p.subpixel_edges, 1);
            EXPECT_EQ(p.refine_tolerance, 1e-8);
        }
        ld_model m;
        m.struct_size = sizeof m;
        ASSERT_EQ(ld_estimate(&v, &p, &m, nullptr, nullptr), LD_OK) << ld_last_error_message();
        EXPECT_EQ(m.k1, ref.k1);
    }
    p.struct_size = first - 8;
    EXPECT_EQ(ld_params_init(&p), LD_ERROR_STRUCT_SIZE);
}
