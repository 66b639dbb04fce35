// ld_perf_scene: writes the rendered scene the benchmarks use (ld_perf::scene) at any size, so that
// run_benchmarks.sh can measure the peak memory of ld_correct on it with /usr/bin/time.
//
//   ld_perf_scene WIDTHxHEIGHT OUT.png|OUT.pgm
#include "opencv2/ld.hpp"
#include "synthetic_scene.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cstdio>

int main(int argc, char** argv)
{
    int w = 0, h = 0;
    if (argc != 3 || std::sscanf(argv[1], "%dx%d", &w, &h) != 2)
    {
        std::fprintf(stderr, "usage: ld_perf_scene WIDTHxHEIGHT OUT.png|OUT.pgm\n");
        return 2;
    }
    // The parameters of ld_perf::scene (bench/perf_common.cpp).
    const cv::ld::SyntheticSceneParams sp(cv::ld::SCENE_FACADE, cv::Size(w, h), 1.23, 2.0, 7);
    cv::ld::DivisionModel truth;
    try
    {
        const cv::Mat image = cv::ld::renderDistortedScene(sp, truth);
        if (!cv::imwrite(argv[2], image))
        {
            std::fprintf(stderr, "ld_perf_scene: cannot write %s\n", argv[2]);
            return 1;
        }
    }
    catch (const cv::Exception& e)
    {
        std::fprintf(stderr, "ld_perf_scene: %s\n", e.what());
        return 1;
    }
    return 0;
}
