// ld_correct's command line read into Options: every option, its checks and the combinations that
// are refused (usage errors, exit code 2), and the folders given as inputs walked for their images.
#include "cli_correct_options.hpp"
#include "cli_options.hpp"
#include "cli_paths.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>

namespace ld_cli {

#ifndef LD_VERSION
#define LD_VERSION "0.1.0"
#endif
const char* const kVersion = "ld_correct " LD_VERSION " (ld, IPOL 2014 one-parameter division model)";

using namespace cv;
using cli::usageError;

std::vector<NumericOption> numericOptions(Options& o)
{
    std::vector<NumericOption> out;
    for (size_t i = 0; i < ld::paramCount(); ++i)
    {
        const ld::ParamInfo& info = ld::paramInfo(i);
        if (info.type == ld::PARAM_TYPE_DOUBLE || info.type == ld::PARAM_TYPE_INT)
            out.push_back({ info.flag, info.help, [&o, i](double v) { ld::setParam(o.params, i, v); },
                            [i](const ld::EstimationParams& q) { return ld::getParam(q, i); },
                            info.type == ld::PARAM_TYPE_INT });
    }
    return out;
}

namespace {

/** Inputs with every folder replaced by the image files in it (by extension, sorted by name; its
subfolders too with --recursive, their paths in @p relDirs), so that a folder of photographs can be
corrected with one command. */
std::vector<std::string> expandFolders(const std::vector<std::string>& inputs, bool& anyFolder, bool recursive,
                                       std::vector<std::string>& relDirs)
{
    static const char* const kImageExtensions[] = { ".png", ".jpg", ".jpeg", ".jpe", ".tif", ".tiff", ".bmp",
                                                    ".dib", ".webp", ".pgm", ".ppm", ".pbm", ".pnm", ".pxm",
                                                    ".pfm", ".exr", ".hdr", ".pic", ".jp2", ".sr", ".ras" };
    std::vector<std::string> out;
    for (const std::string& input : inputs)
    {
        if (!isDirectory(input))
        {
            out.push_back(input);
            relDirs.push_back(std::string());
            continue;
        }
        anyFolder = true;
        std::vector<std::string> found;
        std::error_code ec;
        auto consider = [&](const std::filesystem::directory_entry& entry) {
            std::error_code fileEc;
            if (!entry.is_regular_file(fileEc))
                return;
            std::string ext = entry.path().extension().string();
            for (char& ch : ext)
                ch = (char)std::tolower((unsigned char)ch);
            for (const char* known : kImageExtensions)
                if (ext == known)
                {
                    found.push_back(entry.path().string());
                    break;
                }
        };
        if (recursive)
            for (const auto& entry : std::filesystem::recursive_directory_iterator(
                     input, std::filesystem::directory_options::skip_permission_denied, ec))
                consider(entry);
        else
            for (const auto& entry : std::filesystem::directory_iterator(input, ec))
                consider(entry);
        if (ec)
            usageError("cannot list the folder '" + input + "': " + ec.message());
        if (found.empty())
            usageError("the folder '" + input + "' holds no image file (.png, .jpg, .tif, ...)");
        std::sort(found.begin(), found.end());
        for (const std::string& f : found)
        {
            out.push_back(f);
            const std::filesystem::path rel = std::filesystem::path(f).lexically_relative(input).parent_path();
            relDirs.push_back(rel.empty() || rel == "." ? std::string() : rel.string());
        }
    }
    return out;
}

} // namespace

Options parseCommandLine(int argc, char** argv)
{
    Options o;
    std::vector<NumericOption> numeric = numericOptions(o);
    std::map<std::string, std::string*> paths = {
        { "output", &o.output }, { "json", &o.json }, { "edges", &o.edges }, { "lines", &o.lines },
        { "score-plot", &o.scorePlot }, { "save-model", &o.saveModel }, { "apply-model", &o.applyModel },
        { "export-opencv", &o.exportOpenCV }, { "export-lensfun", &o.exportLensfun }, { "export-pto", &o.exportPto },
        { "export-ffmpeg", &o.exportFfmpeg }, { "export-stmap", &o.exportStmap },
    };
    cli::Arguments args(argc, argv, "ld_correct", kVersion, [&o]() { printHelp(o); });
    while (args.next())
    {
        if (args.positional())
        {
            o.inputs.push_back(args.arg());
            continue;
        }
        const std::string& name = args.name();
        if (name == "demo") { o.demo = true; continue; }
        if (name == "quiet") { o.quiet = true; continue; }
        if (name == "joint") { o.joint = true; continue; }
        if (name == "require-reliable") { o.requireReliable = true; continue; }
        if (name == "overwrite") { o.overwrite = true; continue; }
        if (name == "refresh-cache") { o.refreshCache = true; continue; }
        if (name == "camera-cache") { o.cameraCache = args.value(); continue; }
        if (name == "cache-photos") { o.cachePhotos = args.integerBetween(1, 1000); continue; }
        if (name == "recursive") { o.recursive = true; continue; }
        if (name == "suffix")
        {
            o.suffix = args.value();
            o.suffixGiven = true;
            if (o.suffix.find('/') != std::string::npos)
                usageError("--suffix cannot hold a '/'");
            continue;
        }
        if (name == "format")
        {
            o.format = args.value();
            if (!o.format.empty() && o.format[0] == '.')
                o.format = o.format.substr(1);
            for (char& ch : o.format)
                ch = (char)std::tolower((unsigned char)ch);
            if (o.format.empty() || o.format.find_first_of("/.") != std::string::npos ||
                !haveImageWriter("x." + o.format))
                usageError("--format: OpenCV cannot write '" + o.format + "' images (jpg, png, tif, webp, bmp, ...)");
            continue;
        }
        if (name == "quality") { o.quality = args.integerBetween(1, 100); continue; }
        if (name == "jobs") { o.jobs = args.integerBetween(1, 1024); continue; }
        if (name == "fast-search") { o.params.fastSearch = true; continue; }
        if (name == "exhaustive-search") { o.params.fastSearch = false; continue; }
        if (name == "pixel-edges") { o.params.subpixelEdges = false; continue; }
        if (name == "full-resolution") { o.params.reduceLargeImages = false; continue; }
        if (name == "one-parameter") { o.params.extendStrongLenses = false; continue; }
        if (name == "fov")
        {
            o.fov = args.number();
            o.fovGiven = true;
            if (!(o.fov > 0.0 && o.fov < 180.0))
                usageError("--fov must be in (0, 180) degrees");
            continue;
        }
        if (name == "alpha")
        {
            o.alpha = args.number();
            o.alphaGiven = true;
            if (!(o.alpha <= 1.0) || !std::isfinite(o.alpha))
                usageError("--alpha must be negative (model framing) or in [0, 1]");
            continue;
        }
        if (name == "refine")
        {
            o.params.refineMethod = args.choice<int>(
                { { "newton", ld::REFINE_NEWTON }, { "ceres", ld::REFINE_CERES }, { "both", ld::REFINE_BOTH } });
            continue;
        }
        if (name == "model")
        {
            o.params.model = args.choice<int>(
                { { "k1", ld::MODEL_K1 }, { "k1-center", ld::MODEL_K1_CENTER },
                  { "k1k2-center", ld::MODEL_K1K2_CENTER }, { "k1k2", ld::MODEL_K1K2 } });
            continue;
        }
        auto path = paths.find(name);
        if (path != paths.end())
        {
            *path->second = args.nonEmptyValue("path");
            continue;
        }
        bool known = false;
        for (const NumericOption& n : numeric)
            if (name == n.name)
            {
                n.set(args.number(n.integer ? cli::Number::Integer : cli::Number::Real));
                known = true;
                break;
            }
        if (!known)
            args.unknown();
    }
    o.inputs = expandFolders(o.inputs, o.folderInput, o.recursive, o.relDirs);
    if (o.inputs.empty() && !o.demo)
        usageError("no input image");
    try
    {
        o.params.validate();
    }
    catch (const cv::Exception& e)
    {
        usageError(e.err);
    }
    if (o.suffixGiven && o.output.empty() && o.suffix.empty())
        usageError("--suffix '' without -o would write every output over its input");
    if (!o.format.empty() && !o.output.empty() && o.inputs.size() == 1 && !o.folderInput && !isDirectory(o.output) &&
        o.output.back() != '/' && extensionOf(o.output) != "." + o.format)
        usageError("--format " + o.format + " and the output name '" + o.output + "' disagree");
    if (!o.cameraCache.empty() && (o.joint || !o.applyModel.empty()))
        usageError("--camera-cache chooses the model of each photo itself: not with --joint or --apply-model");
    if (o.cameraCache.empty() && o.refreshCache)
        usageError("--refresh-cache needs --camera-cache FILE");
    if (!o.applyModel.empty() && (!o.saveModel.empty()))
        usageError("--apply-model and --save-model cannot be combined");
    if (o.joint && !o.applyModel.empty())
        usageError("--joint estimates a model, --apply-model uses a saved one: choose one");
    return o;
}

} // namespace ld_cli
