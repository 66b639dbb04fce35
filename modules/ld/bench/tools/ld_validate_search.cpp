// The default coarse-to-fine search of p against its oracle, the exhaustive search of Algorithm 1,
// on rendered scenes: whole ones and crops (all but a third or a half of the frame flattened to
// its median grey, which leaves a few strong lines). For each scene: the same p0 and the same lines
// from both searches, and every score the search computed equal, bit for bit, to a vote from
// scratch (houghScoreAtP) for p0 and a quarter of the other values. doc/performance.md quotes its
// runs:
//
//   ld_validate_search small 400    # 320x240 .. 1072x712, seed 12345
//   ld_validate_search large 300    # 1072x712 .. 1920x1080, seed 777
//   ld_validate_search huge 40      # 2560x1440 .. 3840x2160, seed 4242 (the sampled coarse
//                                   # pass's sparser samples of large images)
//
// One line per scene, then a summary; the exit code is 1 when any scene differs. Each line also
// gives the default search's time; with `time` after the count, only that search runs (no
// oracle, nothing compared): the total over a set weighs a change of the search's speed on a
// thousand-odd scenes instead of one benchmark's image.
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ld.hpp>
#include "improved_hough.hpp"  // houghScoreAtP, the reference
#include "synthetic_scene.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace {

using namespace cv;
using namespace cv::ld;

//! The scene and its edges; the crop keeps one corner (crop 1: a third of each side, 2: half).
struct Scene
{
    SyntheticSceneParams params;
    int crop = 0;
    int corner = 0;
};

enum Set { SMALL, LARGE, HUGE };

Scene drawScene(RNG& rng, int id, Set set)
{
    static const Size small[] = { Size(640, 480), Size(320, 240), Size(1072, 712), Size(800, 600), Size(480, 640) };
    static const Size big[] = { Size(1072, 712), Size(1280, 720), Size(1600, 1200), Size(1920, 1080), Size(720, 1280) };
    static const Size huge[] = { Size(2560, 1440), Size(3840, 2160), Size(3000, 2000), Size(2160, 3840), Size(2048, 1536) };
    const bool large = set != SMALL;
    Scene s;
    s.params.kind = rng.uniform(0, 3);
    s.params.size = (set == HUGE ? huge : large ? big : small)[rng.uniform(0, 5)];
    s.params.p = rng.uniform(0.0, 2.9);
    s.params.noiseSigma = rng.uniform(0.0, 3.0);
    s.params.jpegQuality = rng.uniform(0, 2) ? 0 : rng.uniform(60, 95);
    s.params.seed = (set == HUGE ? 9000 : large ? 5000 : 1000) + id;
    s.params.color = rng.uniform(0, 2) != 0;
    s.crop = rng.uniform(0, 3);
    s.corner = rng.uniform(0, 4);
    return s;
}

Mat render(const Scene& s)
{
    DivisionModel truth;
    const Mat full = renderDistortedScene(s.params, truth);
    if (s.crop == 0)
        return full;
    Mat sorted;
    cv::sort(full.reshape(1, 1), sorted, SORT_ASCENDING);
    Mat image(full.size(), full.type(), Scalar::all(sorted.at<uchar>(0, sorted.cols / 2)));
    const int w = s.crop == 1 ? full.cols / 3 : full.cols / 2, h = s.crop == 1 ? full.rows / 3 : full.rows / 2;
    const Rect keep((s.corner & 1) ? full.cols - w : 0, (s.corner & 2) ? full.rows - h : 0, w, h);
    full(keep).copyTo(image(keep));
    return image;
}

} // namespace

int main(int argc, char** argv)
{
    if (argc < 3 || argc > 4 ||
        (std::strcmp(argv[1], "small") != 0 && std::strcmp(argv[1], "large") != 0 && std::strcmp(argv[1], "huge") != 0) ||
        std::atoi(argv[2]) <= 0 || (argc == 4 && std::strcmp(argv[3], "time") != 0))
    {
        std::fprintf(stderr, "usage: ld_validate_search small|large|huge COUNT [time]\n");
        return 2;
    }
    const bool timeOnly = argc == 4;
    const Set set = std::strcmp(argv[1], "huge") == 0 ? HUGE : std::strcmp(argv[1], "large") == 0 ? LARGE : SMALL;
    const int count = std::atoi(argv[2]);
    RNG rng(set == HUGE ? 4242 : set == LARGE ? 777 : 12345);
    int differ = 0, noEdges = 0, scoredTotal = 0, compared = 0;
    double fastMsTotal = 0.0;
    for (int id = 0; id < count; ++id)
    {
        const Scene scene = drawScene(rng, id, set);
        const Mat image = render(scene);
        std::vector<Point2f> points;
        std::vector<float> orientations;
        detectOrientedEdges(image, points, orientations);
        if (points.empty())
        {
            std::printf("%d: no edges\n", id);
            ++noEdges;
            continue;
        }
        EstimationParams exhaustive, fast;
        exhaustive.fastSearch = false;
        fast.fastSearch = true;
        const int64 t0 = getTickCount();
        const HoughResult hf = houghDivisionLines(points, orientations, image.size(), fast);
        const double fastMs = (getTickCount() - t0) * 1000.0 / getTickFrequency();
        fastMsTotal += fastMs;
        if (timeOnly)
        {
            int scored = 0;
            for (double v : hf.scores)
                scored += !std::isnan(v);
            scoredTotal += scored;
            std::printf("%d: kind %d %dx%d p %.3f crop %d, %zu edge points: p0 %.1f, %d of %zu scored in %.1f ms\n", id,
                        scene.params.kind, scene.params.size.width, scene.params.size.height, scene.params.p, scene.crop,
                        points.size(), hf.p0, scored, hf.scores.size(), fastMs);
            std::fflush(stdout);
            continue;
        }
        const HoughResult he = houghDivisionLines(points, orientations, image.size(), exhaustive);
        bool sameLines = he.lines.size() == hf.lines.size();
        for (size_t k = 0; sameLines && k < he.lines.size(); ++k)
            sameLines = he.lines[k].angle == hf.lines[k].angle && he.lines[k].distance == hf.lines[k].distance &&
                        he.lines[k].votes == hf.lines[k].votes;
        int scored = 0;
        bool scratchEqual = true;
        for (size_t i = 0; i < hf.scores.size(); ++i)
        {
            if (std::isnan(hf.scores[i]))
                continue;
            ++scored;
            if ((int)(i % 4) != id % 4 && std::abs(he.pValues[i] - he.p0) > 1e-9)
                continue;
            std::vector<HoughLine> lines;
            const double s = houghScoreAtP(points, orientations, image.size(), he.pValues[i], exhaustive, lines);
            scratchEqual = scratchEqual && s == hf.scores[i] && s == he.scores[i];
            ++compared;
        }
        scoredTotal += scored;
        const bool ok = he.p0 == hf.p0 && sameLines && scratchEqual;
        differ += !ok;
        std::printf("%d: kind %d %dx%d p %.3f crop %d, %zu edge points: p0 %.1f (exhaustive %.1f), %s lines, %d of "
                    "%zu scored (%.1f ms), scores %s%s\n",
                    id, scene.params.kind, scene.params.size.width, scene.params.size.height, scene.params.p,
                    scene.crop, points.size(), hf.p0, he.p0, sameLines ? "same" : "DIFFERENT", scored,
                    hf.scores.size(), fastMs, scratchEqual ? "equal to votes from scratch" : "DIFFER from votes from scratch",
                    ok ? "" : "  <-- differs");
        std::fflush(stdout);
    }
    const int scenes = count - noEdges;
    if (timeOnly)
    {
        std::printf("%d scenes (%d without edges skipped): %.1f values of p scored on average; the default search "
                    "took %.0f ms in all\n",
                    scenes, noEdges, scenes > 0 ? (double)scoredTotal / scenes : 0.0, fastMsTotal);
        return 0;
    }
    std::printf("%d scenes (%d without edges skipped): %d differ from the exhaustive search; %.1f values of p "
                "scored on average; %d scores compared with votes from scratch; the default search took %.0f ms in all\n",
                scenes, noEdges, differ, scenes > 0 ? (double)scoredTotal / scenes : 0.0, compared, fastMsTotal);
    return differ ? 1 : 0;
}
