// A realgt truth made from chessboard photos (calibrate_set.hpp, ld_make_realgt): against a camera
// rendered with a known model, always; against the shared sets' own truths, with LD_TEST_DATA.
#include <gtest/gtest.h>

#include "calibrate_set.hpp"
#include "realgt_eval.hpp"
#include "realgt_test_data.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace {

using namespace cv;
using namespace ld_realgt;

/** A camera of known pinhole model (k1, k2 only: pinhole3, principal point off the image centre)
and 8 photos of a flat 9x6 chessboard through it, in poses that tilt the board by up to 30 degrees
and move it about the frame. Each photo: the board's undistorted picture (the board
texture through the pose's homography, drawn on a canvas wide enough for what the distortion
brings into the frame), then distorted by remapping every pixel from its undistorted position
(cv::undistortPoints of the pixel grid), lightly blurred, with noise. */
struct RenderedCamera
{
    TruthSet truth;
    std::vector<Mat> photos;
};

RenderedCamera renderCamera()
{
    RenderedCamera cam;
    TruthSet& t = cam.truth;
    t.name = "rendered";
    t.imageSize = Size(640, 480);
    t.K = Matx33d(520, 0, 331.5, 0, 520, 233.0, 0, 0, 1);
    t.dist = { -0.28, 0.09, 0, 0, 0 };
    t.variant = "pinhole3";
    // The board: 10 x 7 squares of 48 texture pixels, one square of white margin around them.
    const int sq = 48, cols = 9, rows = 6;
    Mat board((rows + 3) * sq, (cols + 3) * sq, CV_8U, Scalar(230));
    for (int r = 0; r < rows + 1; ++r)
        for (int c = 0; c < cols + 1; ++c)
            if ((r + c) % 2 == 0)
                board(Rect((c + 1) * sq, (r + 1) * sq, sq, sq)).setTo(25);
    // Texture pixel (u, v) is board point ((u + 0.5) / sq - 2, (v + 0.5) / sq - 2): inner corner (0, 0)
    // at the texture's (2 sq - 0.5, 2 sq - 0.5).
    const Matx33d textureToBoard(1.0 / sq, 0, 0.5 / sq - 2, 0, 1.0 / sq, 0.5 / sq - 2, 0, 0, 1);
    // The distorted pixel grid's undistorted positions, once for all photos, on a canvas offset by
    // `margin` pixels.
    const int margin = 200;
    std::vector<Point2f> grid;
    for (int y = 0; y < t.imageSize.height; ++y)
        for (int x = 0; x < t.imageSize.width; ++x)
            grid.emplace_back((float)x, (float)y);
    std::vector<Point2f> ideal;
    undistortPoints(grid, ideal, Mat(t.K), Mat(t.dist), noArray(), Mat(t.K),
                    TermCriteria(TermCriteria::COUNT + TermCriteria::EPS, 200, 1e-12));
    Mat mapX(t.imageSize, CV_32F), mapY(t.imageSize, CV_32F);
    for (int y = 0, i = 0; y < t.imageSize.height; ++y)
        for (int x = 0; x < t.imageSize.width; ++x, ++i)
        {
            mapX.at<float>(y, x) = ideal[i].x + margin;
            mapY.at<float>(y, x) = ideal[i].y + margin;
        }
    const Size canvas(t.imageSize.width + 2 * margin, t.imageSize.height + 2 * margin);
    const Matx33d shift(1, 0, margin, 0, 1, margin, 0, 0, 1);
    // Poses: rotation (degrees about x, y, z) and the board's centre in camera coordinates.
    const double poses[8][6] = { { 0, 0, 0, 0, 0, 13 },       { 25, 0, 5, -2, -1.5, 15 },  { -25, 10, -5, 2, 1.5, 15 },
                                 { 0, 30, 10, -2.5, 1, 14 },  { 10, -30, 0, 2.5, -1, 14 }, { 20, 20, 15, -1.5, 1.5, 13 },
                                 { -20, -20, -10, 1.5, -1.5, 13 }, { 5, 15, 30, 0, 0, 13 } };
    RNG rng(7);
    for (const auto& pose : poses)
    {
        Matx33d R = Matx33d::eye();
        for (int axis = 0; axis < 3; ++axis)
        {
            Vec3d w(0, 0, 0);
            w[axis] = pose[axis] * CV_PI / 180;
            Matx33d Ra;
            Rodrigues(w, Ra);
            R = R * Ra;
        }
        // board point (X, Y, 0), centred on the inner corners' middle, to camera: R (X - c) + T
        const Vec3d centre((cols - 1) / 2.0, (rows - 1) / 2.0, 0), T(pose[3], pose[4], pose[5]);
        const Vec3d offset = T - R * centre;
        const Matx33d boardToCamera(R(0, 0), R(0, 1), offset[0], R(1, 0), R(1, 1), offset[1], R(2, 0), R(2, 1), offset[2]);
        const Matx33d H = shift * t.K * boardToCamera * textureToBoard;
        Mat idealPhoto, photo;
        warpPerspective(board, idealPhoto, Mat(H), canvas, INTER_LINEAR, BORDER_CONSTANT, Scalar(120));
        remap(idealPhoto, photo, mapX, mapY, INTER_LINEAR, BORDER_CONSTANT, Scalar(120));
        GaussianBlur(photo, photo, Size(0, 0), 0.7);
        Mat noise(photo.size(), CV_16S);
        rng.fill(noise, RNG::NORMAL, 0, 2);
        photo.convertTo(photo, CV_16S);
        photo += noise;
        photo.convertTo(photo, CV_8U);
        cam.photos.push_back(photo);
    }
    return cam;
}

// The calibration of a rendered camera from its photos is the camera: every board found, the
// variant its views support is the one it was rendered with, and the truth made from them differs
// from the known one by hundredths of a pixel over the frame (figure 1 between two truths).
TEST(RealgtCalibration, ARenderedCameraIsRecoveredFromItsPhotos)
{
    const RenderedCamera cam = renderCamera();
    TruthSet views = cam.truth;
    for (size_t i = 0; i < cam.photos.size(); ++i)
    {
        Photo p;
        p.file = format("view%zu.png", i);
        p.cols = 9;
        ASSERT_TRUE(findChessboard(cam.photos[i], Size(9, 6), p.corners)) << p.file;
        views.photos.push_back(p);
    }
    std::vector<HeldOutError> e;
    EXPECT_EQ(cameraModelName(chooseCameraModel(views, Size(9, 6), &e)), "pinhole3");
    ASSERT_EQ(e.size(), 4u);
    const TruthSet made = calibrate(views, Size(9, 6), CameraModel::Pinhole3);
    EXPECT_LT(made.rms, 0.2);
    EXPECT_NEAR(made.K(0, 0), 520, 3);
    EXPECT_NEAR(made.K(0, 2), 331.5, 2);
    EXPECT_NEAR(made.K(1, 2), 233.0, 2);
    // compared where the corners reach (the made truth's coverage), as every realgt figure is
    EXPECT_LT(truthDifference(made, cam.truth), 0.05);
    // one view left out: the spread of the truth is of the same small order
    const TruthSpread s = truthSpread(made);
    EXPECT_LT(s.recalibrated, 1e-6);
    EXPECT_EQ(s.views, 8);
    EXPECT_LT(s.jackknifePx, 0.1);
}

// Any photo a folder may hold is read, whatever its channels and depth: a grey-and-alpha PNG (two
// channels, which no colour conversion takes) and a 16-bit one give the corners the 8-bit grey
// photo gives; an empty photo or one with no board is "not found", never an exception.
TEST(RealgtCalibration, TheBoardFinderTakesEveryChannelCountAndDepth)
{
    const RenderedCamera cam = renderCamera();
    const Mat& grey = cam.photos[0];
    std::vector<Point2d> ref;
    ASSERT_TRUE(findChessboard(grey, Size(9, 6), ref));
    Mat greyAlpha, deep, bgra;
    merge(std::vector<Mat>{ grey, Mat(grey.size(), CV_8U, Scalar(255)) }, greyAlpha);
    grey.convertTo(deep, CV_16U, 257);
    cvtColor(grey, bgra, COLOR_GRAY2BGRA);
    for (const Mat& photo : { greyAlpha, deep, bgra })
    {
        std::vector<Point2d> c;
        ASSERT_TRUE(findChessboard(photo, Size(9, 6), c)) << photo.channels() << " channels";
        ASSERT_EQ(c.size(), ref.size());
        double worst = 0;
        for (size_t i = 0; i < c.size(); ++i)
            worst = std::max(worst, norm(c[i] - ref[i]));
        EXPECT_LT(worst, 0.05) << photo.channels() << " channels, depth " << photo.depth();
    }
    std::vector<Point2d> none;
    EXPECT_FALSE(findChessboard(Mat(), Size(9, 6), none));
    EXPECT_FALSE(findChessboard(Mat(grey.size(), CV_8UC2, Scalar(128, 255)), Size(9, 6), none));
    EXPECT_TRUE(none.empty());
}

// ld_make_realgt end to end: the rendered photos in a folder become a gt.json that TruthSet reads,
// with the camera's truth; the photos are left as they were, and a second run refuses to replace
// the gt.json unless told to.
TEST(RealgtCalibration, MakeRealgtWritesTheSetOfAFolder)
{
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("ld_make_realgt_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const RenderedCamera cam = renderCamera();
    for (size_t i = 0; i < cam.photos.size(); ++i)
        ASSERT_TRUE(imwrite((dir / format("view%zu.png", i)).string(), cam.photos[i]));
    imwrite((dir / "blank.png").string(), Mat(480, 640, CV_8U, Scalar(128))); // no board: left out
    const auto before = fs::file_size(dir / "view0.png");
    const std::string cmd = std::string(LD_MAKE_REALGT) + " " + dir.string() + " --lens rendered > " +
                            (dir / "out.txt").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const TruthSet made = TruthSet::load(dir.string());
    EXPECT_EQ(made.variant, "pinhole3");
    EXPECT_EQ(made.photos.size(), 8u);
    EXPECT_LT(truthDifference(made, cam.truth), 0.05);
    EXPECT_EQ(fs::file_size(dir / "view0.png"), before);
    EXPECT_NE(std::system(cmd.c_str()), 0);
    EXPECT_EQ(std::system((std::string(LD_MAKE_REALGT) + " " + dir.string() + " --overwrite > /dev/null").c_str()), 0);
    fs::remove_all(dir);
}

// The shared sets' truths are OpenCV calibrations of their own corners: made again from those
// corners with their own model they come back to within a thousandth of a pixel, and their
// leave-one-view-out spreads are what doc/accuracy.md reports.
TEST(RealgtCalibration, TheSharedTruthsAreRecalibratedFromTheirCorners)
{
    const struct
    {
        const char* name;
        const char* model;
        double maxJackknife;
    } sets[] = { { "gopro_hero3", "fisheye", 0.5 }, { "fisheye640", "rational", 5.0 }, { "webcam960", "pinhole5", 0.6 } };
    for (const auto& s : sets)
    {
        const std::string folder = realgtSetFolder(s.name);
        if (folder.empty())
            GTEST_SKIP() << "LD_TEST_DATA is not set or has no realgt/" << s.name << ": skipped";
        SCOPED_TRACE(s.name);
        const TruthSet truth = TruthSet::load(folder);
        const TruthSpread spread = truthSpread(truth);
        EXPECT_EQ(spread.model, s.model);
        EXPECT_LT(spread.recalibrated, 1e-3);
        int used = 0;
        for (const Photo& p : truth.photos)
            used += p.used;
        EXPECT_EQ(spread.views, used);
        EXPECT_LT(spread.jackknifePx, s.maxJackknife);
        EXPECT_GT(spread.jackknifePx, 0.0);
    }
}

// The board finder sees the corners the shared truth was calibrated from, in the photos where the
// truth found them, to a fraction of a pixel.
TEST(RealgtCalibration, TheBoardFinderAgreesWithTheSharedCorners)
{
    const std::string folder = realgtSetFolder("gopro_hero3");
    if (folder.empty())
        GTEST_SKIP() << "LD_TEST_DATA is not set or has no realgt/gopro_hero3: skipped";
    const TruthSet truth = TruthSet::load(folder);
    int found = 0, photos = 0;
    std::vector<double> d;
    for (const Photo& p : truth.photos)
    {
        if (!p.used || photos >= 6)
            continue;
        ++photos;
        std::vector<Point2d> corners;
        if (!findChessboard(imread(folder + "/" + p.file, IMREAD_UNCHANGED), Size(15, 9), corners))
            continue;
        ++found;
        ASSERT_EQ(corners.size(), p.corners.size());
        // the finders may start the board at opposite corners: the order that matches
        const bool reversed = norm(corners.front() - p.corners.front()) > norm(corners.back() - p.corners.front());
        for (size_t k = 0; k < corners.size(); ++k)
            d.push_back(norm(corners[reversed ? corners.size() - 1 - k : k] - p.corners[k]));
    }
    EXPECT_EQ(found, photos);
    EXPECT_LT(median(d), 0.3);
}

} // namespace
