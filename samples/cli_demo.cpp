// ld_correct --demo (see cli_demo.hpp).
#include "cli_demo.hpp"
#include "cli_image_writer.hpp"
#include "cli_process_image.hpp"
#include "synthetic_scene.hpp" // the test scene renderer's facade

#include <cstdio>

namespace ld_cli {

using namespace cv;

InputResult runDemo(Options& o, const ld::DivisionModel* fixedModel)
{
    // A facade seen through a strong wide-angle lens, with p off the Hough grid.
    ld::SyntheticSceneParams sp;
    sp.kind = ld::SCENE_FACADE;
    sp.size = Size(1280, 720);
    sp.p = 1.25;
    sp.noiseSigma = 2.0;
    sp.color = true;
    ld::DivisionModel truth;
    const Mat distorted = ld::renderDistortedScene(sp, truth);
    if (o.output.empty())
        o.output = "demo_corrected.png";
    if (!o.alphaGiven)
        o.alpha = 0.0; // frame the valid pixels: the demo should show the whole straightened facade
    const std::string distortedPath = "demo_distorted.png";
    setOverwrite(true); // the demo rewrites its own files
    writeImage(distortedPath, distorted);
    if (!o.quiet)
        std::fprintf(stderr, "demo: rendered %s (1280x720 facade, true p = %.4f, k1 = %.6g)\n", distortedPath.c_str(),
                     sp.p, truth.k1);
    InputResult r;
    r.image = distortedPath;
    r.output = o.output;
    const double t0 = nowMs();
    try
    {
        processImage(o, distortedPath, distorted, false, r, fixedModel);
    }
    catch (const std::exception& e)
    {
        r.failure = { EXIT_INPUT, "write_failed", e.what() };
    }
    r.totalMs = nowMs() - t0;
    if (r.ok && !o.quiet)
        std::fprintf(stderr, "demo: wrote %s (estimated p = %.4f, error %.4f)\n", o.output.c_str(), r.report.p,
                     r.report.p - sp.p);
    return r;
}

} // namespace ld_cli
