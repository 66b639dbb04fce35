// ld_make_relensed_set: a calibrated set seen through another lens (relens.hpp), written as a new
// set in the shared/data/realgt format for ld_eval_real.
#include "cli_options.hpp"
#include "relens.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace {

#ifndef LD_VERSION
#define LD_VERSION "0.1.0"
#endif

const char* kUsage =
    "usage: ld_make_relensed_set SRC_DIR OUT_DIR [--k1 K] [--k2 K] [--fov DEG] [--limit N]\n"
    "\n"
    "Remaps every used photo of the realgt set SRC_DIR, through its calibrated truth, into a pinhole\n"
    "camera whose radial distortion is x_d = x_u (1 + k1 r^2 + k2 r^4) (OpenCV's k1, k2, normalised\n"
    "coordinates; k1 < 0 is barrel, k1 > 0 pincushion, both 0 a lens without distortion), at the\n"
    "same image size, and writes the photos (PNG) and the new truth (gt.json) to OUT_DIR, where\n"
    "none of those files may exist yet. The content is straight to the source calibration's\n"
    "accuracy.\n"
    "\n"
    "  --k1 K, --k2 K  the new lens's coefficients (default 0)\n"
    "  --fov DEG       its field of view across the diagonal, in (0, 179) (default: the widest the\n"
    "                  source covers)\n"
    "  --limit N       the first N used photos only\n"
    "\n"
    "Exit codes: 0 done, 1 a set could not be read or written, 2 bad command line or a lens the\n"
    "source cannot show.\n";

} // namespace

int main(int argc, char** argv)
{
    using namespace ld_realgt;
    std::string srcDir, outDir;
    TargetLens lens;
    int limit = 0;
    cli::Arguments args(argc, argv, "ld_make_relensed_set", "ld_make_relensed_set " LD_VERSION,
                        [] { std::fputs(kUsage, stdout); });
    while (args.next())
    {
        if (args.positional())
        {
            if (srcDir.empty())
                srcDir = args.arg();
            else if (outDir.empty())
                outDir = args.arg();
            else
                cli::usageError("one source and one output folder, got a third: '" + args.arg() + "'");
            continue;
        }
        const std::string& name = args.name();
        if (name == "k1")
            lens.k1 = args.number(cli::Number::Finite);
        else if (name == "k2")
            lens.k2 = args.number(cli::Number::Finite);
        else if (name == "fov")
        {
            lens.diagonalFovDeg = args.number(cli::Number::Finite);
            if (!(lens.diagonalFovDeg > 0 && lens.diagonalFovDeg < 179))
                cli::usageError("--fov must be in (0, 179) degrees");
        }
        else if (name == "limit")
            limit = args.integerBetween(1, 1000000);
        else
            args.unknown();
    }
    if (outDir.empty())
        cli::usageError("a source and an output folder are needed");

    TruthSet source;
    try
    {
        source = TruthSet::load(srcDir);
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "ld_make_relensed_set: %s\n", e.what());
        return 1;
    }
    Relensing r;
    try
    {
        r = relens(source, lens);
    }
    catch (const std::invalid_argument& e)
    {
        std::fprintf(stderr, "ld_make_relensed_set: %s\n", e.what());
        return 2;
    }
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(outDir, ec);
    if (fs::exists(fs::path(outDir) / "gt.json"))
    {
        std::fprintf(stderr, "ld_make_relensed_set: %s already holds a gt.json: choose an empty folder\n",
                     outDir.c_str());
        return 1;
    }
    // The photos to write; nothing in OUT_DIR is replaced: a name taken refuses the run before
    // anything is written.
    std::vector<Photo> chosen;
    for (const Photo& p : r.truth.photos)
        if (p.used && (!limit || (int)chosen.size() < limit))
            chosen.push_back(p);
    for (const Photo& p : chosen)
    {
        const fs::path out = fs::path(outDir) / (fs::path(p.file).stem().string() + ".png");
        if (fs::exists(out))
        {
            std::fprintf(stderr, "ld_make_relensed_set: %s exists already: choose an empty folder\n",
                         out.string().c_str());
            return 1;
        }
    }
    std::vector<Photo> written;
    for (const Photo& p : chosen)
    {
        const std::string in = srcDir + "/" + p.file;
        const cv::Mat photo = cv::imread(in, cv::IMREAD_UNCHANGED);
        if (photo.empty())
        {
            std::fprintf(stderr, "ld_make_relensed_set: %s cannot be read\n", in.c_str());
            return 1;
        }
        Photo q = p;
        q.file = fs::path(p.file).stem().string() + ".png";
        const std::string out = (fs::path(outDir) / q.file).string();
        try
        {
            if (!cv::imwrite(out, relensPhoto(r, photo)))
                throw std::runtime_error("not written");
        }
        catch (const std::exception& e)
        {
            std::fprintf(stderr, "ld_make_relensed_set: %s cannot be written (%s)\n", out.c_str(), e.what());
            return 1;
        }
        written.push_back(std::move(q));
    }
    r.truth.photos = written;
    const std::string description =
        cv::format("%s seen through a pinhole lens with k1 %g, k2 %g, %.1f degrees across the diagonal",
                   source.name.c_str(), lens.k1, lens.k2, r.diagonalFovDeg);
    try
    {
        writeTruth(r.truth, (fs::path(outDir) / "gt.json").string(), description);
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "ld_make_relensed_set: %s\n", e.what());
        return 1;
    }
    std::printf("%s: %d photos, focal %.1f px, %.1f degrees across the diagonal, truth covered to %.0f %% of "
                "the corner radius\n",
                outDir.c_str(), (int)written.size(), r.truth.K(0, 0), r.diagonalFovDeg,
                100 * r.truth.coverageFraction);
    return 0;
}
