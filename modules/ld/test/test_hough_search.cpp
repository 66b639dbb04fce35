// The coarse-to-fine search of p (EstimationParams::fastSearch) against its oracle, the exhaustive
// search of Algorithm 1: the same p0, the same lines, the same estimate. And the voting shortcuts
// (thresholded votes, reused accumulators) against a vote from scratch: the same scores bit for bit.
#include "test_precomp.hpp"
#include "improved_hough.hpp"  // houghScoreAtP, the reference
#include "refinement_pipeline.hpp" // flatCurveStarts
#include "test_scene_case.hpp"
#include "test_data.hpp"

namespace opencv_test {
namespace {

using SearchCase = ld_test::SceneCase;

Mat render(const SearchCase& c, int seed) { return ld_test::renderScene(c, seed); }

/** @p full with everything but its bottom-left corner (1 / @p fraction of each side) flattened to
its median grey, as ld_validate_search crops: a few strong lines in one corner. */
Mat keepBottomLeftCorner(const Mat& full, int fraction)
{
    Mat sorted;
    cv::sort(full.reshape(1, 1), sorted, SORT_ASCENDING);
    Mat image(full.size(), full.type(), Scalar::all(sorted.at<uchar>(0, sorted.cols / 2)));
    const Rect corner(0, full.rows - full.rows / fraction, full.cols / fraction, full.rows / fraction);
    full(corner).copyTo(image(corner));
    return image;
}

int scoredCount(const std::vector<double>& scores)
{
    int n = 0;
    for (double s : scores)
        n += !std::isnan(s);
    return n;
}

//! The whole estimate and stage 2a with both searches agree; the fast one scores fewer p.
void expectSameAsExhaustive(const Mat& image, const std::string& what)
{
    EstimationParams exhaustive, fast;
    exhaustive.fastSearch = false;
    fast.fastSearch = true;
    std::vector<Point2f> points;
    std::vector<float> orientations;
    detectOrientedEdges(image, points, orientations);
    const HoughResult he = houghDivisionLines(points, orientations, image.size(), exhaustive);
    const HoughResult hf = houghDivisionLines(points, orientations, image.size(), fast);
    ASSERT_EQ(he.pValues, hf.pValues) << what;
    EXPECT_EQ(he.p0, hf.p0) << what;
    ASSERT_EQ(he.lines.size(), hf.lines.size()) << what;
    for (size_t j = 0; j < he.lines.size(); ++j)
    {
        EXPECT_EQ(he.lines[j].angle, hf.lines[j].angle) << what << " line " << j;
        EXPECT_EQ(he.lines[j].distance, hf.lines[j].distance) << what << " line " << j;
        EXPECT_EQ(he.lines[j].votes, hf.lines[j].votes) << what << " line " << j;
    }
    // The search only skips values: every value it scored is the exhaustive one, bit for bit.
    for (size_t i = 0; i < hf.scores.size(); ++i)
    {
        if (!std::isnan(hf.scores[i]))
        {
            EXPECT_EQ(hf.scores[i], he.scores[i]) << what << " p = " << he.pValues[i];
        }
    }
    EXPECT_EQ(scoredCount(he.scores), (int)he.pValues.size()) << what;
    // Images with fewer edge points than kMinPointsForCoarseSearch (src/hough_search.cpp) are
    // searched exhaustively by the fast search too.
    if (points.size() >= 25000)
        EXPECT_LE(scoredCount(hf.scores), (int)(0.6 * he.pValues.size())) << what << ", " << points.size() << " points";
    else
        EXPECT_EQ(scoredCount(hf.scores), (int)he.pValues.size()) << what << ", " << points.size() << " points";

    EstimationReport re, rf;
    estimateDivisionModel(image, exhaustive, re);
    estimateDivisionModel(image, fast, rf);
    EXPECT_EQ(re.p0, rf.p0) << what;
    EXPECT_NEAR(re.p, rf.p, 0.005) << what;
    EXPECT_EQ(re.numLines, rf.numLines) << what;
    EXPECT_EQ(re.numPoints, rf.numPoints) << what;
}

class FastSearchOracle : public ::testing::TestWithParam<SearchCase>
{
};

TEST_P(FastSearchOracle, SameP0LinesAndEstimateAsTheExhaustiveSearch)
{
    const SearchCase c = GetParam();
    std::ostringstream what;
    what << c;
    expectSameAsExhaustive(render(c, 31), what.str());
}

// All three kinds of scene, p from 0 to 2.9 (the flat, noisy top of the score curve at large p is
// where a coarse search is most easily misled), noise and JPEG.
INSTANTIATE_TEST_SUITE_P(Scenes, FastSearchOracle,
                         ::testing::Values(SearchCase{ SCENE_FACADE, Size(640, 480), 0.0, 2.0, 0 },
                                           SearchCase{ SCENE_FACADE, Size(800, 600), 0.47, 0.0, 90 },
                                           SearchCase{ SCENE_CHECKERBOARD, Size(640, 480), 1.13, 2.0, 0 },
                                           SearchCase{ SCENE_SEGMENTS, Size(800, 600), 1.71, 5.0, 70 },
                                           SearchCase{ SCENE_FACADE, Size(1024, 768), 2.26, 2.0, 0 },
                                           SearchCase{ SCENE_SEGMENTS, Size(640, 480), 2.62, 5.0, 70 },
                                           SearchCase{ SCENE_CHECKERBOARD, Size(800, 600), 2.87, 0.0, 0 },
                                           SearchCase{ SCENE_SEGMENTS, Size(1024, 768), 2.33, 2.0, 90 },
                                           // over 62500 edge points: the coarse pass samples every
                                           // eighth point (coarseSampleStep)
                                           SearchCase{ SCENE_FACADE, Size(1920, 1080), 1.23, 2.0, 0 }));

TEST(FastSearchOracle, BuildingPng)
{
    const Mat image = ld_test::loadTestImage("building.png");
    if (image.empty())
        GTEST_SKIP() << "LD_TEST_DATA is not set or has no building.png: the real-image oracle is skipped";
    expectSameAsExhaustive(image, "building.png");
}

/* The bottom-left quarter of a checkerboard at p = 0.095, the rest flat: its score curve has a
spike one grid value wide at p = 0.1, 18 % above both neighbours, which coarse values 0.5 apart
cannot see (the coarse-to-fine search alone climbs to 0.5). With under 25000 edge points the fast
search scores every value (kMinPointsForCoarseSearch) and finds the exhaustive p0. */
TEST(FastSearch, FewPointImagesAreSearchedAtEveryP)
{
    const SearchCase c{ SCENE_CHECKERBOARD, Size(1072, 712), 0.095, 0.6, 80, true };
    const Mat image = keepBottomLeftCorner(render(c, 1336), 2);
    std::vector<Point2f> points;
    std::vector<float> orientations;
    detectOrientedEdges(image, points, orientations);
    ASSERT_LT(points.size(), 25000u);
    EstimationParams fast;
    ASSERT_TRUE(fast.fastSearch); // the default
    const HoughResult hf = houghDivisionLines(points, orientations, image.size(), fast);
    EXPECT_EQ(scoredCount(hf.scores), (int)hf.pValues.size());
    EXPECT_NEAR(hf.p0, 0.1, 1e-9);
    expectSameAsExhaustive(image, "checkerboard quarter");
}

/* A scene of ld_validate_search's large set (267): the bottom-left third of a facade at p = 2.25,
the rest flat, 34000 edge points. Its exhaustive curve dips at 2.3 between 2.2 (the best) and 2.5,
and the way to 2.2 is the plateau rule from the coarse value 2.0 (1.9 % below the best). Ranked
by sampled scores, 2.0 is 3.1 % below: unless the coarse values near the top by their sampled
score are scored in full (kSampledMargin in src/hough_search.cpp), the search stops at 2.5. */
TEST(FastSearch, CoarseValuesNearTheTopAreScoredInFull)
{
    const SearchCase c{ SCENE_FACADE, Size(1920, 1080), 2.2487255205583461, 1.3157560614241961, 0 };
    const Mat image = keepBottomLeftCorner(render(c, 5267), 3);
    std::vector<Point2f> points;
    std::vector<float> orientations;
    detectOrientedEdges(image, points, orientations);
    ASSERT_GE(points.size(), 25000u);  // the coarse pass runs
    const HoughResult hf = houghDivisionLines(points, orientations, image.size(), EstimationParams());
    EXPECT_NEAR(hf.p0, 2.2, 1e-9);
    expectSameAsExhaustive(image, "facade third at p = 2.25");
}

TEST(FastSearch, OtherGridsMatchTheExhaustiveSearch)
{
    const Mat image = render(SearchCase{ SCENE_FACADE, Size(640, 480), 0.83, 2.0, 0 }, 5);
    std::vector<Point2f> points;
    std::vector<float> orientations;
    detectOrientedEdges(image, points, orientations);
    struct Grid { double pMin, pMax, pStep; };
    for (const Grid g : { Grid{ 0.0, 3.0, 0.05 }, Grid{ -0.3, 2.0, 0.1 }, Grid{ 0.0, 3.0, 0.5 }, Grid{ 0.5, 1.2, 0.1 } })
    {
        EstimationParams exhaustive, fast;
        for (EstimationParams* p : { &exhaustive, &fast })
        {
            p->pMin = g.pMin;
            p->pMax = g.pMax;
            p->pStep = g.pStep;
        }
        exhaustive.fastSearch = false;
        fast.fastSearch = true;
        const HoughResult he = houghDivisionLines(points, orientations, image.size(), exhaustive);
        const HoughResult hf = houghDivisionLines(points, orientations, image.size(), fast);
        EXPECT_EQ(he.p0, hf.p0) << "grid " << g.pMin << ":" << g.pStep << ":" << g.pMax;
        ASSERT_EQ(he.lines.size(), hf.lines.size());
        for (size_t j = 0; j < he.lines.size(); ++j)
            EXPECT_EQ(he.lines[j].votes, hf.lines[j].votes);
        // A grid too short for a coarse pass to save anything is scored whole.
        if (he.pValues.size() <= 11)
        {
            EXPECT_EQ(scoredCount(hf.scores), (int)hf.pValues.size());
        }
    }
}

/* Each p of houghDivisionLines is voted by an accumulator that carries its buffers, and a
collection threshold, from the p before; houghScoreAtP votes one p from scratch. They must agree
exactly on every p: the thresholded vote skips only votes that cannot change the lines. */
TEST(HoughVoting, ThresholdedVotesEqualVotesFromScratch)
{
    for (int kind : { SCENE_FACADE, SCENE_SEGMENTS })
    {
        const Mat image = render(SearchCase{ kind, Size(800, 600), 1.37, 3.0, 0 }, 9);
        std::vector<Point2f> points;
        std::vector<float> orientations;
        detectOrientedEdges(image, points, orientations);
        for (int maxLines : { 30, 5, 400 })
        {
            EstimationParams params;
            params.fastSearch = false;
            params.maxLines = maxLines;
            const HoughResult all = houghDivisionLines(points, orientations, image.size(), params);
            for (size_t i = 0; i < all.pValues.size(); i += 3)
            {
                std::vector<HoughLine> lines;
                const double score = houghScoreAtP(points, orientations, image.size(), all.pValues[i], params, lines);
                EXPECT_EQ(score, all.scores[i]) << "kind " << kind << " N " << maxLines << " p " << all.pValues[i];
            }
        }
    }
}

/* A thread keeps its accumulators from one search to the next (improved_hough.cpp, keptPool):
buffers grown by a larger image, or made for another geometry, must vote a later search exactly
as new ones do. Each search is checked against votes from scratch, and the first one against its
repetition after the others. */
TEST(HoughVoting, AccumulatorsKeptFromAnotherSearchVoteAsNewOnes)
{
    const Mat small = render(SearchCase{ SCENE_FACADE, Size(640, 480), 0.8, 3.0, 0 }, 3);
    const Mat large = render(SearchCase{ SCENE_SEGMENTS, Size(1280, 960), 2.1, 3.0, 0 }, 4);
    std::vector<Point2f> ps, pl;
    std::vector<float> os, ol;
    detectOrientedEdges(small, ps, os);
    detectOrientedEdges(large, pl, ol);
    EstimationParams params, finer;
    params.fastSearch = finer.fastSearch = false;
    finer.angleStep = 0.5 * params.angleStep;
    auto checkAgainstScratch = [&](const HoughResult& r, const std::vector<Point2f>& pts,
                                   const std::vector<float>& ori, Size size, const EstimationParams& pr,
                                   const char* what) {
        for (size_t i = 0; i < r.pValues.size(); i += 4)
        {
            std::vector<HoughLine> lines;
            EXPECT_EQ(houghScoreAtP(pts, ori, size, r.pValues[i], pr, lines), r.scores[i])
                << what << " p " << r.pValues[i];
        }
    };
    const HoughResult first = houghDivisionLines(ps, os, small.size(), params);
    checkAgainstScratch(first, ps, os, small.size(), params, "small, first");
    const HoughResult big = houghDivisionLines(pl, ol, large.size(), params);
    checkAgainstScratch(big, pl, ol, large.size(), params, "large after small");
    const HoughResult fine = houghDivisionLines(ps, os, small.size(), finer);
    checkAgainstScratch(fine, ps, os, small.size(), finer, "small, finer angles, after large");
    const HoughResult again = houghDivisionLines(ps, os, small.size(), params);
    ASSERT_EQ(again.scores.size(), first.scores.size());
    for (size_t i = 0; i < first.scores.size(); ++i)
        EXPECT_EQ(again.scores[i], first.scores[i]) << "p " << first.pValues[i];
    EXPECT_EQ(again.p0, first.p0);
    ASSERT_EQ(again.lines.size(), first.lines.size());
    for (size_t j = 0; j < first.lines.size(); ++j)
    {
        EXPECT_EQ(again.lines[j].angle, first.lines[j].angle) << "line " << j;
        EXPECT_EQ(again.lines[j].distance, first.lines[j].distance) << "line " << j;
        EXPECT_EQ(again.lines[j].votes, first.lines[j].votes) << "line " << j;
    }
}

// A flat curve's other starts: its local maxima other than p0, strongest first, more than 3 steps
// from p0 and from each other, at most kMaxAlternativeStarts; none when the curve has a peak.
TEST(FlatCurveStarts, AreTheOtherSeparatePeaksStrongestFirst)
{
    std::vector<double> grid;
    for (int i = 0; i <= 30; ++i)
        grid.push_back(0.1 * i);
    std::vector<double> s(grid.size(), 100.0);
    s[8] = 110;  // p0 = 0.8
    s[10] = 109; // 2 steps from p0: ends where p0's run ends
    s[15] = 108;
    s[17] = 107.5; // 2 steps from 1.5
    s[23] = 107;
    s[28] = 106;
    s[2] = 105;
    s[5] = std::numeric_limits<double>::quiet_NaN(); // unscored: skipped, not a neighbour
    s[4] = 104.5;
    const EstimationParams params;
    const std::vector<double> starts = cv::ld::detail::flatCurveStarts(grid, s, {}, 0.8, params);
    ASSERT_EQ(starts.size(), (size_t)cv::ld::detail::kMaxAlternativeStarts);
    EXPECT_NEAR(starts[0], 1.5, 1e-12);
    EXPECT_NEAR(starts[1], 2.3, 1e-12);
    EXPECT_NEAR(starts[2], 2.8, 1e-12);
    EXPECT_NEAR(starts[3], 0.2, 1e-12);

    // the same peaks on a curve with relief (lowest 30 % below the best): p0 is the only start
    std::vector<double> peaked = s;
    peaked[30] = 77;
    EXPECT_TRUE(cv::ld::detail::flatCurveStarts(grid, peaked, {}, 0.8, params).empty());
}

TEST(SearchRange, APlateauThatReachesTheTopGrowsTheRangeOnce)
{
    // fisheye640's 11-11-47 (the default grid 0 .. 3): 4053 at 2.7, 4044 at 3.0, within 2 %.
    const EstimationParams params;
    std::vector<double> grid, scores;
    for (int i = 0; i <= 30; ++i)
    {
        grid.push_back(0.1 * i);
        scores.push_back(i <= 24 ? 2700.0 + 56.0 * i : 4040.0);
    }
    scores[27] = 4053.0;
    EstimationParams chunk;
    ASSERT_TRUE(cv::ld::detail::plateauChunkAbove(grid, scores, 2.7, params, chunk));
    EXPECT_NEAR(chunk.pMin, 3.1, 1e-9); // the range's own length past its top, as nextSearchChunk
    EXPECT_NEAR(chunk.pMax, 6.0, 1e-9);
    // The top more than 2 % below the best, unscored, or the best itself (nextSearchChunk's case).
    std::vector<double> below = scores;
    below.back() = 0.979 * 4053.0;
    EXPECT_FALSE(cv::ld::detail::plateauChunkAbove(grid, below, 2.7, params, chunk));
    std::vector<double> unscored = scores;
    unscored.back() = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(cv::ld::detail::plateauChunkAbove(grid, unscored, 2.7, params, chunk));
    EXPECT_FALSE(cv::ld::detail::plateauChunkAbove(grid, scores, 3.0, params, chunk));
    // At the highest p searched (kMaxSearchedP) there is nothing above.
    std::vector<double> high;
    for (double p : grid)
        high.push_back(p + cv::ld::detail::kMaxSearchedP - 3.0);
    EXPECT_FALSE(cv::ld::detail::plateauChunkAbove(high, scores, high[27], params, chunk));
}

} // namespace
} // namespace opencv_test
