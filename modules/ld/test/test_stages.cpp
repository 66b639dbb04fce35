// Each stage of the method on its own: edges (§2), the improved Hough (§3), Newton (§4), the
// inverse table of the undistortion (§5).
#include "test_precomp.hpp"
#include "improved_hough.hpp"        // houghScoreAtP, the reference
#include "radial_inverse_table.hpp"
#include "refinement_pipeline.hpp"       // AssociationRounds

#include <opencv2/imgproc.hpp>

#include <map>

namespace opencv_test {
namespace {

//! An anti-aliased straight step edge through the image centre with normal angle `theta`.
Mat renderStepEdge(Size size, double theta)
{
    Mat img(size, CV_32F);
    const double nx = std::cos(theta), ny = std::sin(theta);
    const Point2d c = imageCenter(size);
    const int ss = 8; // supersampling per axis
    for (int y = 0; y < size.height; ++y)
        for (int x = 0; x < size.width; ++x)
        {
            int inside = 0;
            for (int sy = 0; sy < ss; ++sy)
                for (int sx = 0; sx < ss; ++sx)
                {
                    const double px = x - 0.5 + (sx + 0.5) / ss, py = y - 0.5 + (sy + 0.5) / ss;
                    inside += nx * (px - c.x) + ny * (py - c.y) > 0;
                }
            img.at<float>(y, x) = 60.f + 140.f * inside / (ss * ss);
        }
    return img;
}

TEST(Edges, OrientationOfAStraightEdgeWithinOneDegree)
{
    for (double deg : { 0.0, 17.0, 45.0, 63.5, 90.0, 133.0, 200.0, 301.0 })
    {
        const double theta = deg * CV_PI / 180.0;
        const Mat img = renderStepEdge(Size(160, 120), theta);
        std::vector<Point2f> pts;
        std::vector<float> ori;
        detectOrientedEdges(img, pts, ori);
        int checked = 0;
        for (size_t i = 0; i < pts.size(); ++i)
        {
            // away from the borders, where the reflected smoothing bends the gradient
            if (pts[i].x < 10 || pts[i].y < 10 || pts[i].x > 150 || pts[i].y > 110)
                continue;
            double diff = std::abs(ori[i] - theta);
            diff = std::fmod(diff, 2 * CV_PI);
            diff = std::min(diff, 2 * CV_PI - diff);
            EXPECT_LT(diff * 180.0 / CV_PI, 1.0) << "edge at " << deg << " deg, point " << pts[i];
            // and the sub-pixel point lies on the edge
            const Point2d c = imageCenter(img.size());
            EXPECT_LT(std::abs(std::cos(theta) * (pts[i].x - c.x) + std::sin(theta) * (pts[i].y - c.y)), 0.15);
            ++checked;
        }
        EXPECT_GT(checked, 50) << deg;
    }
}

TEST(Edges, UniformImageHasNoEdges)
{
    std::vector<Point2f> pts;
    std::vector<float> ori;
    detectOrientedEdges(Mat(64, 64, CV_8UC3, Scalar(10, 200, 30)), pts, ori);
    EXPECT_TRUE(pts.empty());
    EXPECT_TRUE(ori.empty());
}

TEST(Edges, AcceptsEveryDocumentedType)
{
    const Mat base = renderStepEdge(Size(64, 48), 0.3);
    for (int depth : { CV_8U, CV_16U, CV_32F })
        for (int cn : { 1, 3, 4 })
        {
            Mat gray;
            base.convertTo(gray, depth, depth == CV_16U ? 257.0 : 1.0);
            Mat img;
            if (cn == 1)
                img = gray;
            else
            {
                std::vector<Mat> planes(cn, gray);
                merge(planes, img);
            }
            std::vector<Point2f> pts;
            std::vector<float> ori;
            Mat edgeMap;
            detectOrientedEdges(img, pts, ori, 2.0, 0.7, 0.8, edgeMap);
            EXPECT_GT(pts.size(), 20u) << "depth " << depth << " channels " << cn;
            EXPECT_EQ(edgeMap.type(), CV_8U);
            EXPECT_EQ(countNonZero(edgeMap), (int)pts.size());
        }
}

TEST(Edges, ColourIsConvertedToGreyAsOneImage)
{
    /* Stage 1 converts colour to grey in stripes of rows, side by side: the edges must be those of
    the grey image converted whole (widened to 16 bits first when 8-bit), point for point. Several
    stripes, a width that is no multiple of a vector, a view into a larger image, every depth. */
    RNG rng(17);
    Mat noise(331, 263, CV_32FC3);
    rng.fill(noise, RNG::UNIFORM, 0.0, 50.0);
    std::vector<Mat> planes{ renderStepEdge(Size(263, 331), 0.3), renderStepEdge(Size(263, 331), 1.2),
                             renderStepEdge(Size(263, 331), 2.5) };
    Mat base;
    merge(planes, base);
    base = (0.7 * base + noise) / 255.0; // grey levels 42 to 190, in [0, 1]
    for (int depth : { CV_8U, CV_16U, CV_32F })
        for (int cn : { 3, 4 })
        {
            Mat colour;
            base.convertTo(colour, depth, depth == CV_8U ? 255.0 : depth == CV_16U ? 65535.0 : 1.0);
            if (cn == 4)
                cvtColor(colour, colour, COLOR_BGR2BGRA);
            Mat larger(colour.rows + 6, colour.cols + 9, colour.type(), Scalar::all(0));
            colour.copyTo(larger(Rect(4, 2, colour.cols, colour.rows)));
            const Mat view = larger(Rect(4, 2, colour.cols, colour.rows));
            Mat wide = view, grey;
            if (depth == CV_8U)
                view.convertTo(wide, CV_16U, 257.0);
            cvtColor(wide, grey, cn == 3 ? COLOR_BGR2GRAY : COLOR_BGRA2GRAY);
            std::vector<Point2f> pts, greyPts;
            std::vector<float> ori, greyOri;
            detectOrientedEdges(view, pts, ori);
            detectOrientedEdges(grey, greyPts, greyOri);
            ASSERT_GT(pts.size(), 100u) << "depth " << depth << " channels " << cn;
            ASSERT_EQ(pts.size(), greyPts.size()) << "depth " << depth << " channels " << cn;
            EXPECT_EQ(0, std::memcmp(pts.data(), greyPts.data(), pts.size() * sizeof(Point2f)))
                << "depth " << depth << " channels " << cn;
            EXPECT_EQ(0, std::memcmp(ori.data(), greyOri.data(), ori.size() * sizeof(float)))
                << "depth " << depth << " channels " << cn;
        }
}

TEST(Edges, AFloatImageOfAnIntegerPictureIsReadAsThatPicture)
{
    // Float images holding an 8- or 16-bit picture's levels give that picture's edges, point for
    // point; a float image with other values is read as float.
    RNG rng(5);
    Mat noise(120, 160, CV_32FC3);
    rng.fill(noise, RNG::UNIFORM, 0.0, 40.0);
    std::vector<Mat> planes{ renderStepEdge(Size(160, 120), 0.3), renderStepEdge(Size(160, 120), 1.1),
                             renderStepEdge(Size(160, 120), 2.0) };
    Mat base, bgr8, grey8;
    merge(planes, base);
    base = 0.7 * base + noise;
    base.convertTo(bgr8, CV_8U);
    cvtColor(bgr8, grey8, COLOR_BGR2GRAY);
    for (const Mat& picture : { bgr8, grey8 })
    {
        std::vector<Point2f> ref, pts;
        std::vector<float> refOri, ori;
        detectOrientedEdges(picture, ref, refOri);
        ASSERT_GT(ref.size(), 50u);
        Mat deep, unit, whole;
        picture.convertTo(deep, CV_16U, 257.0);
        picture.convertTo(unit, CV_32F, 1.0 / 255.0);
        picture.convertTo(whole, CV_32F);
        for (const Mat& img : { deep, unit, whole })
        {
            if (img.depth() == CV_32F)
            {
                EXPECT_EQ(cv::ld::detail::pictureLevels(img).depth(), CV_16U);
            }
            detectOrientedEdges(img, pts, ori);
            ASSERT_EQ(pts.size(), ref.size()) << typeToString(img.type());
            EXPECT_EQ(0, std::memcmp(pts.data(), ref.data(), pts.size() * sizeof(Point2f))) << typeToString(img.type());
            EXPECT_EQ(0, std::memcmp(ori.data(), refOri.data(), ori.size() * sizeof(float))) << typeToString(img.type());
        }
    }
    // Off the levels (one value half a step off), negative, or beyond 65535: read as float.
    Mat unit;
    bgr8.convertTo(unit, CV_32F, 1.0 / 255.0);
    Mat off = unit.clone();
    off.at<Vec3f>(7, 9)[1] += 0.5f / 65535.f;
    Mat negative = unit.clone();
    negative.at<Vec3f>(0, 0)[0] = -1.f / 255.f;
    Mat huge;
    bgr8.convertTo(huge, CV_32F, 1000.0);
    for (const Mat& img : { off, negative, huge })
        EXPECT_EQ(cv::ld::detail::pictureLevels(img).depth(), CV_32F);
}

//! Straight lines of the corrected plane sampled as distorted edge points with orientations.
struct DistortedLines
{
    std::vector<Point2f> points;
    std::vector<float> orientations;
    std::vector<int> lineOf;
    std::vector<DetectedLine> truthLines;
};

DistortedLines sampleDistortedLines(const DivisionModel& model, Size size, int count, RNG& rng)
{
    DistortedLines out;
    const Point2d c = model.center;
    const double rMax = maxRadius(size, c);
    for (int l = 0; l < count; ++l)
    {
        // a random line of the corrected plane passing within 0.8 r_max of the centre
        const double a = rng.uniform(0.0, CV_PI);
        const double d = rng.uniform(-0.8, 0.8) * rMax;
        const Point2d n(std::cos(a), std::sin(a)), t(-n.y, n.x);
        DetectedLine truth;
        for (double s = -6 * rMax; s <= 6 * rMax; s += 0.25)
        {
            const Point2d q = c + n * d + t * s;
            const Point2d x = model.distortPoint(q);
            if (!(x.x >= 0 && x.y >= 0 && x.x <= size.width - 1 && x.y <= size.height - 1))
                continue;
            // orientation: normal of the distorted curve, from the tangent of two near samples
            const Point2d x1 = model.distortPoint(q + t * 0.01), x0 = model.distortPoint(q - t * 0.01);
            const Point2d dt = x1 - x0;
            out.points.emplace_back((float)x.x, (float)x.y);
            out.orientations.push_back((float)std::atan2(dt.x, -dt.y));
            out.lineOf.push_back(l);
            truth.points.emplace_back((float)x.x, (float)x.y);
        }
        if (truth.points.size() > 200)
            out.truthLines.push_back(truth);
        else
        {
            // too short inside the image: drop its samples
            while (!out.lineOf.empty() && out.lineOf.back() == l)
            {
                out.lineOf.pop_back();
                out.points.pop_back();
                out.orientations.pop_back();
            }
        }
    }
    return out;
}

TEST(Hough, FindsTheLinesAndTheGridNeighbourOfTheTrueP)
{
    const Size size(800, 600);
    RNG rng(7);
    for (double pTrue : { 0.43, 1.27, 2.16 })
    {
        const DivisionModel truth = DivisionModel::fromP(pTrue, size);
        const DistortedLines data = sampleDistortedLines(truth, size, 12, rng);
        ASSERT_GE(data.truthLines.size(), 6u);
        EstimationParams params;
        params.maxLines = (int)data.truthLines.size();
        const HoughResult hough = houghDivisionLines(data.points, data.orientations, size, params);
        // a grid neighbour of the truth (one of the two grid values around it)
        EXPECT_LT(std::abs(hough.p0 - pTrue), params.pStep) << "true p " << pTrue;
        EXPECT_NEAR(std::round(hough.p0 * 10), hough.p0 * 10, 1e-9);
        ASSERT_EQ(hough.scores.size(), 31u);
        EXPECT_EQ((int)hough.lines.size(), params.maxLines);
        // every true line is one of the N best lines: its points associate to a single Hough line
        const std::vector<DetectedLine> assoc = associateEdgePoints(
            data.points, data.orientations, DivisionModel::fromP(hough.p0, size), hough.lines, params);
        std::map<std::pair<float, float>, int> lineOfPoint;
        for (size_t i = 0; i < data.points.size(); ++i)
            lineOfPoint[{ data.points[i].x, data.points[i].y }] = data.lineOf[i];
        std::map<int, size_t> largestShare; // true line -> most of its points in one detected line
        for (const DetectedLine& dl : assoc)
        {
            std::map<int, size_t> count;
            for (const Point2f& q : dl.points)
                ++count[lineOfPoint.at({ q.x, q.y })];
            for (const auto& c : count)
                largestShare[c.first] = std::max(largestShare[c.first], c.second);
        }
        std::map<int, size_t> sizeOfLine;
        for (int l : data.lineOf)
            ++sizeOfLine[l];
        for (const auto& line : sizeOfLine)
        {
            const size_t best = largestShare[line.first];
            EXPECT_GT(best, line.second * 8 / 10) << "true line " << line.first << " at p " << pTrue;
        }
    }
}

TEST(Hough, ScoreAtPMatchesTheFullSearch)
{
    const Size size(640, 480);
    RNG rng(3);
    const DistortedLines data = sampleDistortedLines(DivisionModel::fromP(0.9, size), size, 8, rng);
    EstimationParams params;
    params.fastSearch = false;  // every p scored; the default search skips most
    const HoughResult hough = houghDivisionLines(data.points, data.orientations, size, params);
    std::vector<HoughLine> lines;
    const double s = houghScoreAtP(data.points, data.orientations, size, 0.5, params, lines);
    EXPECT_EQ(s, hough.scores[5]);
}

TEST(Newton, ConvergesToTheTruePOnExactPoints)
{
    const Size size(1024, 768);
    RNG rng(11);
    for (double pTrue : { 0.137, 0.91, 1.638, 2.71 })
    {
        const DivisionModel truth = DivisionModel::fromP(pTrue, size);
        const DistortedLines data = sampleDistortedLines(truth, size, 10, rng);
        const double p0 = std::round(pTrue * 10) / 10;
        const RefinementResult r = refineDivisionNewton(data.truthLines, p0, imageCenter(size), maxRadius(size, imageCenter(size)));
        EXPECT_NEAR(r.p, pTrue, 1e-6) << "from p0 " << p0;
        EXPECT_LT(r.error, 1e-6);
        EXPECT_LE(r.error, r.error0);
        EXPECT_TRUE(r.converged);
        // E of Equation 11 vanishes at the truth on exact points
        EXPECT_LT(straightnessError(data.truthLines, truth), 1e-6);
    }
}

/* The rounds of stage 3 end when p settles or comes back to an earlier round's p (an association
that alternates between two sets of points), and a slow creep ends at the bound. The sequences
are those measured on photos: a two-round cycle (webcam960), a creep (building.png). */
TEST(Stage3, AssociationRoundsEndWhenPSettlesOrComesBack)
{
    using cv::ld::detail::AssociationRounds;
    using cv::ld::detail::kAssociationTolerance;
    const int kMaxRounds = cv::ld::detail::kMaxAssociationRounds;
    {   // settles: the third round moves p by less than the tolerance
        AssociationRounds r(2.5556);
        EXPECT_FALSE(r.endAt(2.5756));
        EXPECT_FALSE(r.endAt(2.6009));
        EXPECT_TRUE(r.endAt(2.6009 + 0.5 * kAssociationTolerance));
        EXPECT_EQ(r.rounds(), 3);
    }
    {   // a two-round cycle ends when p comes back, not at the bound
        AssociationRounds r(0.1052);
        EXPECT_FALSE(r.endAt(0.1022536));
        EXPECT_FALSE(r.endAt(0.1030313));
        EXPECT_TRUE(r.endAt(0.1022536 + 1e-8));
        EXPECT_EQ(r.rounds(), 3);
    }
    {   // a cycle of three rounds too
        AssociationRounds r(1.0);
        EXPECT_FALSE(r.endAt(1.01));
        EXPECT_FALSE(r.endAt(1.02));
        EXPECT_FALSE(r.endAt(1.03));
        EXPECT_TRUE(r.endAt(1.01));
    }
    {   // a creep, each round closer but never within the tolerance, ends at the bound
        AssociationRounds r(2.5);
        int rounds = 0;
        double p = 2.5;
        do
        {
            p += 0.01 / (1 + rounds);
            ++rounds;
        } while (!r.endAt(p) && rounds < 100);
        EXPECT_EQ(rounds, kMaxRounds);
        EXPECT_EQ(r.rounds(), kMaxRounds);
    }
}

TEST(Undistortion, DistortUndistortRoundTripOverEveryPixel)
{
    const Size size(640, 480);
    for (double p : { -0.45, 0.2, 1.5, 3.0 })
    {
        const DivisionModel m = DivisionModel::fromP(p, size);
        double worst = 0;
        for (int y = 0; y < size.height; ++y)
            for (int x = 0; x < size.width; ++x)
            {
                const Point2d q(x, y);
                worst = std::max(worst, cv::norm(m.distortPoint(m.undistortPoint(q)) - q));
            }
        EXPECT_LT(worst, 1e-9) << "p = " << p;
    }
}

TEST(Undistortion, InverseTableMatchesEquation13)
{
    const Size size(1920, 1080);
    for (double p : { -0.4, 0.3, 1.0, 2.5, 3.0 })
    {
        const DivisionModel m = DivisionModel::fromP(p, size);
        const double rMax = maxRadius(size, m.center);
        const double rHatMax = m.undistortRadius(rMax) * 1.5;
        const cv::ld::detail::RadialInverseTable table(m, std::min(rHatMax, 1e5));
        double worst = 0;
        // over the corrected radii an undistortion of this image uses, and half as far again
        for (double rHat = 0; rHat <= std::min(table.validLimit(), rHatMax); rHat += 0.173)
        {
            // Equation 13 as the paper writes it
            const double exact = m.k1 == 0 ? rHat : (1 - std::sqrt(1 - 4 * m.k1 * rHat * rHat)) / (2 * m.k1 * rHat);
            if (rHat > 0)
                worst = std::max(worst, std::abs(table(rHat) - exact));
        }
        EXPECT_LT(worst, 1e-3) << "p = " << p;
    }
}

} // namespace
} // namespace opencv_test
