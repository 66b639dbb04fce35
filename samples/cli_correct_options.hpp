// ld_correct's command line as the rest of the program sees it: the Options it was parsed into,
// the exit codes, and the numeric estimation options bound to the library's parameter table (the
// usage text and the parser both walk them). Parsing is in cli_correct_options.cpp, the usage
// text in cli_correct_usage.cpp.
#ifndef LD_SAMPLES_CLI_CORRECT_OPTIONS_HPP
#define LD_SAMPLES_CLI_CORRECT_OPTIONS_HPP

#include <opencv2/core.hpp>
#include <opencv2/ld.hpp>

#include <functional>
#include <string>
#include <vector>

namespace ld_cli {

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

//! What --version prints.
extern const char* const kVersion;

struct Options
{
    std::vector<std::string> inputs;
    std::string output, json, edges, lines, scorePlot;
    std::string saveModel, applyModel, exportOpenCV;
    std::string exportLensfun, exportPto, exportFfmpeg, exportStmap; // other tools (doc/workflows.md)
    double alpha = -1.0;
    bool alphaGiven = false;
    double fov = cv::ld::kDefaultFovDeg; // --fov: framing of a lens whose singular circle is in the frame
    bool fovGiven = false;
    bool demo = false, quiet = false, joint = false, requireReliable = false;
    bool folderInput = false; // an input was a folder: outputs go to folders as for several inputs
    int jobs = 0; // 0: as many images at once as OpenCV has threads
    cv::Size applyModelSize; // --apply-model: the image size the model was made for (empty: not saved)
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
    cv::ld::EstimationParams params;
};

//! One numeric estimation parameter of the command line, bound to its field.
struct NumericOption
{
    const char* name;
    const char* help;
    std::function<void(double)> set;
    std::function<double(const cv::ld::EstimationParams&)> get;
    bool integer;
};

//! Every numeric parameter of the library's table (cv::ld::paramInfo), bound to its field in @p o.
std::vector<NumericOption> numericOptions(Options& o);

//! The --help text (the numeric parameters' defaults from @p o's table).
void printHelp(Options& o);

/** The command line as Options, folders given as inputs expanded to their images; a bad command
line is a usage error (exit code 2). */
Options parseCommandLine(int argc, char** argv);

} // namespace ld_cli

#endif
