// ld_correct: corrects the radial lens distortion of photographs, from the photographs alone.
//
// The command-line contract (options, JSON keys, exit codes) is fixed by DESIGN.md; run
// `ld_correct --help` for it. This file only parses, reads, writes and reports: the method is
// cv::ld::estimateDivisionModel and cv::ld::undistortDivision.
#include "cli_options.hpp"
#include "cli_output.hpp"
#include "exif_metadata.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ld.hpp>
#include "synthetic_scene.hpp"  // --demo renders the test scene renderer's facade

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace {

using namespace cv;
using namespace ld_cli;

// Exit codes (also in --help).
enum ExitCode
{
    EXIT_OK = 0,
    EXIT_INPUT = 1,     // an input could not be read or an output written
    EXIT_USAGE = 2,     // bad command line or invalid parameter value
    EXIT_NO_LINES = 3,  // an image holds no usable straight line
    EXIT_UNRELIABLE = 4, // --require-reliable and the estimate was flagged unreliable (nothing written)
    EXIT_PROTECTED = 5   // an output was refused: it exists (no --overwrite), is an input, or is another input's
};

#ifndef LD_VERSION
#define LD_VERSION "0.1.0"
#endif
const char* kVersion = "ld_correct " LD_VERSION " (ld, IPOL 2014 one-parameter division model)";

struct Options
{
    std::vector<std::string> inputs;
    std::string output, json, edges, lines, scorePlot;
    std::string saveModel, applyModel, exportOpenCV;
    std::string exportLensfun, exportPto, exportFfmpeg, exportStmap; // other tools (doc/workflows.md)
    double alpha = -1.0;
    bool alphaGiven = false;
    double fov = ld::kDefaultFovDeg; // --fov: framing of a lens whose singular circle is in the frame
    bool fovGiven = false;
    bool demo = false, quiet = false, joint = false, requireReliable = false;
    bool folderInput = false; // an input was a folder: outputs go to folders as for several inputs
    int jobs = 0; // 0: as many images at once as OpenCV has threads
    Size applyModelSize; // --apply-model: the image size the model was made for (empty: not saved)
    // Batches (doc/workflows.md): where outputs go and how they are written.
    std::string suffix, format; // --suffix S (appended to the stem), --format EXT (of made names)
    bool suffixGiven = false, overwrite = false, recursive = false;
    int quality = -1; // --quality N: JPEG / WebP quality (-1: OpenCV's default)
    //! Per input: the folder below the -o folder it goes to (--recursive: its folder relative to
    //! the input folder it was found in), "" for the -o folder itself.
    std::vector<std::string> relDirs;
    // --camera-cache FILE: models keyed by camera (EXIF make, model, focal length) and image size.
    std::string cameraCache;
    int cachePhotos = 8; // --cache-photos N: photos of a new camera estimated jointly
    bool refreshCache = false;
    ld::EstimationParams params;
};

//! One numeric estimation parameter of the command line, bound to its field.
struct NumericOption
{
    const char* name;
    const char* help;
    std::function<void(double)> set;
    std::function<double(const ld::EstimationParams&)> get;
    bool integer;
};

std::vector<NumericOption> numericOptions(Options& o)
{
    // Every numeric parameter of the library's table (cv::ld::paramInfo), bound to its field.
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
    const ld::EstimationParams defaults;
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
        "  --model M           k1, k1-center or k1k2-center (models past k1 need Ceres)      (k1)\n"
        "  --exhaustive-search vote at every p of the grid (the paper's Algorithm 1) instead\n"
        "                      of the coarse-to-fine search, which finds the same p0 at under\n"
        "                      half the cost but leaves unvisited p out of --score-plot  (off)\n"
        "  --fast-search       the coarse-to-fine search of p (the default)\n"
        "  --pixel-edges       edge points at pixel centres (the paper) instead of sub-pixel (off)\n\n"
        "Exit codes: 0 success; 1 an input could not be read or an output written; 2 bad command\n"
        "line or parameter; 3 no lines found; 4 unreliable estimate with --require-reliable; 5 an\n"
        "output was refused (it exists and --overwrite was not given, it is an input, or two inputs\n"
        "would write it). With several inputs the others are still processed and the largest code\n"
        "is returned.\n");
}

using cli::usageError;

bool isDirectory(const std::string& path);
std::string extensionOf(const std::string& path);

/** Inputs with every folder replaced by the image files in it (by extension, sorted by name, not
recursive), so that a folder of photographs can be corrected with one command. */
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
                  { "k1k2-center", ld::MODEL_K1K2_CENTER } });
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
    if (o.joint && o.params.model != ld::MODEL_K1)
        usageError("--joint fits the one-parameter model only (--model k1)");
    return o;
}

bool isDirectory(const std::string& path)
{
    struct stat st;
    return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool fileExists(const std::string& path)
{
    struct stat st;
    return stat(path.c_str(), &st) == 0;
}

std::string stemOf(const std::string& path)
{
    const size_t slash = path.find_last_of('/');
    std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    const size_t dot = name.find_last_of('.');
    return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

std::string extensionOf(const std::string& path)
{
    const size_t slash = path.find_last_of('/');
    const size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
        return ".png";
    return path.substr(dot);
}

/** Where an output of kind @p suffix goes for input @p input: the path itself for one input, a
file in the folder @p path for several inputs, for a folder or a path ending with '/' (in its
subfolder @p relDir; writeImage creates the folders). */
std::string outputPath(const std::string& path, const std::string& input, const std::string& relDir,
                       const std::string& suffix, bool many, const std::string& ext)
{
    if (path.empty())
        return std::string();
    // One input and an existing folder: the output goes into it, named as for several inputs.
    if (!many && !isDirectory(path) && path.back() != '/')
        return path;
    std::string folder = path;
    while (folder.size() > 1 && folder.back() == '/')
        folder.pop_back();
    if (!relDir.empty())
        folder += "/" + relDir;
    return folder + "/" + stemOf(input) + suffix + ext;
}

//! The corrected image of input @p input: -o (a file or a folder), or beside the input with --suffix.
std::string mainOutputPath(const Options& o, const std::string& input, const std::string& relDir, bool many)
{
    const std::string ext = o.format.empty() ? extensionOf(input) : "." + o.format;
    if (o.output.empty())
    {
        if (!o.suffixGiven)
            return std::string();
        const std::filesystem::path parent = std::filesystem::path(input).parent_path();
        return (parent.empty() ? std::string() : parent.string() + "/") + stemOf(input) + o.suffix + ext;
    }
    return outputPath(o.output, input, relDir, o.suffix, many, ext);
}

//! An output refused to protect a file (exit code 5), with its JSON status.
struct OutputRefused : std::runtime_error
{
    OutputRefused(const std::string& status_, const std::string& message) : std::runtime_error(message), status(status_)
    {
    }
    std::string status;
};

//! (device, inode) of every input, to refuse an output that is one of them (whatever the path:
//! symbolic links, hard links, "./", a case-insensitive file system).
std::set<std::pair<dev_t, ino_t>>& inputFiles()
{
    static std::set<std::pair<dev_t, ino_t>> files;
    return files;
}

bool writeOverwrites = false; //!< --overwrite (or the demo, which rewrites its own files)

//! Throws OutputRefused when writing @p path would replace an input or (without --overwrite) a file.
void guardOutput(const std::string& path)
{
    struct stat st;
    if (stat(path.c_str(), &st) != 0)
        return;
    if (inputFiles().count({ st.st_dev, st.st_ino }))
        throw OutputRefused("output_is_input", "the output '" + path + "' is an input: refusing to overwrite it "
                                               "(choose another -o folder or a --suffix)");
    if (!writeOverwrites)
        throw OutputRefused("output_exists", "the output '" + path + "' exists (--overwrite replaces it)");
}

int writeQuality = -1; //!< --quality

void writeImage(const std::string& path, const Mat& image)
{
    guardOutput(path);
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent) && !std::filesystem::create_directories(parent, ec) &&
        !std::filesystem::is_directory(parent))
        throw std::runtime_error("cannot create the output folder '" + parent.string() + "': " + ec.message());
    std::string ext = extensionOf(path);
    for (char& ch : ext)
        ch = (char)std::tolower((unsigned char)ch);
    const bool jpeg = ext == ".jpg" || ext == ".jpeg" || ext == ".jpe", webp = ext == ".webp";
    std::vector<int> params;
    if (writeQuality > 0 && jpeg)
        params = { IMWRITE_JPEG_QUALITY, writeQuality };
    if (writeQuality > 0 && webp)
        params = { IMWRITE_WEBP_QUALITY, writeQuality };
    Mat out = image;
    // JPEG, WebP and BMP take 8 bits only: a 16-bit or float photo is written scaled to 8 bits.
    if ((jpeg || webp || ext == ".bmp") && out.depth() != CV_8U)
        out.convertTo(out, CV_8U, out.depth() == CV_16U ? 1.0 / 257.0 : (out.depth() == CV_32F ? 255.0 : 1.0));
    bool ok = false;
    try
    {
        ok = imwrite(path, out, params);
    }
    catch (const cv::Exception& e)
    {
        throw std::runtime_error("cannot write '" + path + "': " + e.err);
    }
    if (!ok)
        throw std::runtime_error("cannot write '" + path + "' (unknown extension, unwritable folder, or a format "
                                 "that does not take this image's depth/channels)");
}

//! Failure of one input, with the exit code it maps to.
struct InputFailure
{
    int code;
    std::string status;
    std::string message;
};

InputFailure failureOf(const cv::Exception& e)
{
    if (e.code == Error::StsObjectNotFound)
        return { EXIT_NO_LINES, "no_lines", e.err };
    if (e.code == Error::StsNotImplemented)
        return { EXIT_USAGE, "not_implemented", e.err };
    return { EXIT_INPUT, "invalid_image", e.err };
}

//! The message of an estimate refused by --require-reliable: its reasons.
std::string unreliableMessage(const ld::EstimationReport& report)
{
    std::string m = "unreliable estimate (p = " + format("%.4f", report.p) + "), nothing written:";
    for (const String& w : report.warnings)
        if (w.rfind("unreliable: ", 0) == 0)
            m += " " + w.substr(12) + ";";
    return m;
}

ld::DivisionModel readModel(const std::string& path, Size* imageSize = nullptr)
{
    FileStorage fs;
    try
    {
        fs.open(path, FileStorage::READ);
    }
    catch (const cv::Exception& e)
    {
        usageError("cannot read the model file '" + path + "': " + e.err);
    }
    if (!fs.isOpened())
        usageError("cannot open the model file '" + path + "'");
    ld::DivisionModel model;
    try
    {
        FileNode node = fs["model"];
        if (node.empty())
            usageError("the model file '" + path + "' has no 'model' entry (write one with --save-model)");
        node >> model;
        // ld_correct --save-model and ld_video --save-model write the size the model was made for.
        if (imageSize && !fs["image_width"].empty() && !fs["image_height"].empty())
        {
            *imageSize = Size((int)fs["image_width"], (int)fs["image_height"]);
            if (imageSize->width <= 0 || imageSize->height <= 0)
                usageError("the model file '" + path + "' has an invalid image size");
        }
    }
    catch (const cv::Exception& e)
    {
        usageError("the model file '" + path + "' is malformed: " + e.err);
    }
    return model;
}

//! The model file: the model (read back by --apply-model and the libraries), the image size it
//! was made for, and how far to trust it (doc/confidence.md), so that it travels with the model.
void saveModel(const std::string& path, const ld::DivisionModel& model, Size size, const ld::EstimationReport& report)
{
    FileStorage fs(path, FileStorage::WRITE);
    if (!fs.isOpened())
        throw std::runtime_error("cannot write the model file '" + path + "'");
    fs << "model" << model;
    fs << "image_width" << size.width << "image_height" << size.height;
    fs << "p" << model.pForImage(size);
    fs << "uncertainty" << "{" << "p_std" << report.pStd << "corner_px" << report.cornerStd << "}";
    fs << "reliable" << (int)report.reliable;
    fs << "warnings" << "[";
    for (const String& w : report.warnings)
        fs << w;
    fs << "]";
}

void exportOpenCV(const std::string& path, const ld::DivisionModel& model, Size size)
{
    FileStorage fs(path, FileStorage::WRITE);
    if (!fs.isOpened())
        throw std::runtime_error("cannot write '" + path + "'");
    ld::writeOpenCVExportWithFraming(fs, "rational", ld::exportRationalModel(model, size), model);
    ld::writeOpenCVExportWithFraming(fs, "fisheye", ld::exportFisheyeModel(model, size), model);
}

//! --export-lensfun, --export-pto, --export-ffmpeg, --export-stmap; each fit error on stderr.
void exportToolFiles(const Options& o, const ld::DivisionModel& model, Size size, const ExifInfo& exif,
                     const std::string& image)
{
    auto put = [&](const std::string& path, const std::string& text, const char* what, double maxErr, double rms) {
        std::ofstream f(path);
        f << text;
        if (!f)
            throw std::runtime_error("cannot write '" + path + "'");
        if (!o.quiet)
            std::fprintf(stderr, "%s: %s, fit error max %.3g px, RMS %.3g px\n", path.c_str(), what, maxErr, rms);
    };
    if (!o.exportLensfun.empty() || !o.exportPto.empty())
    {
        const ld::RadialPolynomialExport e = ld::exportPTLens(model, size);
        if (!o.exportLensfun.empty())
            put(o.exportLensfun, ld::lensfunXml(e, exif.make.empty() ? "ld" : exif.make,
                                                exif.model.empty() ? "ld camera" : exif.model, "ld lens",
                                                exif.focalLength > 0 ? exif.focalLength : 50.0),
                "lensfun ptlens", e.maxError, e.rmsError);
        if (!o.exportPto.empty())
            put(o.exportPto, ld::ptoProject(e, std::filesystem::path(image).filename().string()), "Hugin a, b, c",
                e.maxError, e.rmsError);
    }
    if (!o.exportFfmpeg.empty())
    {
        const ld::RadialPolynomialExport e = ld::exportFFmpegLensCorrection(model, size);
        put(o.exportFfmpeg, ld::ffmpegFilterString(e) + "\n", "ffmpeg lenscorrection", e.maxError, e.rmsError);
    }
    if (!o.exportStmap.empty())
    {
        Mat st;
        ld::makeSTMap(model, size, st, o.alpha);
        const double q = ld::writeSTMap(o.exportStmap, st, size);
        if (!o.quiet)
            std::fprintf(stderr, "%s: STMap, quantisation error max %.3g px\n", o.exportStmap.c_str(), q);
    }
}

//! Everything one input produced, for the JSON report and the summary.
struct InputResult
{
    std::string image;
    bool ok = false;
    InputFailure failure;
    Size size;
    int channels = 0;
    ld::DivisionModel model;
    ld::EstimationReport report;
    bool estimated = false;
    //! --joint: the estimate this input took part in (shared by every input of it).
    std::shared_ptr<const ld::JointEstimationReport> joint;
    //! --apply-model with a model saved for another size: that size (the model was rescaled).
    Size rescaledFrom;
    //! Where its corrected image goes ("" none) and the subfolder of the outputs (--recursive).
    std::string output, relDir;
    bool planFailed = false; //!< refused before reading (its output is protected): not processed
    ExifInfo exif; //!< the input's EXIF (with Exiv2), copied into a JPEG output
    //! --camera-cache: its key for this photo and what the cache did (hit, estimated, no_camera).
    std::string cacheKey, cacheStatus;
    int cachePhotos = 0; //!< photos the cached model was estimated from
    double readMs = 0, estimateMs = 0, undistortMs = 0, writeMs = 0, totalMs = 0;
};

double nowMs() { return (double)getTickCount() * 1000.0 / getTickFrequency(); }

/** The corrected image: framed by --alpha, or, for a lens whose singular circle lies inside the
frame (a circular fisheye: no border to frame by), to the field of view --fov. A --fov that does not
apply says so in @p notes. */
void correct(const Mat& image, Mat& corrected, const ld::DivisionModel& model, const Options& o,
             std::vector<String>& notes)
{
    const Size size = image.size();
    if (ld::singularRadius(model) <= ld::maxRadius(size, model.center))
    {
        Mat map1, map2;
        ld::initUndistortDivisionMapWithFraming(model, size, ld::getUndistortedFramingFov(model, size, o.fov), Size(),
                                                CV_32FC1, map1, map2);
        remap(image, corrected, map1, map2, INTER_LINEAR, BORDER_CONSTANT);
        return;
    }
    if (o.fovGiven)
        notes.push_back("--fov applies only to a lens whose singular circle lies inside the frame (a circular fisheye); "
                        "this image was framed by --alpha");
    ld::undistortDivision(image, corrected, model, o.alpha);
}

void processImage(const Options& o, const std::string& name, const Mat& image, bool many, InputResult& r,
                  const ld::DivisionModel* fixedModel)
{
    r.size = image.size();
    r.channels = image.channels();
    double t = nowMs();
    if (fixedModel)
    {
        r.model = *fixedModel;
        // A saved model knows its image size: carry it to this one (same aspect ratio) or refuse.
        if (!r.estimated && o.applyModelSize.area() > 0 && o.applyModelSize != image.size())
        {
            try
            {
                r.model = ld::rescaleDivisionModel(*fixedModel, o.applyModelSize, image.size());
                r.rescaledFrom = o.applyModelSize;
            }
            catch (const cv::Exception& e)
            {
                r.failure = { EXIT_INPUT, "size_mismatch", e.err };
                return;
            }
        }
    }
    else
    {
        r.estimated = true;
        try
        {
            r.model = ld::estimateDivisionModel(image, o.params, &r.report);
        }
        catch (const cv::Exception& e)
        {
            r.estimateMs = nowMs() - t;
            r.failure = failureOf(e);
            // Without lines there is nothing to draw, but the edges show why none were found.
            if (!o.edges.empty())
            {
                Mat edgeMap;
                std::vector<Point2f> pts;
                std::vector<float> ori;
                try
                {
                    ld::detectOrientedEdges(image, pts, ori, o.params.cannySigma, o.params.cannyLow, o.params.cannyHigh,
                                            edgeMap);
                    writeImage(outputPath(o.edges, name, r.relDir, "_edges", many, ".png"), edgeMap);
                }
                catch (const std::exception&)
                {
                    // The input itself is bad (the estimate said why); no edge picture then.
                }
            }
            return;
        }
        r.estimateMs = nowMs() - t;
        if (o.requireReliable && !r.report.reliable)
        {
            r.failure = { EXIT_UNRELIABLE, "unreliable", unreliableMessage(r.report) };
            return;
        }
    }

    const std::string out = r.output;
    if (!out.empty())
    {
        t = nowMs();
        Mat corrected;
        try
        {
            correct(image, corrected, r.model, o, r.report.warnings);
        }
        catch (const cv::Exception& e)
        {
            r.failure = { EXIT_INPUT, "invalid_model", e.err };
            return;
        }
        r.undistortMs = nowMs() - t;
        t = nowMs();
        writeImage(out, corrected);
        std::string ext = extensionOf(out);
        for (char& ch : ext)
            ch = (char)std::tolower((unsigned char)ch);
        if (ext == ".jpg" || ext == ".jpeg" || ext == ".jpe")
        {
            const std::string error = copyExif(r.exif, out, corrected.cols, corrected.rows);
            if (!error.empty())
            {
                r.failure = { EXIT_INPUT, "write_failed", error };
                return;
            }
        }
        r.writeMs += nowMs() - t;
    }
    if (r.estimated)
    {
        t = nowMs();
        if (!o.edges.empty())
        {
            Mat edgeMap;
            std::vector<Point2f> pts;
            std::vector<float> ori;
            ld::detectOrientedEdges(image, pts, ori, o.params.cannySigma, o.params.cannyLow, o.params.cannyHigh, edgeMap,
                                    o.params.subpixelEdges);
            writeImage(outputPath(o.edges, name, r.relDir, "_edges", many, ".png"), edgeMap);
        }
        if (!o.lines.empty())
            writeImage(outputPath(o.lines, name, r.relDir, "_lines", many, ".png"), drawLines(image, r.report));
        if (!o.scorePlot.empty())
            writeImage(outputPath(o.scorePlot, name, r.relDir, "_score", many, ".png"), drawScorePlot(r.report));
        r.writeMs += nowMs() - t;
    }
    r.ok = true;
}

//! The upright image of one stored with EXIF orientation @p o (1-8; others as 1).
Mat applyOrientation(const Mat& image, int o)
{
    Mat out;
    switch (o)
    {
    case 2: flip(image, out, 1); return out;
    case 3: rotate(image, out, ROTATE_180); return out;
    case 4: flip(image, out, 0); return out;
    case 5: transpose(image, out); return out;
    case 6: rotate(image, out, ROTATE_90_CLOCKWISE); return out;
    case 7: transpose(image, out); flip(out, out, -1); return out;
    case 8: rotate(image, out, ROTATE_90_COUNTERCLOCKWISE); return out;
    default: return image;
    }
}

//! Reads input @p path into @p image; false (and r.failure says why) when it cannot.
bool readInput(const std::string& path, InputResult& r, Mat& image)
{
    const double t0 = nowMs();
    r.image = path;
    if (!fileExists(path))
    {
        r.failure = { EXIT_INPUT, "unreadable", "no such file" };
        return false;
    }
    r.exif = readExif(path);
    std::string ext = extensionOf(path);
    for (char& ch : ext)
        ch = (char)std::tolower((unsigned char)ch);
    const bool jpeg = ext == ".jpg" || ext == ".jpeg" || ext == ".jpe";
    try
    {
        // IMREAD_UNCHANGED ignores the EXIF orientation; for a JPEG (no alpha to keep) these flags
        // keep its depth and colours and let OpenCV turn it upright. Other formats are turned here.
        image = imread(path, jpeg ? (IMREAD_ANYDEPTH | IMREAD_ANYCOLOR) : IMREAD_UNCHANGED);
        if (!jpeg && !image.empty())
            image = applyOrientation(image, r.exif.orientation);
    }
    catch (const cv::Exception& e)
    {
        r.failure = { EXIT_INPUT, "unreadable", "cannot decode the image: " + e.err };
        return false;
    }
    r.readMs = nowMs() - t0;
    if (image.empty())
    {
        r.failure = { EXIT_INPUT, "unreadable", "not an image OpenCV can read (or an empty file)" };
        return false;
    }
    return true;
}

//! processImage, with anything it throws turned into this input's failure.
void processReadImage(const Options& o, const std::string& path, const Mat& image, bool many, InputResult& r,
                      const ld::DivisionModel* fixedModel)
{
    const double t0 = nowMs();
    try
    {
        processImage(o, path, image, many, r, fixedModel);
    }
    catch (const OutputRefused& e)
    {
        r.ok = false;
        r.failure = { EXIT_PROTECTED, e.status, e.what() };
    }
    catch (const std::exception& e)
    {
        r.ok = false;
        r.failure = { EXIT_INPUT, "write_failed", e.what() };
    }
    r.totalMs = r.readMs + (nowMs() - t0);
}

void processInput(const Options& o, const std::string& path, bool many, InputResult& r,
                  const ld::DivisionModel* fixedModel)
{
    if (r.planFailed)
        return;
    Mat image;
    if (readInput(path, r, image))
        processReadImage(o, path, image, many, r, fixedModel);
}

/** "[k/N] name" on stderr, rewritten in place, while many inputs are processed, when stderr is a
terminal (a log file or a pipe gets only the summary lines). Safe to call from worker threads. */
class Progress
{
public:
    Progress(const Options& o, size_t total)
        : enabled_(!o.quiet && total > 1 && isatty(fileno(stderr))), total_(total)
    {
    }
    ~Progress() { clear(); }
    void stage(const std::string& what)
    {
        if (!enabled_)
            return;
        std::lock_guard<std::mutex> lock(mutex_);
        show(what);
    }
    void done(const std::string& name)
    {
        if (!enabled_)
            return;
        const size_t k = ++done_;
        std::lock_guard<std::mutex> lock(mutex_);
        show(format("[%zu/%zu] %s", k, total_, name.c_str()));
    }
    void clear()
    {
        if (!enabled_ || !shown_)
            return;
        std::lock_guard<std::mutex> lock(mutex_);
        std::fputs("\r\033[K", stderr);
        std::fflush(stderr);
        shown_ = false;
    }

private:
    void show(const std::string& text)
    {
        // One terminal line: a long path would wrap, and \r would then rewrite only its tail.
        std::string line = "ld_correct: " + text;
        if (line.size() > 79)
            line = line.substr(0, 76) + "...";
        std::fprintf(stderr, "\r\033[K%s", line.c_str());
        std::fflush(stderr);
        shown_ = true;
    }
    const bool enabled_;
    const size_t total_;
    std::atomic<size_t> done_{ 0 };
    std::mutex mutex_;
    bool shown_ = false;
};

/** Runs body(i) for every input, several at once unless --jobs 1. Each image's own estimate is
then sequential (OpenCV runs a nested parallel_for_ serially), which for many images is faster
than one image at a time with every core on it: the Hough stage does not scale to all cores. */
void forEachInput(const Options& o, size_t n, const std::function<void(size_t)>& body)
{
    if (n <= 1 || o.jobs == 1)
    {
        for (size_t i = 0; i < n; ++i)
            body(i);
        return;
    }
    const int threadsBefore = getNumThreads();
    if (o.jobs > 0)
        setNumThreads(o.jobs);
    parallel_for_(Range(0, (int)n), [&](const Range& range) {
        for (int i = range.start; i < range.end; ++i)
            body((size_t)i);
    }, (double)n);
    setNumThreads(threadsBefore);
}

bool jointEstimate(const Options& o, const std::vector<size_t>& used, const std::vector<Mat>& batch,
                   const std::vector<Mat>& images, bool many, std::vector<InputResult>& results, Progress& progress,
                   ld::DivisionModel* modelOut);

/** --joint: every readable input of the first one's size feeds one estimate; each is then
corrected with that model. Inputs of another size fail alone, as unreadable ones do. */
void processJoint(const Options& o, std::vector<InputResult>& results, Progress& progress)
{
    const size_t n = o.inputs.size();
    const bool many = n > 1 || o.folderInput;
    std::vector<Mat> images(n);
    progress.stage("reading the inputs");
    forEachInput(o, n, [&](size_t i) {
        if (!results[i].planFailed)
            readInput(o.inputs[i], results[i], images[i]);
    });
    std::vector<size_t> used;
    std::vector<Mat> batch;
    for (size_t i = 0; i < n; ++i)
    {
        if (images[i].empty())
            continue;
        if (!batch.empty() && images[i].size() != batch.front().size())
        {
            results[i].size = images[i].size();
            results[i].failure = { EXIT_INPUT, "size_mismatch",
                                   format("--joint needs images of one size: this one is %dx%d, %s is %dx%d",
                                          images[i].cols, images[i].rows, o.inputs[used.front()].c_str(),
                                          batch.front().cols, batch.front().rows) };
            continue;
        }
        used.push_back(i);
        batch.push_back(images[i]);
    }
    jointEstimate(o, used, batch, images, many, results, progress, nullptr);
}

/** One model from @p batch (the images of inputs @p used; @p images is indexed by input), then
each of them corrected with it. False (and their failures set) when the estimate failed. */
bool jointEstimate(const Options& o, const std::vector<size_t>& used, const std::vector<Mat>& batch,
                   const std::vector<Mat>& images, bool many, std::vector<InputResult>& results, Progress& progress,
                   ld::DivisionModel* modelOut)
{
    if (batch.empty())
        return false;
    progress.stage(format("estimating one model from %zu images", batch.size()));
    auto report = std::make_shared<ld::JointEstimationReport>();
    ld::DivisionModel model;
    const double t0 = nowMs();
    // The joint estimate failed (or was refused): every image of it fails the same way.
    auto failAll = [&](const InputFailure& f) {
        for (size_t i : used)
        {
            results[i].size = images[i].size();
            results[i].channels = images[i].channels();
            results[i].estimated = true;
            results[i].failure = f;
        }
        return false;
    };
    try
    {
        model = ld::estimateDivisionModelJoint(batch, o.params, report.get());
    }
    catch (const cv::Exception& e)
    {
        return failAll(failureOf(e));
    }
    const double estimateMs = nowMs() - t0;
    if (o.requireReliable && !report->joint.reliable)
        return failAll({ EXIT_UNRELIABLE, "unreliable", unreliableMessage(report->joint) });
    forEachInput(o, used.size(), [&](size_t k) {
        const size_t i = used[k];
        InputResult& r = results[i];
        r.estimated = true;
        r.joint = report;
        // The image's lines and E, with the joint estimate's p0 and score curve: the model
        // comes from that curve, so the score plot and the JSON show it.
        r.report = report->images[k];
        r.report.p0 = report->joint.p0;
        r.report.pValues = report->joint.pValues;
        r.report.houghScores = report->joint.houghScores;
        r.report.warnings = report->joint.warnings;
        r.report.newton = report->joint.newton;
        r.report.ceres = report->joint.ceres;
        r.report.refinedBy = report->joint.refinedBy;
        r.report.fittedModel = report->joint.fittedModel;
        r.report.pStd = report->joint.pStd;
        r.report.cornerStd = report->joint.cornerStd;
        r.report.evidence = report->joint.evidence;
        r.report.reliable = report->joint.reliable;
        r.report.timings.hough = report->joint.timings.hough;
        r.report.timings.association = report->joint.timings.association;
        r.report.timings.refine = report->joint.timings.refine;
        r.report.timings.total = report->joint.timings.total;
        r.estimateMs = estimateMs;
        processReadImage(o, o.inputs[i], images[i], many, r, &model);
        progress.done(o.inputs[i]);
    });
    if (modelOut)
        *modelOut = model;
    return true;
}

//! A camera of the cache: its model, for photos of this camera at this size.
struct CachedCamera
{
    std::string make, model;
    double focalLength = 0;
    Size size;
    ld::DivisionModel division;
    int photos = 0;
};

std::map<std::string, CachedCamera> loadCameraCache(const std::string& path)
{
    std::map<std::string, CachedCamera> cache;
    if (!fileExists(path))
        return cache;
    try
    {
        FileStorage fs(path, FileStorage::READ);
        if (!fs.isOpened())
            usageError("cannot read the camera cache '" + path + "'");
        for (const FileNode& n : fs["cameras"])
        {
            CachedCamera c;
            c.make = (std::string)n["make"];
            c.model = (std::string)n["model"];
            c.focalLength = (double)n["focal_length"];
            c.size = Size((int)n["image_width"], (int)n["image_height"]);
            c.photos = (int)n["photos"];
            n["division_model"] >> c.division;
            cache[(std::string)n["key"]] = c;
        }
    }
    catch (const cv::Exception& e)
    {
        usageError("the camera cache '" + path + "' is malformed: " + e.err);
    }
    return cache;
}

/** Writes the cache: entries of other runs read again just before (another process may have
added cameras since), this run's entries over them; written beside and renamed over the file, so
a reader never sees half a file. */
void saveCameraCache(const std::string& path, const std::map<std::string, CachedCamera>& mine,
                     const std::set<std::string>& estimatedHere)
{
    std::map<std::string, CachedCamera> all = loadCameraCache(path);
    for (const auto& [key, c] : mine)
        if (estimatedHere.count(key) || !all.count(key))
            all[key] = c;
    const std::filesystem::path target(path);
    const std::string tmp = (target.parent_path() / ("." + target.stem().string() + format(".%d", (int)getpid()) +
                                                     target.extension().string()))
                                .string();
    {
        FileStorage fs(tmp, FileStorage::WRITE);
        if (!fs.isOpened())
            throw std::runtime_error("cannot write the camera cache '" + path + "'");
        fs << "cameras" << "[";
        for (const auto& [key, c] : all)
        {
            fs << "{" << "key" << key << "make" << c.make << "model" << c.model << "focal_length" << c.focalLength
               << "image_width" << c.size.width << "image_height" << c.size.height << "photos" << c.photos;
            fs << "p" << c.division.pForImage(c.size);
            fs << "division_model" << c.division << "}";
        }
        fs << "]";
    }
    std::error_code ec;
    std::filesystem::rename(tmp, target, ec);
    if (ec)
        throw std::runtime_error("cannot write the camera cache '" + path + "': " + ec.message());
}

/** --camera-cache: each photo's camera (EXIF make, model, focal length) and size choose its model.
A camera in the cache is applied; a new one (or, with --refresh-cache, one of this run) waits for
its first --cache-photos photos, estimated jointly, whose model then corrects them and the rest.
Photos without a camera in their EXIF are estimated alone and not cached. */
void processCameraCache(const Options& o, bool many, std::vector<InputResult>& results, Progress& progress)
{
    std::map<std::string, CachedCamera> cache = loadCameraCache(o.cameraCache);
    std::set<std::string> estimatedHere;
    const size_t n = o.inputs.size();
    std::vector<Mat> images(n);
    std::map<std::string, std::vector<size_t>> pending;
    auto flush = [&](const std::string& key) {
        const std::vector<size_t> used = pending[key];
        pending.erase(key);
        std::vector<Mat> batch;
        for (size_t i : used)
            batch.push_back(images[i]);
        ld::DivisionModel model;
        if (jointEstimate(o, used, batch, images, many, results, progress, &model))
        {
            const InputResult& first = results[used.front()];
            CachedCamera c;
            c.make = first.exif.make;
            c.model = first.exif.model;
            c.focalLength = first.exif.focalLength;
            c.size = images[used.front()].size();
            c.division = model;
            c.photos = (int)used.size();
            cache[key] = c;
            estimatedHere.insert(key);
        }
        for (size_t i : used)
        {
            results[i].cacheStatus = "estimated";
            results[i].cachePhotos = (int)used.size();
            images[i].release();
        }
    };
    for (size_t i = 0; i < n; ++i)
    {
        InputResult& r = results[i];
        if (r.planFailed || !readInput(o.inputs[i], r, images[i]))
            continue;
        if (r.exif.make.empty() && r.exif.model.empty())
        {
            r.cacheStatus = "no_camera";
            processReadImage(o, o.inputs[i], images[i], many, r, nullptr);
            images[i].release();
            progress.done(o.inputs[i]);
            continue;
        }
        const std::string key = format("%s|%s|%gmm|%dx%d", r.exif.make.c_str(), r.exif.model.c_str(),
                                       r.exif.focalLength, images[i].cols, images[i].rows);
        r.cacheKey = key;
        auto hit = cache.find(key);
        if (hit != cache.end() && (!o.refreshCache || estimatedHere.count(key)))
        {
            r.cacheStatus = "hit";
            r.cachePhotos = hit->second.photos;
            processReadImage(o, o.inputs[i], images[i], many, r, &hit->second.division);
            images[i].release();
            progress.done(o.inputs[i]);
            continue;
        }
        pending[key].push_back(i);
        if ((int)pending[key].size() >= o.cachePhotos)
            flush(key);
    }
    while (!pending.empty())
        flush(pending.begin()->first);
    if (!estimatedHere.empty())
        saveCameraCache(o.cameraCache, cache, estimatedHere);
}

void writeResultJson(JsonWriter& j, const InputResult& r)
{
    j.beginObject();
    j.key("image").value(r.image);
    if (!r.ok)
    {
        j.key("error").value(r.failure.message);
        j.key("status").value(r.failure.status);
        if (r.size.area() > 0)
        {
            j.key("width").value(r.size.width);
            j.key("height").value(r.size.height);
        }
        if (r.estimated && r.report.numEdgePoints > 0)
            j.key("num_edge_points").value(r.report.numEdgePoints);
        j.endObject();
        return;
    }
    const ld::EstimationReport& rep = r.report;
    j.key("width").value(r.size.width);
    j.key("height").value(r.size.height);
    j.key("channels").value(r.channels);
    if (!r.cacheStatus.empty())
    {
        j.key("camera_cache").beginObject();
        j.key("status").value(r.cacheStatus);
        if (!r.cacheKey.empty())
            j.key("key").value(r.cacheKey);
        if (r.cachePhotos > 0)
            j.key("photos").value(r.cachePhotos);
        j.endObject();
    }
    if (r.exif.present)
    {
        j.key("exif").beginObject();
        j.key("make").value(r.exif.make);
        j.key("model").value(r.exif.model);
        j.key("focal_length").value(r.exif.focalLength);
        j.key("orientation").value(r.exif.orientation);
        j.endObject();
    }
    j.key("model").beginObject();
    j.key("k1").value(r.model.k1);
    j.key("k2").value(r.model.k2);
    j.key("cx").value(r.model.center.x);
    j.key("cy").value(r.model.center.y);
    j.key("p").value(r.model.pForImage(r.size)); // null for a lens with no p (kappa <= -1)
    {
        const double R = ld::maxRadius(r.size, r.model.center);
        j.key("kappa").value(r.model.k1 * R * R);
    }
    j.endObject();
    if (r.rescaledFrom.area() > 0)
        j.key("model_rescaled_from").beginArray().value(r.rescaledFrom.width).value(r.rescaledFrom.height).endArray();
    if (r.estimated)
    {
        if (r.joint)
        {
            const ld::EstimationReport& jr = r.joint->joint;
            j.key("joint").beginObject();
            j.key("num_images").value((int)r.joint->images.size());
            j.key("p0").value(jr.p0);
            j.key("error0").value(jr.error0);
            j.key("error").value(jr.error);
            j.key("num_lines").value(jr.numLines);
            j.key("num_points").value(jr.numPoints);
            j.key("num_edge_points").value(jr.numEdgePoints);
            j.endObject();
        }
        j.key("p0").value(rep.p0);
        j.key("error0").value(rep.error0);
        j.key("error").value(rep.error);
        j.key("num_lines").value(rep.numLines);
        j.key("num_points").value(rep.numPoints);
        j.key("num_edge_points").value(rep.numEdgePoints);
        j.key("refine").beginObject();
        auto refinement = [&](const char* name, const ld::RefinementResult& res) {
            j.key(name).beginObject();
            j.key("p").value(res.p);
            j.key("k1").value(res.model.k1);
            j.key("error").value(res.error);
            j.key("iterations").value(res.iterations);
            j.key("time_ms").value(res.timeMs);
            j.key("converged").value(res.converged);
            j.endObject();
        };
        // A refinement that ran made iterations (or converged at once); the other one is left at
        // its default. Which one produced the model is the report's refinedBy.
        const bool newtonRan = rep.newton.iterations > 0 || rep.newton.converged,
                   ceresRan = rep.ceres.iterations > 0 || rep.ceres.converged;
        if (newtonRan)
            refinement("newton", rep.newton);
        if (ceresRan)
            refinement("ceres", rep.ceres);
        if (newtonRan && ceresRan)
        {
            j.key("difference").beginObject();
            j.key("p").value(rep.ceres.p - rep.newton.p);
            j.key("error").value(rep.ceres.error - rep.newton.error);
            j.endObject();
        }
        j.endObject();
        j.key("refined_by").value(rep.refinedBy == ld::REFINE_CERES ? "ceres" : "newton");
        j.key("fitted_model").value(rep.fittedModel == ld::MODEL_K1 ? "k1"
                                    : rep.fittedModel == ld::MODEL_K1_CENTER ? "k1-center" : "k1k2-center");
        j.key("uncertainty").beginObject();
        j.key("p_std").value(rep.pStd);
        j.key("kappa_std").value(rep.kappaStd);
        j.key("corner_px").value(rep.cornerStd);
        j.endObject();
        // A circular fisheye: the image circle found and the disc the estimate used (p0 and the
        // Hough curve are p about its radius); null for other photos.
        if (rep.imageCircleRadius > 0)
        {
            j.key("image_circle").beginObject();
            j.key("radius").value(rep.imageCircleRadius);
            j.key("search_radius").value(rep.searchRadius);
            j.endObject();
        }
        else
            j.key("image_circle").value(std::numeric_limits<double>::quiet_NaN()); // null
        const ld::EstimationEvidence& ev = rep.evidence;
        j.key("evidence").beginObject();
        j.key("num_lines").value(rep.numLines);
        j.key("num_points").value(rep.numPoints);
        j.key("reach").value(ev.reach);
        j.key("line_agreement").value(ev.lineAgreement);
        j.key("line_spread_p").value(ev.lineSpreadP);
        j.key("peak_prominence").value(ev.peakProminence);
        j.key("p_searched").beginArray().value(ev.pSearchedMin).value(ev.pSearchedMax).endArray();
        j.key("at_range_end").value(ev.atRangeEnd);
        j.endObject();
        j.key("reliable").value(rep.reliable);
        j.key("warnings").beginArray();
        for (const String& w : rep.warnings)
            j.value(std::string(w));
        j.endArray();
        j.key("hough_scores").beginArray();
        for (size_t i = 0; i < rep.pValues.size(); ++i)
        {
            j.beginObject();
            j.key("p").value(rep.pValues[i]);
            j.key("score").value(rep.houghScores[i]);
            j.endObject();
        }
        j.endArray();
        j.key("lines").beginArray();
        for (const ld::DetectedLine& l : rep.lines)
        {
            j.beginObject();
            j.key("angle").value(l.line.angle);
            j.key("distance").value(l.line.distance);
            j.key("votes").value(l.line.votes);
            j.key("num_points").value((int)l.points.size());
            j.endObject();
        }
        j.endArray();
    }
    j.key("timings_ms").beginObject();
    j.key("read").value(r.readMs);
    j.key("edges").value(rep.timings.edges);
    j.key("hough").value(rep.timings.hough);
    j.key("association").value(rep.timings.association);
    j.key("refine").value(rep.timings.refine);
    j.key("estimate").value(r.estimateMs);
    j.key("undistort").value(r.undistortMs);
    j.key("write").value(r.writeMs);
    j.key("total").value(r.totalMs);
    j.endObject();
    j.endObject();
}

//! "p = ... +- ..." or, for a lens with no p (its singular circle inside the frame), its kappa.
std::string lensFigure(const ld::EstimationReport& rep)
{
    if (std::isfinite(rep.p))
        return cv::format("p = %.4f +- %.4f", rep.p, rep.pStd);
    return cv::format("kappa = %.4f +- %.4f (no p: the singular circle lies inside the frame)", rep.kappa, rep.kappaStd);
}

void printSummary(const InputResult& r)
{
    if (!r.ok)
    {
        std::fprintf(stderr, "ld_correct: %s: %s\n", r.image.c_str(), r.failure.message.c_str());
        return;
    }
    if (r.joint)
        std::fprintf(stderr, "%s: joint %s (p0 = %.2f) from %zu images, k1 = %.6g; this image: %d lines, %d points, "
                     "E = %.4g px^2\n",
                     r.image.c_str(), lensFigure(r.joint->joint).c_str(), r.report.p0, r.joint->images.size(), r.model.k1, r.report.numLines,
                     r.report.numPoints, r.report.error);
    else if (r.estimated)
        std::fprintf(stderr, "%s: %s (p0 = %.2f), k1 = %.6g, %d lines, %d points, E = %.4g px^2 (E(p0) = "
                     "%.4g), %.0f ms, %s\n",
                     r.image.c_str(), lensFigure(r.report).c_str(), r.report.p0, r.model.k1, r.report.numLines,
                     r.report.numPoints, r.report.error, r.report.error0, r.estimateMs,
                     r.report.reliable ? "reliable" : "UNRELIABLE (see the warnings)");
    else if (r.rescaledFrom.area() > 0)
        std::fprintf(stderr, "%s: corrected with the saved model (p = %.4f), rescaled from %dx%d to %dx%d\n",
                     r.image.c_str(), r.model.pForImage(r.size), r.rescaledFrom.width, r.rescaledFrom.height,
                     r.size.width, r.size.height);
    else
        std::fprintf(stderr, "%s: corrected with the saved model (p = %.4f)\n", r.image.c_str(), r.model.pForImage(r.size));
    for (const String& w : r.report.warnings)
        std::fprintf(stderr, "%s: warning: %s\n", r.image.c_str(), w.c_str());
}

/** Where every input's corrected image goes, checked before anything is read or written: an
output that is an input, that another input also writes, or that exists (without --overwrite) is
refused for that input (exit code 5) and the input is not processed. */
void planOutputs(const Options& o, bool many, std::vector<InputResult>& results)
{
    writeOverwrites = o.overwrite;
    writeQuality = o.quality;
    for (const std::string& input : o.inputs)
    {
        struct stat st;
        if (stat(input.c_str(), &st) == 0)
            inputFiles().insert({ st.st_dev, st.st_ino });
    }
    std::map<std::string, size_t> claimed; // normalised output path -> the input that writes it
    for (size_t i = 0; i < o.inputs.size(); ++i)
    {
        InputResult& r = results[i];
        r.image = o.inputs[i];
        r.relDir = i < o.relDirs.size() ? o.relDirs[i] : std::string();
        r.output = mainOutputPath(o, o.inputs[i], r.relDir, many);
        if (r.output.empty())
            continue;
        std::error_code ec;
        std::string key = std::filesystem::weakly_canonical(r.output, ec).string();
        if (ec)
            key = std::filesystem::absolute(r.output).lexically_normal().string();
        auto earlier = claimed.find(key);
        try
        {
            if (earlier != claimed.end())
                throw OutputRefused("output_collision", "the output '" + r.output + "' is also the output of '" +
                                                            o.inputs[earlier->second] +
                                                            "' (use --recursive to keep the folders apart, or --suffix)");
            claimed[key] = i;
            guardOutput(r.output);
        }
        catch (const OutputRefused& e)
        {
            r.failure = { EXIT_PROTECTED, e.status, e.what() };
            r.planFailed = true;
        }
    }
}

} // namespace

int main(int argc, char** argv)
{
    Options o = parseCommandLine(argc, argv);
    std::vector<InputResult> results;
    ld::DivisionModel fixed;
    const ld::DivisionModel* fixedModel = nullptr;
    if (!o.applyModel.empty())
    {
        fixed = readModel(o.applyModel, &o.applyModelSize);
        fixedModel = &fixed;
    }

    if (o.demo)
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
        writeOverwrites = true; // the demo rewrites its own files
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
        results.push_back(r);
        if (r.ok && !o.quiet)
            std::fprintf(stderr, "demo: wrote %s (estimated p = %.4f, error %.4f)\n", o.output.c_str(), r.report.p,
                         r.report.p - sp.p);
    }
    else
    {
        const bool many = o.inputs.size() > 1 || o.folderInput;
        results.resize(o.inputs.size());
        planOutputs(o, many, results);
        Progress progress(o, o.inputs.size());
        if (!o.cameraCache.empty())
        {
            try
            {
                processCameraCache(o, many, results, progress);
            }
            catch (const std::exception& e)
            {
                std::fprintf(stderr, "ld_correct: %s\n", e.what());
                return EXIT_INPUT;
            }
        }
        else if (o.joint)
            processJoint(o, results, progress);
        else
            forEachInput(o, o.inputs.size(), [&](size_t i) {
                processInput(o, o.inputs[i], many, results[i], fixedModel);
                progress.done(o.inputs[i]);
            });
        progress.clear();
    }

    int exitCode = EXIT_OK;
    for (const InputResult& r : results)
    {
        if (!r.ok)
            exitCode = std::max(exitCode, r.failure.code);
        if (!o.quiet || !r.ok)
            printSummary(r);
    }

    const bool exportTools = !o.exportLensfun.empty() || !o.exportPto.empty() || !o.exportFfmpeg.empty() ||
                             !o.exportStmap.empty();
    if (!o.saveModel.empty() || !o.exportOpenCV.empty() || exportTools)
    {
        const InputResult* first = nullptr;
        for (const InputResult& r : results)
            if (r.ok && r.estimated)
            {
                first = &r;
                break;
            }
        if (!first)
        {
            std::fprintf(stderr, "ld_correct: no model to save: no input was estimated successfully\n");
            exitCode = std::max(exitCode, (int)EXIT_INPUT);
        }
        else
        {
            try
            {
                if (!o.saveModel.empty())
                    saveModel(o.saveModel, first->model, first->size, first->report);
                if (!o.exportOpenCV.empty())
                    exportOpenCV(o.exportOpenCV, first->model, first->size);
                if (exportTools)
                    exportToolFiles(o, first->model, first->size, first->exif, first->image);
            }
            catch (const cv::Exception& e)
            {   // the library's message, without OpenCV's source location
                std::fprintf(stderr, "ld_correct: cannot export the model: %s\n", e.err.c_str());
                exitCode = std::max(exitCode, (int)EXIT_INPUT);
            }
            catch (const std::exception& e)
            {
                std::fprintf(stderr, "ld_correct: %s\n", e.what());
                exitCode = std::max(exitCode, (int)EXIT_INPUT);
            }
        }
    }

    if (!o.json.empty())
    {
        JsonWriter j;
        const bool array = results.size() > 1;
        if (array)
            j.beginArray();
        for (const InputResult& r : results)
            writeResultJson(j, r);
        if (array)
            j.endArray();
        const std::string text = j.str() + "\n";
        if (o.json == "-")
            std::fwrite(text.data(), 1, text.size(), stdout);
        else
        {
            std::ofstream f(o.json);
            f << text;
            if (!f)
            {
                std::fprintf(stderr, "ld_correct: cannot write the JSON report '%s'\n", o.json.c_str());
                exitCode = std::max(exitCode, (int)EXIT_INPUT);
            }
        }
    }
    return exitCode;
}
