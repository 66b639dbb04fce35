// Export of a division model to OpenCV's rational and fisheye camera models: OpenCV's own
// functions, fed the exported K and D, must reproduce ld's correction, and the errors the export
// reports must be the ones a user would measure.
#include "test_precomp.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace opencv_test {
namespace {

const Size kSizes[] = { Size(640, 480), Size(1280, 720) };
const std::vector<double> kBarrelP = { 0.1, 0.3, 0.6, 1.0 };
// The brief's accuracy target, in pixels.
const double kTolerance = 0.25;

int errorCode(const std::function<void()>& f)
{
    try
    {
        f();
    }
    catch (const cv::Exception& e)
    {
        return e.code;
    }
    return 0;
}

bool insideImage(Point2d q, Size size)
{
    return q.x >= 0.0 && q.x <= size.width - 1.0 && q.y >= 0.0 && q.y <= size.height - 1.0;
}

void opencvMaps(const OpenCVCameraExport& e, Mat& mapX, Mat& mapY)
{
    if (e.model == OPENCV_MODEL_FISHEYE)
        fisheye::initUndistortRectifyMap(e.cameraMatrix, e.distCoeffs, Matx33d::eye(), e.cameraMatrix, e.imageSize,
                                         CV_32FC1, mapX, mapY);
    else
        initUndistortRectifyMap(e.cameraMatrix, e.distCoeffs, noArray(), e.cameraMatrix, e.imageSize, CV_32FC1, mapX,
                                mapY);
}

struct MapComparison
{
    double maxError = 0.0, rmsError = 0.0;
    long compared = 0;
    // Output pixels whose exact source is more than a pixel outside the image (or does not
    // exist) but which OpenCV's map sends inside it: a fold of the exported model.
    long foldedIn = 0;
};

// ld's default framing: output pixel x shows the distorted pixel model.distortPoint(x).
MapComparison compareWithExact(const OpenCVCameraExport& e, const DivisionModel& model)
{
    Mat mapX, mapY;
    opencvMaps(e, mapX, mapY);
    const Size size = e.imageSize;
    const Rect2d grownImage(-1.0, -1.0, size.width + 1.0, size.height + 1.0);
    MapComparison c;
    double sum = 0.0;
    for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
        {
            const Point2d exact = model.distortPoint(Point2d(x, y));
            const Point2d mapped(mapX.at<float>(y, x), mapY.at<float>(y, x));
            if (insideImage(exact, size))
            {
                const double d = std::hypot(mapped.x - exact.x, mapped.y - exact.y);
                c.maxError = std::max(c.maxError, d);
                sum += d * d;
                ++c.compared;
            }
            else if (!(grownImage.contains(exact)) && insideImage(mapped, size))
                ++c.foldedIn;
        }
    c.rmsError = c.compared ? std::sqrt(sum / c.compared) : 0.0;
    return c;
}

std::vector<Point2d> everyPixel(Size size)
{
    std::vector<Point2d> pts;
    pts.reserve(size.area());
    for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
            pts.emplace_back(x, y);
    return pts;
}

double maxDistance(const std::vector<Point2d>& a, const std::vector<Point2d>& b)
{
    EXPECT_EQ(a.size(), b.size());
    double worst = 0.0;
    for (size_t i = 0; i < a.size() && i < b.size(); ++i)
        worst = std::max(worst, std::hypot(a[i].x - b[i].x, a[i].y - b[i].y));
    return worst;
}

// The rational radial map as calib3d evaluates it (p1 = p2 = 0): normalised corrected radius to
// normalised distorted radius.
double rationalForward(const Mat& D, double rho)
{
    const double* k = D.ptr<double>();
    const double s = rho * rho;
    return rho * (1 + s * (k[0] + s * (k[1] + s * k[4]))) / (1 + s * (k[5] + s * (k[6] + s * k[7])));
}

void expectPinholeK(const OpenCVCameraExport& e, const DivisionModel& model)
{
    const Matx33d& K = e.cameraMatrix;
    EXPECT_GT(K(0, 0), 0.0);
    EXPECT_EQ(K(0, 0), K(1, 1));
    EXPECT_EQ(K(0, 1), 0.0);
    EXPECT_EQ(K(0, 2), model.center.x);
    EXPECT_EQ(K(1, 2), model.center.y);
    EXPECT_EQ(K(2, 0), 0.0);
    EXPECT_EQ(K(2, 1), 0.0);
    EXPECT_EQ(K(2, 2), 1.0);
}

// The numbers the export reports are measurements: recomputing them here must give the same.
void expectReportedIsMeasured(const OpenCVCameraExport& e, const MapComparison& c)
{
    EXPECT_GT(c.compared, 0);
    EXPECT_NEAR(e.maxError, c.maxError, 1e-9 + 1e-9 * c.maxError);
    EXPECT_NEAR(e.rmsError, c.rmsError, 1e-9 + 1e-9 * c.rmsError);
}

// The largest distance, over every pixel, between cv::undistortPoints through the export, run for
// its undistortPointsIterations (or, with @p opencvDefault, OpenCV's default criteria), and ld's
// exact inverse.
double rationalPointError(const OpenCVCameraExport& e, const DivisionModel& model, Size size,
                          bool opencvDefault = false)
{
    const std::vector<Point2d> pts = everyPixel(size);
    std::vector<Point2d> expected, got;
    undistortPointsDivision(pts, expected, model);
    if (opencvDefault)
        undistortPoints(pts, got, e.cameraMatrix, e.distCoeffs, noArray(), e.cameraMatrix);
    else
        undistortPoints(pts, got, e.cameraMatrix, e.distCoeffs, noArray(), e.cameraMatrix,
                        TermCriteria(TermCriteria::COUNT, e.undistortPointsIterations, 0));
    return maxDistance(got, expected);
}

// Runs @p check on the model of every p of @p ps about the centre of every size of kSizes, with its
// export by @p exportModel, inside a trace that names the size and p.
void forEachExport(const std::vector<double>& ps, OpenCVCameraExport (*exportModel)(const DivisionModel&, Size),
                   const std::function<void(Size, double, const DivisionModel&, const OpenCVCameraExport&)>& check)
{
    for (Size size : kSizes)
        for (double p : ps)
        {
            SCOPED_TRACE(cv::format("%dx%d, p = %g", size.width, size.height, p));
            const DivisionModel model = DivisionModel::fromP(p, size);
            check(size, p, model, exportModel(model, size));
        }
}

TEST(OpenCVExport, RationalMapsReproduceTheDivisionModel)
{
    forEachExport(kBarrelP, exportRationalModel,
                  [&](Size size, double, const DivisionModel& model, const OpenCVCameraExport& e) {
        EXPECT_EQ(e.model, OPENCV_MODEL_RATIONAL);
        EXPECT_EQ(e.imageSize, size);
        expectPinholeK(e, model);
        ASSERT_EQ(e.distCoeffs.type(), CV_64FC1);
        ASSERT_EQ(e.distCoeffs.rows, 1);
        ASSERT_EQ(e.distCoeffs.cols, 8);
        EXPECT_EQ(e.distCoeffs.at<double>(2), 0.0); // p1
        EXPECT_EQ(e.distCoeffs.at<double>(3), 0.0); // p2
        // The fitted range covers every image pixel's corrected position.
        EXPECT_GE(e.fitRadius, model.undistortRadius(maxRadius(size, model.center)));

        const MapComparison c = compareWithExact(e, model);
        // Barrel: every output pixel has its source in the image.
        EXPECT_EQ(c.compared, static_cast<long>(size.area()));
        EXPECT_LE(c.maxError, kTolerance);
        expectReportedIsMeasured(e, c);

        // No fold: the exported radial map increases over the whole fitted range.
        const double f = e.cameraMatrix(0, 0), rhoFit = e.fitRadius / f;
        double previous = 0.0;
        for (int i = 1; i <= 20000; ++i)
        {
            const double v = rationalForward(e.distCoeffs, rhoFit * i / 20000);
            ASSERT_GT(v, previous) << "fold at rho = " << rhoFit * i / 20000;
            previous = v;
        }
    });
}

TEST(OpenCVExport, RationalUndistortPointsReproducesTheDivisionModel)
{
    forEachExport(kBarrelP, exportRationalModel,
                  [&](Size size, double, const DivisionModel& model, const OpenCVCameraExport& e) {
        ASSERT_GT(e.undistortPointsIterations, 0);
        const double err = rationalPointError(e, model, size);
        EXPECT_LE(err, kTolerance);
        // What undistortPointsIterations promises: within 0.01 px of the exact inverse, which is
        // itself within maxPointError of ld (measured there on radii 0.25 px apart, hence the
        // small slack).
        EXPECT_LE(err, e.maxPointError + 0.01 + 1e-3);
    });
}

// cv::undistortPoints without a TermCriteria stops after 5 fixed-point iterations; the header
// tells users when that is enough. If OpenCV's default changes, this test says the note is stale.
TEST(OpenCVExport, DefaultUndistortPointsIterationsSufficeOnlyForMildDistortion)
{
    const Size size(640, 480);
    {
        const DivisionModel model = DivisionModel::fromP(0.1, size);
        const OpenCVCameraExport e = exportRationalModel(model, size);
        EXPECT_LE(e.undistortPointsIterations, 5);
        EXPECT_LE(rationalPointError(e, model, size, true), kTolerance);
    }
    {
        const DivisionModel model = DivisionModel::fromP(1.0, size);
        const OpenCVCameraExport e = exportRationalModel(model, size);
        EXPECT_GT(e.undistortPointsIterations, 5);
        // The fit is within 0.003 px (previous tests); this is the unconverged iteration alone.
        EXPECT_GT(rationalPointError(e, model, size, true), 1.0);
    }
}

// A smooth test pattern, so that interpolation differences stay well below the tolerance.
Mat smoothPattern(Size size)
{
    Mat img(size, CV_32FC1);
    for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
            img.at<float>(y, x) = static_cast<float>(128.0 + 60.0 * std::sin(x / 23.0) * std::cos(y / 17.0) + 0.05 * x);
    return img;
}

TEST(OpenCVExport, UndistortReproducesLdsDefaultFraming)
{
    const Size size(640, 480);
    const Mat img = smoothPattern(size);
    for (double p : { 0.3, 1.0 })
    {
        SCOPED_TRACE(cv::format("p = %g", p));
        const DivisionModel model = DivisionModel::fromP(p, size);
        Mat viaLd;
        undistortDivision(img, viaLd, model);
        for (bool fisheyeModel : { false, true })
        {
            SCOPED_TRACE(fisheyeModel ? "fisheye" : "rational");
            const OpenCVCameraExport e = fisheyeModel ? exportFisheyeModel(model, size) : exportRationalModel(model, size);
            Mat viaOpenCV;
            if (fisheyeModel)
                fisheye::undistortImage(img, viaOpenCV, e.cameraMatrix, e.distCoeffs, e.cameraMatrix);
            else
                undistort(img, viaOpenCV, e.cameraMatrix, e.distCoeffs); // newCameraMatrix defaults to K
            ASSERT_EQ(viaOpenCV.size(), viaLd.size());
            // Pixels whose source is within a pixel of the border see the two border treatments;
            // compare the others. The pattern's gradient is at most ~3.5 per px, and OpenCV's
            // fixed-point maps place sources to 1/32 px, hence the tolerance.
            double worst = 0.0;
            for (int y = 0; y < size.height; ++y)
                for (int x = 0; x < size.width; ++x)
                {
                    const Point2d src = model.distortPoint(Point2d(x, y));
                    if (src.x < 1 || src.y < 1 || src.x > size.width - 2 || src.y > size.height - 2)
                        continue;
                    worst = std::max(worst, std::abs(static_cast<double>(viaOpenCV.at<float>(y, x) - viaLd.at<float>(y, x))));
                }
            EXPECT_LE(worst, 0.5);
            // The comparison can fail: the identity camera model is far from ld's image.
            Mat identity;
            undistort(img, identity, e.cameraMatrix, Mat::zeros(1, 8, CV_64F));
            EXPECT_GT(cv::norm(identity, viaLd, NORM_INF), 10.0);
        }
    }
}

// The fisheye export reaches the maps' float rounding (3e-5 px at 640x480, 7e-5 px at 1280x720,
// up to ~1e-4 px at p = 1) over this range of p; 0.01 px is asserted to leave margin for other
// OpenCV builds. cv::fisheye::undistortPoints converges with its default criteria.
TEST(OpenCVExport, FisheyeReproducesTheDivisionModel)
{
    const double kFisheyeTolerance = 0.01;
    forEachExport(kBarrelP, exportFisheyeModel,
                  [&](Size size, double, const DivisionModel& model, const OpenCVCameraExport& e) {
        EXPECT_EQ(e.model, OPENCV_MODEL_FISHEYE);
        expectPinholeK(e, model);
        ASSERT_EQ(e.distCoeffs.type(), CV_64FC1);
        ASSERT_EQ(e.distCoeffs.rows, 1);
        ASSERT_EQ(e.distCoeffs.cols, 4);
        // cv::fisheye::undistortPoints clips theta_d at pi/2: the corners must stay below.
        EXPECT_LT(maxRadius(size, model.center) / e.cameraMatrix(0, 0), CV_PI / 2);

        const MapComparison c = compareWithExact(e, model);
        EXPECT_EQ(c.compared, static_cast<long>(size.area()));
        EXPECT_LE(c.maxError, kFisheyeTolerance);
        expectReportedIsMeasured(e, c);

        ASSERT_GT(e.undistortPointsIterations, 0);
        EXPECT_LE(e.undistortPointsIterations, 10);
        const std::vector<Point2d> pts = everyPixel(size);
        std::vector<Point2d> expected, got;
        undistortPointsDivision(pts, expected, model);
        fisheye::undistortPoints(pts, got, e.cameraMatrix, e.distCoeffs, noArray(), e.cameraMatrix);
        EXPECT_LE(maxDistance(got, expected), kFisheyeTolerance);
    });
}

// Pincushion models: the fitted range stops at the image's corrected corner, and past it no output
// pixel may be sent back into the image. p = -0.3 is past the point (-0.25) where OpenCV's
// fixed-point undistortPoints diverges at the corners, which the export reports as -1.
TEST(OpenCVExport, RationalPincushionNeitherFoldsNorHidesItsError)
{
    forEachExport({ -0.1, -0.2, -0.3 }, exportRationalModel,
                  [&](Size size, double p, const DivisionModel& model, const OpenCVCameraExport& e) {
        const MapComparison c = compareWithExact(e, model);
        EXPECT_LT(c.compared, static_cast<long>(size.area())); // the frame corners have no source
        EXPECT_EQ(c.foldedIn, 0);
        EXPECT_LE(c.maxError, kTolerance);
        expectReportedIsMeasured(e, c);
        if (p > -0.25)
        {
            ASSERT_GT(e.undistortPointsIterations, 0);
            EXPECT_LE(rationalPointError(e, model, size), kTolerance);
        }
        else
            EXPECT_EQ(e.undistortPointsIterations, -1);
    });
}

// Where the fisheye model fits badly (pincushion), the export says so rather than hiding it.
TEST(OpenCVExport, FisheyeReportsAPoorFitHonestly)
{
    const Size size(640, 480);
    const DivisionModel model = DivisionModel::fromP(-0.3, size);
    const OpenCVCameraExport e = exportFisheyeModel(model, size);
    const MapComparison c = compareWithExact(e, model);
    expectReportedIsMeasured(e, c);
    EXPECT_GT(e.maxError, 0.1);
    EXPECT_EQ(c.foldedIn, 0);
}

// Models past the paper's: a centre away from the image centre and a k2 term.
TEST(OpenCVExport, OffCentreTwoParameterModel)
{
    const Size size(640, 480);
    const DivisionModel model(-1.5e-6, Point2d(300.0, 260.0), -2e-12);
    ASSERT_TRUE(model.isOneToOne(maxRadius(size, model.center)));
    for (bool fisheyeModel : { false, true })
    {
        SCOPED_TRACE(fisheyeModel ? "fisheye" : "rational");
        const OpenCVCameraExport e = fisheyeModel ? exportFisheyeModel(model, size) : exportRationalModel(model, size);
        expectPinholeK(e, model);
        const MapComparison c = compareWithExact(e, model);
        EXPECT_LE(c.maxError, kTolerance);
        expectReportedIsMeasured(e, c);
    }
}

void expectSameExport(const OpenCVCameraExport& a, const OpenCVCameraExport& b)
{
    EXPECT_EQ(a.model, b.model);
    EXPECT_EQ(a.imageSize, b.imageSize);
    for (int i = 0; i < 9; ++i)
        EXPECT_EQ(a.cameraMatrix.val[i], b.cameraMatrix.val[i]) << "K[" << i << "]";
    ASSERT_EQ(a.distCoeffs.size(), b.distCoeffs.size());
    ASSERT_EQ(a.distCoeffs.type(), b.distCoeffs.type());
    EXPECT_EQ(cv::norm(a.distCoeffs, b.distCoeffs, NORM_INF), 0.0);
    EXPECT_EQ(a.fitRadius, b.fitRadius);
    EXPECT_EQ(a.maxError, b.maxError);
    EXPECT_EQ(a.rmsError, b.rmsError);
    EXPECT_EQ(a.maxPointError, b.maxPointError);
    EXPECT_EQ(a.undistortPointsIterations, b.undistortPointsIterations);
}

TEST(OpenCVExport, FileStorageRoundTrip)
{
    const Size size(640, 480);
    const DivisionModel model = DivisionModel::fromP(0.6, size);
    const OpenCVCameraExport exports[] = { exportRationalModel(model, size), exportFisheyeModel(model, size) };
    for (const char* ext : { ".yml", ".xml", ".json" })
        for (const OpenCVCameraExport& e : exports)
        {
            SCOPED_TRACE(std::string(ext) + (e.model == OPENCV_MODEL_FISHEYE ? " fisheye" : " rational"));
            FileStorage out(ext, FileStorage::WRITE | FileStorage::MEMORY);
            out << "camera" << e;
            const std::string text = out.releaseAndGetString();
            for (const char* key : { "distortion_model", "camera_matrix", "distortion_coefficients", "image_width",
                                     "image_height", "max_error_px", "rms_error_px" })
                EXPECT_NE(text.find(key), std::string::npos) << key;
            EXPECT_NE(text.find(e.model == OPENCV_MODEL_FISHEYE ? "fisheye" : "rational_polynomial"), std::string::npos);

            FileStorage in(text, FileStorage::READ | FileStorage::MEMORY);
            OpenCVCameraExport back;
            in["camera"] >> back;
            expectSameExport(e, back);

            // What a user does with it: plain OpenCV, no ld, reads the calibration keys.
            Mat K, D;
            in["camera"]["camera_matrix"] >> K;
            in["camera"]["distortion_coefficients"] >> D;
            EXPECT_EQ(cv::norm(K, Mat(e.cameraMatrix), NORM_INF), 0.0);
            EXPECT_EQ(cv::norm(D, e.distCoeffs, NORM_INF), 0.0);
        }
}

TEST(OpenCVExport, FileStorageReadsMinimalAndRejectsMalformed)
{
    const std::string header = "%YAML:1.0\n";
    auto parse = [&](const std::string& body) {
        FileStorage in(header + body, FileStorage::READ | FileStorage::MEMORY);
        OpenCVCameraExport e;
        in["camera"] >> e;
        return e;
    };
    const std::string K = "  camera_matrix: !!opencv-matrix\n    rows: 3\n    cols: 3\n    dt: d\n"
                          "    data: [ 500., 0., 319.5, 0., 500., 239.5, 0., 0., 1. ]\n";
    const std::string D4 = "  distortion_coefficients: !!opencv-matrix\n    rows: 1\n    cols: 4\n    dt: d\n"
                           "    data: [ 0.1, 0.01, 0., 0. ]\n";
    const std::string sizeKeys = "  image_width: 640\n  image_height: 480\n";

    // A hand-written calibration has no measurements: they read as unknown.
    const OpenCVCameraExport minimal = parse("camera:\n  distortion_model: fisheye\n" + sizeKeys + K + D4);
    EXPECT_EQ(minimal.model, OPENCV_MODEL_FISHEYE);
    EXPECT_EQ(minimal.imageSize, Size(640, 480));
    EXPECT_EQ(minimal.cameraMatrix(0, 2), 319.5);
    EXPECT_EQ(minimal.distCoeffs.cols, 4);
    EXPECT_TRUE(std::isnan(minimal.maxError));
    EXPECT_TRUE(std::isnan(minimal.rmsError));
    EXPECT_EQ(minimal.undistortPointsIterations, -1);

    // An absent node gives the default.
    {
        FileStorage in(header + "other: 1\n", FileStorage::READ | FileStorage::MEMORY);
        OpenCVCameraExport e;
        e.maxError = 42.0;
        in["camera"] >> e;
        EXPECT_EQ(e.maxError, 0.0);
    }

    EXPECT_EQ(errorCode([&] { parse("camera:\n  distortion_model: brown\n" + sizeKeys + K + D4); }),
              Error::StsParseError);
    // A rational model needs 8 coefficients.
    EXPECT_EQ(errorCode([&] { parse("camera:\n  distortion_model: rational_polynomial\n" + sizeKeys + K + D4); }),
              Error::StsParseError);
    EXPECT_EQ(errorCode([&] { parse("camera:\n  distortion_model: fisheye\n" + sizeKeys + D4); }),
              Error::StsParseError);
    EXPECT_EQ(errorCode([&] { parse("camera:\n  distortion_model: fisheye\n" + K + D4); }), Error::StsParseError);
    EXPECT_EQ(errorCode([&] { parse("camera: 3\n"); }), Error::StsParseError);
}

TEST(OpenCVExport, RejectsBadInput)
{
    const Size size(640, 480);
    const Point2d c = imageCenter(size);
    const double rMax = maxRadius(size, c);
    auto k1OfP = [&](double p) { return -p / ((1 + p) * rMax * rMax); };
    const std::function<OpenCVCameraExport(const DivisionModel&, Size)> exporters[] = { exportRationalModel,
                                                                                        exportFisheyeModel };
    for (const auto& exporter : exporters)
    {
        // p <= -0.5 (Equation 8): not one-to-one on the image. fromP refuses to build it, so build
        // it from k1.
        EXPECT_EQ(errorCode([&] { exporter(DivisionModel(k1OfP(-0.6), c), size); }), Error::StsOutOfRange);
        EXPECT_EQ(errorCode([&] { exporter(DivisionModel(k1OfP(-0.5), c), size); }), Error::StsOutOfRange);
        EXPECT_EQ(errorCode([&] { exporter(DivisionModel(std::nan(""), c), size); }), Error::StsOutOfRange);
        EXPECT_EQ(errorCode([&] { exporter(DivisionModel(0.0, Point2d(std::numeric_limits<double>::infinity(), 0)), size); }),
                  Error::StsOutOfRange);
        EXPECT_EQ(errorCode([&] { exporter(DivisionModel::fromP(0.3, size), Size()); }), Error::StsBadSize);
        EXPECT_EQ(errorCode([&] { exporter(DivisionModel::fromP(0.3, size), Size(0, 480)); }), Error::StsBadSize);
        EXPECT_EQ(errorCode([&] { exporter(DivisionModel::fromP(0.3, size), Size(640, -1)); }), Error::StsBadSize);
        // Just inside the limit works.
        EXPECT_EQ(errorCode([&] { exporter(DivisionModel(k1OfP(-0.45), c), size); }), 0);
    }
    EXPECT_EQ(errorCode([&] { DivisionModel::fromP(-0.6, size); }), Error::StsOutOfRange);
}

// The identity model exports as the identity.
TEST(OpenCVExport, IdentityModelExportsAsNoDistortion)
{
    const Size size(320, 240);
    const DivisionModel model(0.0, imageCenter(size));
    const OpenCVCameraExport r = exportRationalModel(model, size);
    const OpenCVCameraExport f = exportFisheyeModel(model, size);
    EXPECT_LE(cv::norm(r.distCoeffs, NORM_INF), 1e-9);
    EXPECT_LE(r.maxError, 1e-4);
    EXPECT_LE(f.maxError, 1e-4);
    EXPECT_LE(r.undistortPointsIterations, 1);
}

} // namespace
} // namespace opencv_test
