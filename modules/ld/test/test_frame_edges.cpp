// Edges of the frame are not edges of the scene (issue: real lenses): a car camera's one-pixel
// dark border, letterbox bars, an overlaid caption, interlacing and JPEG blocks must not pull the
// estimate to p = 0.
#include "test_precomp.hpp"
#include "precomp.hpp"
#include "synthetic_scene.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace opencv_test {
namespace {

Mat scene(double p, DivisionModel& truth, int seed)
{
    SyntheticSceneParams sp;
    sp.kind = SCENE_FACADE;
    sp.p = p;
    sp.seed = seed;
    sp.noiseSigma = 1.0;
    return renderDistortedScene(sp, truth);
}

//! No kept line runs along a border: no line whose points all lie within a few pixels of one.
void expectNoBorderLine(const EstimationReport& r, Size size, int margin)
{
    for (const DetectedLine& l : r.lines)
    {
        bool top = true, bottom = true, left = true, right = true;
        for (const Point2f& q : l.points)
        {
            top &= q.y <= margin;
            bottom &= q.y >= size.height - 1 - margin;
            left &= q.x <= margin;
            right &= q.x >= size.width - 1 - margin;
        }
        EXPECT_FALSE(top || bottom || left || right) << "a line of " << l.points.size() << " points along a border";
    }
}

TEST(FrameEdges, AOnePixelDarkBorderIsNotALine)
{
    /* The car camera of the issue: a photo whose lines lie in the middle of the frame, with the
    sensor's dark strip along its top and left border. The strip's edges are the longest straight
    lines of the picture, straight at p = 0 only; left in, they pulled 19 of these 36 scenes to
    p = 0 and claimed to be reliable (measured with dropFrameEdges disabled). Now every estimate is
    right to 0.05 or flagged unreliable, whether the strip is black, video black (16 of 255: a video
    frame decoded without expanding its range) or a sensor's dark grey (40), and one pixel wide
    through JPEG, which rings into it: the two grey strips pulled 22 and 23 of the 36 scenes to a
    wrong p claimed reliable before the step rule, the JPEG one at 16 21 of them before the rule of
    the frame edge along the side. */
    struct Strip
    {
        int level, width;
        bool jpeg; // the photo through JPEG (quality 85), which rings into a one-pixel row
    };
    for (const Strip strip : { Strip{ 0, 2, false }, Strip{ 16, 2, false }, Strip{ 40, 2, false },
                               Strip{ 0, 1, true }, Strip{ 16, 1, true } })
    {
    const int level = strip.level;
    int right = 0, flagged = 0, total = 0;
    for (int kind : { SCENE_FACADE, SCENE_CHECKERBOARD, SCENE_SEGMENTS })
        for (int seed = 1; seed <= 6; ++seed)
            for (double p : { 0.1, 0.2 })
            {
                SyntheticSceneParams sp;
                sp.kind = kind;
                sp.p = p;
                sp.seed = seed;
                sp.noiseSigma = 1.0;
                sp.curvedDistractors = false;
                sp.size = Size(320, 240);
                DivisionModel truth;
                const Mat img = renderDistortedScene(sp, truth);
                // the middle of the scene, fading smoothly (no edge) into a plain grey wall
                Mat mask(img.size(), CV_32F, Scalar(0));
                mask(Rect(70, 55, 180, 130)).setTo(1.0);
                GaussianBlur(mask, mask, Size(0, 0), 15);
                Mat f, photo;
                img.convertTo(f, CV_32F);
                Mat(f.mul(mask) + 128.0 * (1.0 - mask)).convertTo(photo, CV_8U);
                photo.rowRange(0, strip.width).setTo(Scalar::all(level));
                photo.colRange(0, strip.width).setTo(Scalar::all(level));
                if (strip.jpeg)
                {
                    std::vector<uchar> bytes;
                    ASSERT_TRUE(imencode(".jpg", photo, bytes, { IMWRITE_JPEG_QUALITY, 85 }));
                    photo = imdecode(bytes, IMREAD_UNCHANGED);
                }
                EstimationReport r;
                try
                {
                    estimateDivisionModel(photo, EstimationParams(), &r);
                }
                catch (const cv::Exception& e)
                {
                    EXPECT_EQ(e.code, Error::StsObjectNotFound);
                    continue; // "no lines found" claims nothing
                }
                ++total;
                const bool ok = std::abs(r.p - p) <= 0.05;
                right += ok;
                flagged += !ok && !r.reliable;
                EXPECT_TRUE(ok || !r.reliable) << "strip level " << level << (strip.jpeg ? " (JPEG)" : "") << ", kind "
                                               << kind << ", seed " << seed << ", p " << p << ": estimate " << r.p
                                               << " claimed reliable";
                expectNoBorderLine(r, photo.size(), 4);
            }
    std::printf("strip level %d, %d px%s: %d of %d right to 0.05, %d of the others flagged\n", level, strip.width,
                strip.jpeg ? ", JPEG" : "", right, total, flagged);
    EXPECT_GE(right, total * 3 / 4) << "strip level " << level << (strip.jpeg ? " (JPEG)" : "");
    }
}

TEST(FrameEdges, LetterboxBarsAreNotLines)
{
    DivisionModel truth;
    Mat img = scene(0.8, truth, 4);
    const int bar = img.rows / 10;
    img.rowRange(0, bar).setTo(Scalar::all(0));
    img.rowRange(img.rows - bar, img.rows).setTo(Scalar::all(0));
    EstimationReport r;
    estimateDivisionModel(img, EstimationParams(), &r);
    EXPECT_NEAR(r.p, 0.8, 0.02);
    for (const DetectedLine& l : r.lines)
    {
        bool onBar = true;
        for (const Point2f& q : l.points)
            onBar &= std::abs(q.y - (bar - 0.5f)) < 8 || std::abs(q.y - (img.rows - bar - 0.5f)) < 8;
        EXPECT_FALSE(onBar) << "a line along a letterbox bar";
    }
}

TEST(FrameEdges, OverlaidTextIsNotALine)
{
    /* A dashcam's or CCTV camera's caption is drawn after the lens: its strokes are straight at
    p = 0 and the tops and feet of its characters line up, so at a mild distortion, where the
    caption's row is nearly straight under the true model too, it could pass for a line and pull
    p towards 0. Its strokes are short and its aligned runs broken by the gaps between characters,
    which the association's significance test does not take for a line. */
    for (int seed : { 1, 2, 3 })
    {
        DivisionModel truth;
        SyntheticSceneParams sp(SCENE_FACADE, Size(1280, 720), 0.3, 2.0, seed);
        sp.jpegQuality = 90;
        Mat img = renderDistortedScene(sp, truth);
        std::vector<Rect> boxes;
        auto caption = [&](const std::string& text, Point origin) {
            int baseline = 0;
            const Size t = getTextSize(text, FONT_HERSHEY_SIMPLEX, 1.5, 7, &baseline);
            putText(img, text, origin, FONT_HERSHEY_SIMPLEX, 1.5, Scalar::all(0), 7, LINE_AA);
            putText(img, text, origin, FONT_HERSHEY_SIMPLEX, 1.5, Scalar::all(255), 4, LINE_AA);
            boxes.emplace_back(origin.x - 4, origin.y - t.height - 4, t.width + 8, t.height + baseline + 8);
        };
        caption("2026-12-20  16:45:12", Point(12, 50));
        caption("CAM 01  FRONT  62 km/h", Point(img.cols / 2, img.rows - 16));
        EstimationReport r;
        estimateDivisionModel(img, EstimationParams(), &r);
        EXPECT_NEAR(r.p, 0.3, 0.02) << "seed " << seed;
        for (const DetectedLine& l : r.lines)
        {
            size_t inside = 0;
            for (const Point2f& q : l.points)
                for (const Rect& b : boxes)
                    inside += b.contains(Point(cvRound(q.x), cvRound(q.y)));
            EXPECT_LT(2 * inside, l.points.size()) << "seed " << seed << ": a line of " << l.points.size()
                                                   << " points on the caption";
        }
    }
}

TEST(FrameEdges, InterlacedAndBlockyFramesKeepTheirP)
{
    /* A CCTV frame: the two fields of an interlaced camera a few pixels apart (a pan), then heavy
    JPEG. The combing teeth line up along each row and the 8 x 8 block borders along the grid, all
    straight at p = 0; neither may stand in for the scene's lines (Canny's smoothing over
    2 sigma = 4 rows merges the fields, and block borders are too weak and short to be voted).
    The frame is estimated at 960x540 (working_scale.cpp), where a working row is the mean of one
    row of each field; at p = 0.8 that costs some precision: over seven scenes at JPEG quality 12,
    90 and 100, p - 0.8 lay in [-0.003, +0.014] reduced and in [-0.004, +0.008] at full size (the
    uncombed frames, reduced: [-0.001, +0.004]), so the bound is 0.02 where it was 0.01: far from
    the p = 0 of rows that stand in for lines. */
    for (double p : { 0.3, 0.8 })
    {
        DivisionModel truth;
        SyntheticSceneParams sp(SCENE_FACADE, Size(1920, 1080), p, 3.0, 2);
        const Mat frame = renderDistortedScene(sp, truth);
        Mat combed = frame.clone();
        const Mat shift = (Mat_<double>(2, 3) << 1, 0, 4, 0, 1, 0);
        for (int y = 1; y < frame.rows; y += 2)
        {
            Mat row;
            warpAffine(frame.row(y), row, shift, frame.row(y).size(), INTER_LINEAR, BORDER_REPLICATE);
            row.copyTo(combed.row(y));
        }
        std::vector<uchar> jpeg;
        imencode(".jpg", combed, jpeg, { IMWRITE_JPEG_QUALITY, 12 });
        const Mat img = imdecode(jpeg, IMREAD_UNCHANGED);
        EstimationReport r;
        estimateDivisionModel(img, EstimationParams(), &r);
        EXPECT_NEAR(r.p, p, 0.02);
    }
}

TEST(FrameEdges, AFlatGreyBandIsScene)
{
    // A mid-grey flat band (a wall, an overcast sky) is not a frame strip: nothing is dropped.
    Mat img(240, 320, CV_8U, Scalar(128));
    std::vector<Point2f> pts = { Point2f(10, 2), Point2f(10, 100) };
    std::vector<float> ori = { (float)(CV_PI / 2), (float)(CV_PI / 2) };
    EXPECT_EQ(cv::ld::detail::dropFrameEdges(img, pts, ori, 2.0, 2.0), 0);
    img.row(0).setTo(Scalar(0));
    EXPECT_EQ(cv::ld::detail::dropFrameEdges(img, pts, ori, 2.0, 2.0), 1);
    ASSERT_EQ(pts.size(), 1u);
    EXPECT_EQ(pts[0], Point2f(10, 100));
}

TEST(FrameEdges, AGreyStripIsFrameOnlyWhereItEndsOnAStepAlongTheWholeSide)
{
    // Below row 2, texture whose grey levels are far from the strip's; edge points at the top
    // border (parallel to it) and in the middle.
    Mat img(240, 320, CV_8U);
    randu(img, Scalar(150), Scalar(256));
    std::vector<Point2f> pts = { Point2f(10, 2), Point2f(10, 100) };
    std::vector<float> ori = { (float)(CV_PI / 2), (float)(CV_PI / 2) };
    img.rowRange(0, 2).setTo(Scalar(40)); // a dark grey strip two rows wide
    {
        std::vector<Point2f> p = pts;
        std::vector<float> o = ori;
        EXPECT_EQ(cv::ld::detail::dropFrameEdges(img, p, o, 2.0, 2.0), 1);
        ASSERT_EQ(p.size(), 1u);
        EXPECT_EQ(p[0], Point2f(10, 100));
    }
    /* A flat band of sky at the same grey level, 20 rows deep, that ends where a building begins
    on a third of the row: the scene, not the frame. */
    img.rowRange(0, 20).setTo(Scalar(40));
    img.rowRange(20, 240).colRange(107, 320).setTo(Scalar(40));
    {
        std::vector<Point2f> p = pts;
        std::vector<float> o = ori;
        EXPECT_EQ(cv::ld::detail::dropFrameEdges(img, p, o, 2.0, 2.0), 0);
    }
}

} // namespace
} // namespace opencv_test
