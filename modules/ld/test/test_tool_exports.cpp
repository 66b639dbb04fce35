// Exports for lensfun (ptlens, poly3), Hugin (PTO a, b, c), ffmpeg (lenscorrection) and
// compositing (STMap), and OpenCV's new camera matrix for ld's framings. Each export goes back
// through the tool's own formula, written here from the tool's documentation (not through the
// export's sourcePoint), and must reproduce the division model within the error it reports, and
// that error within a stated bound.
#include "test_precomp.hpp"
#include "opencv2/ld/tool_exports.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <regex>
#include <string>

namespace opencv_test {
namespace {

const Size kSizes[] = { Size(1072, 712), Size(640, 480) };
const double kP[] = { 0.3, 1.0, 2.0 };

// Stated bounds on the largest fit error (px, distorted image, over the output pixels whose
// source is in the image), per p of kP, for images up to 1072 px wide.
// Measured (1072x712 / 640x480): ptlens 0.057 / 0.044, 0.50 / 0.37, 0.91 / 0.67 px; poly3 2.6 / 2.0,
// 9.5 / 7.4, 15 / 12 px; ffmpeg 0.37 / 0.23, 1.7 / 1.1, 2.8 / 1.8 px.
const double kPTLensMax[] = { 0.08, 0.6, 1.2 };
const double kPoly3Max[] = { 3.5, 12.0, 20.0 };
const double kFFmpegMax[] = { 0.5, 2.2, 3.5 };

// Largest distance between a tool's source position and the exact one, over every output pixel
// whose exact source lies in the image. toolSource returns false where the formula has no value.
double measure(const DivisionModel& model, Size size, double scale,
               const std::function<Point2d(Point2d)>& toolSource, double* rms = nullptr)
{
    double worst = 0, sum2 = 0;
    int n = 0;
    for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
        {
            const Point2d q(x, y);
            const Point2d exact = model.distortPoint(model.center + (q - model.center) * scale);
            if (!(exact.x >= 0 && exact.y >= 0 && exact.x <= size.width - 1 && exact.y <= size.height - 1))
                continue;
            const Point2d t = toolSource(q);
            const double e = std::hypot(t.x - exact.x, t.y - exact.y);
            worst = std::max(worst, e);
            sum2 += e * e;
            ++n;
        }
    if (rms)
        *rms = n ? std::sqrt(sum2 / n) : 0;
    return worst;
}

// PanoTools / lensfun ptlens, from their documentation: r_src = (a r^3 + b r^2 + c r + d) r,
// d = 1 - a - b - c, r in units of half the smaller side, about the centre shifted by (d, e).
Point2d ptlensSource(double a, double b, double c, Point2d centre, Size size, Point2d q)
{
    const double norm = std::min(size.width, size.height) / 2.0;
    const Point2d u = (q - centre) * (1.0 / norm);
    const double r = std::hypot(u.x, u.y);
    const double factor = a * r * r * r + b * r * r + c * r + (1 - a - b - c);
    return centre + u * (factor * norm);
}

// lensfun poly3: r_src = r (1 - k1 + k1 r^2).
Point2d poly3Source(double k1, Point2d centre, Size size, Point2d q)
{
    const double norm = std::min(size.width, size.height) / 2.0;
    const Point2d u = (q - centre) * (1.0 / norm);
    const double r2 = u.dot(u);
    return centre + u * ((1 - k1 + k1 * r2) * norm);
}

// ffmpeg lenscorrection: r_src = r_tgt (1 + k1 (r_tgt / r_0)^2 + k2 (r_tgt / r_0)^4), r_0 half the
// diagonal, the centre at pixel position (cx w, cy h), pixel i at i (as ffmpeg 5.1 does it: see
// ffmpegFilterString).
Point2d ffmpegSource(double cx, double cy, double k1, double k2, Size size, Point2d q)
{
    const Point2d centre(cx * size.width, cy * size.height);
    const double r0 = std::hypot(size.width, size.height) / 2.0;
    const Point2d u = q - centre;
    const double s = u.dot(u) / (r0 * r0);
    return centre + u * (1 + k1 * s + k2 * s * s);
}

double attribute(const std::string& text, const std::string& name)
{
    std::smatch m;
    const std::regex re("[ \"]" + name + "=\"([-+0-9.eE]+)\"");
    EXPECT_TRUE(std::regex_search(text, m, re)) << name << " in " << text;
    return m.empty() ? NAN : std::stod(m[1]);
}

double ptoField(const std::string& iLine, char field)
{
    std::smatch m;
    const std::regex re(std::string(" ") + field + "(-?[0-9.eE+-]+)(?= )");
    EXPECT_TRUE(std::regex_search(iLine, m, re)) << field << " in " << iLine;
    return m.empty() ? NAN : std::stod(m[1]);
}

TEST(ToolExports, PTLensFitWithinBoundAndThroughItsOwnFormula)
{
    for (Size size : kSizes)
        for (int i = 0; i < 3; ++i)
        {
            const DivisionModel model = DivisionModel::fromP(kP[i], size);
            const RadialPolynomialExport e = exportPTLens(model, size);
            SCOPED_TRACE(cv::format("%dx%d p = %g: a %g b %g c %g, max %g px, rms %g px", size.width, size.height,
                                    kP[i], e.coefficients[0], e.coefficients[1], e.coefficients[2], e.maxError,
                                    e.rmsError));
            std::printf("  ptlens %dx%d p = %g: max %.3g px, rms %.3g px\n", size.width, size.height, kP[i], e.maxError,
                        e.rmsError);
            EXPECT_LT(e.maxError, kPTLensMax[i]);
            EXPECT_LE(e.rmsError, e.maxError);
            EXPECT_GT(e.samples, size.area() / 2);
            // r = 1 keeps its place, so the tool's framing zooms ld's by the model's own ratio there.
            const double norm = std::min(size.width, size.height) / 2.0;
            const double scale = model.undistortRadius(norm) / norm;
            EXPECT_NEAR(e.scale, scale, 1e-12);
            // The lensfun XML and the PTO line carry the coefficients the formula needs.
            const std::string xml = lensfunXml(e, "CamCo", "Alpha", "Alpha 18mm", 18.0, 1.5);
            const double a = attribute(xml, "a"), b = attribute(xml, "b"), c = attribute(xml, "c");
            EXPECT_NE(xml.find("model=\"ptlens\" focal=\"18\""), std::string::npos) << xml;
            EXPECT_NE(xml.find("<aspect-ratio>"), std::string::npos);
            double rms = 0;
            const double worst = measure(model, size, scale, [&](Point2d q) {
                return ptlensSource(a, b, c, imageCenter(size), size, q);
            }, &rms);
            EXPECT_NEAR(worst, e.maxError, 1e-3 + 0.02 * e.maxError);
            EXPECT_NEAR(rms, e.rmsError, 1e-3 + 0.02 * e.rmsError);

            const std::string pto = ptoProject(e, "photo.jpg", 80.0);
            const size_t at = pto.find("\ni ");
            ASSERT_NE(at, std::string::npos) << pto;
            const std::string iLine = pto.substr(at + 1, pto.find('\n', at + 1) - at - 1);
            EXPECT_NEAR(ptoField(iLine, 'a'), a, 1e-9 + 1e-8 * std::abs(a));
            EXPECT_NEAR(ptoField(iLine, 'b'), b, 1e-9 + 1e-8 * std::abs(b));
            EXPECT_NEAR(ptoField(iLine, 'c'), c, 1e-9 + 1e-8 * std::abs(c));
            EXPECT_EQ(ptoField(iLine, 'd'), 0.0);
            EXPECT_EQ(ptoField(iLine, 'e'), 0.0);
            EXPECT_EQ(ptoField(iLine, 'w'), size.width);
            EXPECT_NE(iLine.find("n\"photo.jpg\""), std::string::npos);
        }
}

TEST(ToolExports, Poly3FitWithinBound)
{
    for (Size size : kSizes)
        for (int i = 0; i < 3; ++i)
        {
            const DivisionModel model = DivisionModel::fromP(kP[i], size);
            const RadialPolynomialExport e = exportPoly3(model, size);
            SCOPED_TRACE(cv::format("%dx%d p = %g: k1 %g, max %g px", size.width, size.height, kP[i],
                                    e.coefficients[0], e.maxError));
            std::printf("  poly3 %dx%d p = %g: max %.3g px, rms %.3g px\n", size.width, size.height, kP[i], e.maxError,
                        e.rmsError);
            EXPECT_LT(e.maxError, kPoly3Max[i]);
            // poly3 is ptlens with a = c = 0: never better.
            EXPECT_GE(e.rmsError, exportPTLens(model, size).rmsError - 1e-9);
            const std::string xml = lensfunXml(e);
            const double k1 = attribute(xml, "k1");
            const double worst = measure(model, size, e.scale, [&](Point2d q) {
                return poly3Source(k1, imageCenter(size), size, q);
            });
            EXPECT_NEAR(worst, e.maxError, 1e-3 + 0.02 * e.maxError);
        }
}

TEST(ToolExports, FFmpegFitWithinBoundAndTheStringParsedBack)
{
    for (Size size : kSizes)
        for (int i = 0; i < 3; ++i)
        {
            const DivisionModel model = DivisionModel::fromP(kP[i], size);
            const RadialPolynomialExport e = exportFFmpegLensCorrection(model, size);
            const std::string filter = ffmpegFilterString(e);
            SCOPED_TRACE(filter + cv::format(", max %g px, rms %g px", e.maxError, e.rmsError));
            std::printf("  ffmpeg %dx%d p = %g: max %.3g px, rms %.3g px\n", size.width, size.height, kP[i], e.maxError,
                        e.rmsError);
            EXPECT_LT(e.maxError, kFFmpegMax[i]);
            EXPECT_EQ(e.scale, 1.0); // ld's default framing
            EXPECT_LE(std::abs(e.coefficients[0]), 1.0);
            EXPECT_LE(std::abs(e.coefficients[1]), 1.0);
            // Parsed here as ffmpeg reads it: name=value pairs after "lenscorrection=".
            double cx = NAN, cy = NAN, k1 = NAN, k2 = NAN;
            ASSERT_EQ(std::sscanf(filter.c_str(), "lenscorrection=cx=%lf:cy=%lf:k1=%lf:k2=%lf", &cx, &cy, &k1, &k2), 4);
            EXPECT_NEAR(cx, (size.width - 1) / (2.0 * size.width), 1e-9); // the image centre
            EXPECT_NEAR(cy, (size.height - 1) / (2.0 * size.height), 1e-9);
            double rms = 0;
            const double worst = measure(model, size, 1.0, [&](Point2d q) {
                return ffmpegSource(cx, cy, k1, k2, size, q);
            }, &rms);
            EXPECT_NEAR(worst, e.maxError, 1e-3 + 0.02 * e.maxError);
            EXPECT_NEAR(rms, e.rmsError, 1e-3 + 0.02 * e.rmsError);
            // and by the library
            const RadialPolynomialExport back = parseFFmpegFilterString(filter, size);
            EXPECT_NEAR(back.coefficients[0], e.coefficients[0], 1e-9);
            EXPECT_NEAR(back.coefficients[1], e.coefficients[1], 1e-9);
            EXPECT_NEAR(back.center.x, e.center.x, 1e-6);
            EXPECT_NEAR(back.center.y, e.center.y, 1e-6);
        }
}

TEST(ToolExports, FFmpegOffCentreModelAndStringForms)
{
    const Size size(800, 600);
    const DivisionModel model(DivisionModel::fromP(0.5, size).k1, Point2d(420.25, 281.5));
    const RadialPolynomialExport e = exportFFmpegLensCorrection(model, size);
    const std::string filter = ffmpegFilterString(e);
    double cx, cy, k1, k2;
    ASSERT_EQ(std::sscanf(filter.c_str(), "lenscorrection=cx=%lf:cy=%lf:k1=%lf:k2=%lf", &cx, &cy, &k1, &k2), 4);
    EXPECT_NEAR(cx, 420.25 / 800, 1e-9);
    EXPECT_NEAR(cy, 281.5 / 600, 1e-9);
    EXPECT_NEAR(measure(model, size, 1.0, [&](Point2d q) { return ffmpegSource(cx, cy, k1, k2, size, q); }),
                e.maxError, 1e-3 + 0.02 * e.maxError);
    EXPECT_LT(e.maxError, 1.0);

    const RadialPolynomialExport positional = parseFFmpegFilterString("lenscorrection=0.25:0.75:-0.2:0.05", size);
    EXPECT_DOUBLE_EQ(positional.center.x, 0.25 * 800);
    EXPECT_DOUBLE_EQ(positional.center.y, 0.75 * 600);
    EXPECT_DOUBLE_EQ(positional.coefficients[0], -0.2);
    EXPECT_DOUBLE_EQ(positional.coefficients[1], 0.05);
    const RadialPolynomialExport named = parseFFmpegFilterString("lenscorrection=k2=0.01:k1=-0.3:i=bilinear", size);
    EXPECT_DOUBLE_EQ(named.center.x, 400); // ffmpeg's default cx = cy = 0.5
    EXPECT_DOUBLE_EQ(named.coefficients[0], -0.3);
    EXPECT_DOUBLE_EQ(named.coefficients[1], 0.01);
    for (const char* bad : { "scale=1:2", "lenscorrection=k3=1", "lenscorrection=cx=x", "lenscorrection=1:2:3:4:5" })
    {
        try
        {
            parseFFmpegFilterString(bad, size);
            ADD_FAILURE() << bad << " was accepted";
        }
        catch (const cv::Exception& ex)
        {
            EXPECT_EQ(ex.code, Error::StsParseError) << bad;
        }
    }
}

TEST(ToolExports, FFmpegCoefficientsStayInTheFiltersRange)
{
    // p = 3 on a wide frame wants k1 below -1: clamped, refitted, and the error says so.
    const Size size(1920, 1080);
    const DivisionModel model = DivisionModel::fromP(3.0, size);
    const RadialPolynomialExport e = exportFFmpegLensCorrection(model, size);
    EXPECT_LE(std::abs(e.coefficients[0]), 1.0);
    EXPECT_LE(std::abs(e.coefficients[1]), 1.0);
    EXPECT_TRUE(std::isfinite(e.maxError));
}

TEST(ToolExports, STMapFollowsNukesConventionAndItsFiles)
{
    const Size size(640, 480);
    for (double p : kP)
        for (double alpha : { -1.0, 0.0 })
        {
            const DivisionModel model = DivisionModel::fromP(p, size);
            Mat st;
            makeSTMap(model, size, st, alpha);
            ASSERT_EQ(st.type(), CV_32FC2);
            ASSERT_EQ(st.size(), size);
            // Nuke: source x = s W - 0.5, source y = (1 - t) H - 0.5 (t runs bottom to top).
            const Matx33d H = getUndistortedFraming(model, size, alpha);
            const Matx33d Hinv = H.inv();
            double worst = 0;
            for (int y = 0; y < size.height; y += 3)
                for (int x = 0; x < size.width; x += 3)
                {
                    const Vec3d c = Hinv * Vec3d(x, y, 1);
                    const Point2d exact = model.distortPoint(Point2d(c[0] / c[2], c[1] / c[2]));
                    if (!(exact.x >= 0 && exact.y >= 0 && exact.x <= size.width - 1 && exact.y <= size.height - 1))
                        continue;
                    const Vec2f v = st.at<Vec2f>(y, x);
                    worst = std::max(worst, std::hypot(v[0] * size.width - 0.5 - exact.x,
                                                       (1 - v[1]) * size.height - 0.5 - exact.y));
                }
            EXPECT_LT(worst, 0.01) << "p = " << p << " alpha = " << alpha;
        }

    const DivisionModel model = DivisionModel::fromP(1.0, size);
    Mat st;
    makeSTMap(model, size, st, 0.0);
    const std::string dir = cv::tempfile("");
    for (const char* ext : { "png", "tif", "exr" })
    {
        const std::string path = dir + "stmap." + ext;
        if (!haveImageWriter(path))
        {   // an OpenCV built without that codec (the contrib build of scripts/ has PNG and JPEG)
            std::cout << "  this OpenCV writes no ." << ext << ": not checked" << std::endl;
            continue;
        }
        const double quant = writeSTMap(path, st, size);
        const Mat back = imread(path, IMREAD_UNCHANGED);
        ASSERT_FALSE(back.empty()) << path;
        ASSERT_EQ(back.channels(), 3);
        ASSERT_EQ(back.size(), size);
        Mat f;
        back.convertTo(f, CV_32F, std::string(ext) == "png" ? 1.0 / 65535 : 1.0);
        double worst = 0;
        for (int y = 0; y < size.height; ++y)
            for (int x = 0; x < size.width; ++x)
            {
                const Vec3f bgr = f.at<Vec3f>(y, x);
                const Vec2f v = st.at<Vec2f>(y, x);
                EXPECT_EQ(bgr[0], 0.f);
                worst = std::max(worst, (double)std::hypot((bgr[2] - v[0]) * size.width, (bgr[1] - v[1]) * size.height));
            }
        if (std::string(ext) == "png")
        {
            EXPECT_LT(quant, 0.5 * std::hypot(size.width, size.height) / 65535 + 1e-9);
            EXPECT_LE(worst, quant + 1e-4);
        }
        else
        {
            EXPECT_EQ(quant, 0.0);
            EXPECT_LT(worst, 1e-6);
        }
        std::remove(path.c_str());
    }
    EXPECT_THROW(writeSTMap(dir + "stmap.jpg", st, size), cv::Exception);
}

// OpenCV with the new camera matrix of ld's alpha framing gives ld's framed correction.
TEST(ToolExports, OpenCVNewCameraMatrixReproducesAlphaFraming)
{
    const Size size(640, 480);
    const DivisionModel model = DivisionModel::fromP(0.6, size);
    Mat img(size, CV_8UC1);
    for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
            img.at<uchar>(y, x) = (uchar)(128 + 60 * std::sin(x * 0.05) * std::cos(y * 0.04));
    for (int kind = 0; kind < 2; ++kind)
    {
        const OpenCVCameraExport e = kind == 0 ? exportRationalModel(model, size) : exportFisheyeModel(model, size);
        for (double alpha : { 0.0, 1.0 })
        {
            Mat ours, theirs;
            undistortDivision(img, ours, model, alpha);
            const Matx33d Knew = opencvNewCameraMatrix(e, model, alpha);
            if (kind == 0)
                cv::undistort(img, theirs, e.cameraMatrix, e.distCoeffs, Knew);
            else
                cv::fisheye::undistortImage(img, theirs, e.cameraMatrix, e.distCoeffs, Knew);
            Mat diff;
            absdiff(ours, theirs, diff);
            const Mat both = (ours > 0) & (theirs > 0);
            EXPECT_LT(mean(diff, both)[0], 1.0) << "kind " << kind << " alpha " << alpha;
            EXPECT_GT(countNonZero(both), size.area() / 2);
        }
        EXPECT_EQ(opencvNewCameraMatrix(e, model, -1.0), e.cameraMatrix);

        FileStorage out(".yml", FileStorage::WRITE | FileStorage::MEMORY);
        writeOpenCVExportWithFraming(out, "camera", e, model);
        const std::string text = out.releaseAndGetString();
        FileStorage in(text, FileStorage::READ | FileStorage::MEMORY);
        OpenCVCameraExport back;
        read(in["camera"], back);
        EXPECT_EQ(back.model, e.model);
        EXPECT_EQ(back.imageSize, e.imageSize);
        EXPECT_LT(cv::norm(Mat(back.cameraMatrix), Mat(e.cameraMatrix)), 1e-9);
        EXPECT_LT(cv::norm(back.distCoeffs, e.distCoeffs), 1e-12);
        EXPECT_DOUBLE_EQ(back.maxError, e.maxError);
        EXPECT_EQ(back.undistortPointsIterations, e.undistortPointsIterations);
        Mat K0, K1;
        in["camera"]["new_camera_matrix_alpha_0"] >> K0;
        in["camera"]["new_camera_matrix_alpha_1"] >> K1;
        EXPECT_LT(cv::norm(K0, Mat(opencvNewCameraMatrix(e, model, 0.0))), 1e-9);
        EXPECT_LT(cv::norm(K1, Mat(opencvNewCameraMatrix(e, model, 1.0))), 1e-9);
    }
}

TEST(ToolExports, BadInput)
{
    const Size size(640, 480);
    EXPECT_THROW(exportPTLens(DivisionModel::fromP(0.5, size), Size()), cv::Exception);
    EXPECT_THROW(exportPTLens(DivisionModel(1.0, imageCenter(size)), size), cv::Exception);
    const RadialPolynomialExport pt = exportPTLens(DivisionModel::fromP(0.5, size), size);
    EXPECT_THROW(ffmpegFilterString(pt), cv::Exception);
    EXPECT_THROW(lensfunXml(exportFFmpegLensCorrection(DivisionModel::fromP(0.5, size), size)), cv::Exception);
    EXPECT_THROW(ptoProject(exportPoly3(DivisionModel::fromP(0.5, size), size), "x.jpg"), cv::Exception);
}

} // namespace
} // namespace opencv_test
