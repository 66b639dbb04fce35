// ld_make_relensed_set: a calibrated set seen through another lens (relens.hpp), written as a new
// set in the shared/data/realgt format for ld_eval_real.
#include "relens.hpp"

#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace {

const char* kUsage =
    "usage: ld_make_relensed_set SRC_DIR OUT_DIR [--k1 K] [--k2 K] [--fov DEG] [--limit N]\n"
    "\n"
    "Remaps every used photo of the realgt set SRC_DIR, through its calibrated truth, into a pinhole\n"
    "camera whose radial distortion is x_d = x_u (1 + k1 r^2 + k2 r^4) (OpenCV's k1, k2, normalised\n"
    "coordinates; k1 < 0 is barrel, k1 > 0 pincushion, both 0 a lens without distortion), at the\n"
    "same image size, and writes the photos (PNG) and the new truth (gt.json) to OUT_DIR, which must\n"
    "not hold a gt.json already. The content is straight to the source calibration's accuracy.\n"
    "\n"
    "  --k1 K, --k2 K  the new lens's coefficients (default 0)\n"
    "  --fov DEG       its field of view across the diagonal (default: the widest the source covers)\n"
    "  --limit N       the first N used photos only\n"
    "\n"
    "Exit codes: 0 done, 1 a set could not be read or written, 2 bad command line or a lens the\n"
    "source cannot show.\n";

double number(const std::string& option, const std::string& v)
{
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end || !std::isfinite(x))
        throw std::invalid_argument(option + " needs a number, got '" + v + "'");
    return x;
}

} // namespace

int main(int argc, char** argv)
{
    using namespace ld_realgt;
    std::string srcDir, outDir;
    TargetLens lens;
    int limit = 0;
    try
    {
        for (int i = 1; i < argc; ++i)
        {
            const std::string a = argv[i];
            auto value = [&]() -> std::string {
                if (i + 1 >= argc)
                    throw std::invalid_argument(a + " needs a value");
                return argv[++i];
            };
            if (a == "-h" || a == "--help")
            {
                std::fputs(kUsage, stdout);
                return 0;
            }
            else if (a == "--k1")
                lens.k1 = number(a, value());
            else if (a == "--k2")
                lens.k2 = number(a, value());
            else if (a == "--fov")
            {
                lens.diagonalFovDeg = number(a, value());
                if (!(lens.diagonalFovDeg > 0 && lens.diagonalFovDeg < 179))
                    throw std::invalid_argument("--fov must be in (0, 179) degrees");
            }
            else if (a == "--limit")
            {
                const double n = number(a, value());
                if (n < 1 || n != std::floor(n))
                    throw std::invalid_argument("--limit must be a positive integer");
                limit = (int)n;
            }
            else if (!a.empty() && a[0] == '-')
                throw std::invalid_argument("unknown option " + a);
            else if (srcDir.empty())
                srcDir = a;
            else if (outDir.empty())
                outDir = a;
            else
                throw std::invalid_argument("one source and one output folder, got a third: " + a);
        }
        if (outDir.empty())
            throw std::invalid_argument("a source and an output folder are needed");
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "ld_make_relensed_set: %s\n%s", e.what(), kUsage);
        return 2;
    }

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
    std::vector<Photo> written;
    for (const Photo& p : r.truth.photos)
    {
        if (!p.used || (limit && (int)written.size() >= limit))
            continue;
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
