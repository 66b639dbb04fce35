// ld_correct --help: the usage text, apart from the parser so that each reads on its own. The
// numeric estimation parameters come from the library's table (numericOptions), with their defaults.
#include "cli_correct_options.hpp"

#include <cstdio>
#include <cstring>

namespace ld_cli {

void printHelp(Options& o)
{
    std::printf(
        "Usage: ld_correct INPUT [INPUT...] [-o OUTPUT] [--json PATH|-] [--edges PATH] [--lines PATH]\n"
        "                  [--score-plot PATH] [estimation parameters]\n"
        "       ld_correct --joint INPUT [INPUT...] [-o FOLDER] [...]\n"
        "       ld_correct --apply-model FILE INPUT [INPUT...] [-o FOLDER]\n"
        "       ld_correct --demo [-o OUTPUT] [...]\n\n"
        "Estimates the radial lens distortion of each photograph from its distorted straight lines\n"
        "(one-parameter division model, Aleman-Flores et al., IPOL 2014) and writes the corrected image.\n"
        "With several inputs, OUTPUT and the --edges/--lines/--score-plot paths name folders.\n\n"
        "Outputs:\n"
        "  -o, --output PATH     corrected image (format from the extension); a folder with several inputs\n"
        "                        or when it ends with '/' (created as needed)\n"
        "  --suffix S            output names: the input's name + S (e.g. _fixed); without -o the outputs\n"
        "                        go beside the inputs\n"
        "  --format EXT          format of the outputs ld_correct names (jpg, png, tif, webp, ...; default:\n"
        "                        the input's)\n"
        "  --quality N           JPEG / WebP quality, 1-100 (OpenCV's default: 95)\n"
        "  --overwrite           replace existing outputs (default: refuse them, exit code 5)\n"
        "  --recursive           folders given as inputs are walked recursively; the outputs keep the\n"
        "                        same relative layout under the -o folder\n"
        "  --json PATH|-         report as JSON (one object per input, an array for several; - = stdout)\n"
        "  --edges PATH          the Canny edges of stage 1\n"
        "  --lines PATH          the detected lines, each in its own colour, over the image\n"
        "  --score-plot PATH     the Hough score for every p (the paper's Figure 1) as a PNG plot\n"
        "                        (every p with --exhaustive-search; else the values searched)\n"
        "  --alpha A             framing of the corrected image: -1 keeps the model's own coordinates\n"
        "                        (default), 0 keeps only valid pixels, 1 keeps every input pixel\n"
        "  --fov DEG             a circular fisheye (the model's singular circle inside the frame: no p,\n"
        "                        kappa <= -1) is corrected inside that circle and framed to this field of\n"
        "                        view across the output's diagonal, in (0, 180) degrees (default 120)\n"
        "  --save-model FILE     write the estimated model (cv::FileStorage: .yml, .json, .xml)\n"
        "  --apply-model FILE    correct every input with a saved model, no estimation\n"
        "  --export-opencv FILE  write OpenCV camera matrix + rational and fisheye coefficients with their fit error\n"
        "                        and the new camera matrices of --alpha 0 and 1\n"
        "  --export-lensfun FILE lensfun database XML (ptlens a, b, c), --export-pto FILE Hugin project (a, b, c),\n"
        "  --export-ffmpeg FILE  ffmpeg lenscorrection filter string, --export-stmap FILE STMap (.exr, .tif, .png)\n"
        "  --joint               one model from all the inputs together (same camera, same size), then\n"
        "                        every input corrected with it\n"
        "  --camera-cache FILE   reuse one model per camera (EXIF make, model, focal length) and image size,\n"
        "                        kept in FILE (.json/.yml); a new camera's first photos are estimated jointly\n"
        "  --cache-photos N      photos of a new camera estimated jointly for the cache (8)\n"
        "  --refresh-cache       estimate again the cameras of this run (the others are kept)\n"
        "  --jobs N              images processed at once (default: one per CPU; 1: one after the other)\n"
        "  --demo                render a distorted synthetic facade and correct it (no input needed)\n"
        "  --quiet               no summary line on stderr (and no progress line on a terminal)\n"
        "  --require-reliable    an estimate flagged unreliable (see its warnings) writes no output\n"
        "                        and exits with code 4\n\n"
        "Estimation parameters (defaults are the paper's Tables 2 and 3):\n");
    const cv::ld::EstimationParams defaults;
    for (const NumericOption& n : numericOptions(o))
    {
        char def[64];
        std::snprintf(def, sizeof def, n.integer ? "%.0f" : "%g", n.get(defaults));
        if (std::strlen(n.name) > 17)
            std::printf("  --%s\n%22s%-52s (%s)\n", n.name, "", n.help, def);
        else
            std::printf("  --%-17s %-52s (%s)\n", n.name, n.help, def);
    }
    std::printf(
        "  --refine M          refinement: newton (Algorithm 2), ceres, or both (cross-check)   (newton)\n"
        "  --model M           k1, k1-center, k1k2-center or k1k2 (k1 and k2 about the image\n"
        "                      centre); models past k1 need Ceres                          (k1)\n"
        "  --exhaustive-search vote at every p of the grid (the paper's Algorithm 1) instead\n"
        "                      of the coarse-to-fine search, which finds the same p0 at under\n"
        "                      half the cost but leaves unvisited p out of --score-plot  (off)\n"
        "  --fast-search       the coarse-to-fine search of p (the default)\n"
        "  --pixel-edges       edge points at pixel centres (the paper) instead of sub-pixel (off)\n"
        "  --full-resolution   estimate at the photo's own size; by default a photo whose\n"
        "                      diagonal exceeds 1621 px is estimated halved (2, 4, ... times),\n"
        "                      the size the method's pixel constants are for, and the model\n"
        "                      and report come back in its pixels                         (off)\n"
        "  --one-parameter     with --model k1, the one-parameter model for every lens; by\n"
        "                      default a strong barrel lens (kappa <= -0.4) is also fitted with\n"
        "                      k2 and the centre, and any other lens with k2, kept where the\n"
        "                      lines determine them and predict held-out lines (photos)\n"
        "                      better (Ceres)                                              (off)\n\n"
        "Exit codes: 0 success; 1 an input could not be read or an output written; 2 bad command\n"
        "line or parameter; 3 no lines found; 4 unreliable estimate with --require-reliable; 5 an\n"
        "output was refused (it exists and --overwrite was not given, it is an input, or two inputs\n"
        "would write it). With several inputs the others are still processed and the largest code\n"
        "is returned.\n");
}

} // namespace ld_cli
