// ld_video: corrects the radial lens distortion of a video. One model is estimated from a few
// frames together (cv::ld::estimateDivisionModelJoint: a single frame may hold few lines, the
// camera is the same in all of them), the undistortion maps are made once, and every frame goes
// through cv::remap with them.
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ld.hpp>
#include "cli_model_text.hpp"
#include "cli_options.hpp"
#include "synthetic_scene.hpp"  // --demo renders the test scene renderer's facades
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#ifndef LD_VERSION
#define LD_VERSION "0.1.0"
#endif

namespace {

using namespace cv;

const char* kVersion = "ld_video " LD_VERSION " (ld, IPOL 2014 one-parameter division model)";

// The same exit codes as ld_correct.
enum ExitCode
{
    EXIT_OK = 0,
    EXIT_INPUT = 1,
    EXIT_USAGE = 2,
    EXIT_NO_LINES = 3
};

struct Options
{
    std::string input, output, json, saveModel, applyModel, fourcc;
    int samples = 8;
    double alpha = -1.0;
    double fov = ld::kDefaultFovDeg; //!< framing of a circular fisheye (singular circle in the frame)
    bool demo = false, quiet = false;
};

void printHelp()
{
    std::printf(
        "Usage: ld_video INPUT -o OUTPUT [--samples N] [--alpha A] [--save-model FILE] [--json PATH|-]\n"
        "       ld_video INPUT -o OUTPUT --apply-model FILE [--alpha A]\n"
        "       ld_video --demo [-o OUTPUT]\n\n"
        "Estimates one division model from N frames spread over the video (jointly: the lines of all of\n"
        "them), then corrects every frame with maps made once, and writes the corrected video.\n\n"
        "  -o, --output PATH     corrected video (.avi: Motion JPEG; other containers as OpenCV's backends allow)\n"
        "  --samples N           frames the model is estimated from, evenly spaced (8)\n"
        "  --alpha A             framing: -1 the model's own coordinates (default), 0 only valid pixels,\n"
        "                        1 every input pixel (see ld_correct --help)\n"
        "  --fov DEG             a circular fisheye (no p: its singular circle inside the frame) is framed\n"
        "                        to this field of view across the diagonal, in (0, 180) degrees (120)\n"
        "  --apply-model FILE    correct with a saved model (ld_correct --save-model), no estimation\n"
        "  --save-model FILE     write the estimated model (cv::FileStorage: .yml, .json, .xml)\n"
        "  --fourcc CODE         codec of the output, 4 characters (MJPG for .avi, mp4v otherwise)\n"
        "  --json PATH|-         a report: frames, sampled frames, model, p0, E, lines, timings\n"
        "  --demo                write demo_distorted.avi (synthetic facades through a p = 0.9 lens, 48\n"
        "                        frames) and correct it into demo_corrected.avi (or OUTPUT)\n"
        "  --quiet               no summary on stderr (and no progress line on a terminal)\n"
        "  --version             the version of ld_video\n\n"
        "OpenCV's own messages and its video back-ends' (FFmpeg, GStreamer) are kept out of ld's unless\n"
        "OPENCV_LOG_LEVEL is set (e.g. OPENCV_LOG_LEVEL=INFO; OPENCV_FFMPEG_LOGLEVEL for FFmpeg alone).\n\n"
        "Exit codes: 0 success; 1 the video could not be read or written; 2 bad command line; 3 no lines\n"
        "found in the sampled frames.\n");
}

using cli::fail;
using cli::usageError;

Options parseCommandLine(int argc, char** argv)
{
    Options o;
    cli::Arguments args(argc, argv, "ld_video", kVersion, printHelp);
    while (args.next())
    {
        if (args.positional())
        {
            if (!o.input.empty())
                usageError("one input video only (got '" + o.input + "' and '" + args.arg() + "')");
            o.input = args.arg();
            continue;
        }
        const std::string& name = args.name();
        if (name == "demo") o.demo = true;
        else if (name == "quiet") o.quiet = true;
        else if (name == "output") o.output = args.nonEmptyValue();
        else if (name == "json") o.json = args.nonEmptyValue();
        else if (name == "save-model") o.saveModel = args.nonEmptyValue();
        else if (name == "apply-model") o.applyModel = args.nonEmptyValue();
        else if (name == "fourcc")
        {
            o.fourcc = args.nonEmptyValue();
            if (o.fourcc.size() != 4)
                usageError("--fourcc expects 4 characters, got '" + o.fourcc + "'");
        }
        else if (name == "samples")
        {
            const double v = cli::parseNumber(name, args.nonEmptyValue(), cli::Number::Finite);
            if (v != std::floor(v) || v < 1 || v > 1000)
                usageError("--samples must be an integer from 1 to 1000");
            o.samples = (int)v;
        }
        else if (name == "fov")
        {
            o.fov = cli::parseNumber(name, args.nonEmptyValue(), cli::Number::Finite);
            if (!(o.fov > 0.0 && o.fov < 180.0))
                usageError("--fov must be in (0, 180) degrees");
        }
        else if (name == "alpha")
        {
            o.alpha = cli::parseNumber(name, args.nonEmptyValue(), cli::Number::Finite);
            if (!(o.alpha <= 1.0))
                usageError("--alpha must be negative (model framing) or in [0, 1]");
        }
        else
            args.unknown();
    }
    if (o.demo)
    {
        if (!o.input.empty())
            usageError("--demo makes its own input");
        if (o.output.empty())
            o.output = "demo_corrected.avi";
    }
    else if (o.input.empty())
        usageError("no input video");
    if (o.output.empty())
        usageError("no output: -o OUTPUT");
    if (!o.applyModel.empty() && !o.saveModel.empty())
        usageError("--apply-model and --save-model cannot be combined");
    return o;
}

double nowMs() { return (double)getTickCount() * 1000.0 / getTickFrequency(); }

int fourccFor(const Options& o)
{
    std::string code = o.fourcc;
    if (code.empty())
    {
        const size_t dot = o.output.find_last_of('.');
        std::string ext = dot == std::string::npos ? "" : o.output.substr(dot);
        for (char& ch : ext)
            ch = (char)std::tolower((unsigned char)ch);
        // Motion JPEG in AVI needs no external codec: OpenCV writes it itself.
        code = ext == ".avi" ? "MJPG" : "mp4v";
    }
    return VideoWriter::fourcc(code[0], code[1], code[2], code[3]);
}

//! The frame a video writer takes: 8-bit, 1 or 3 channels.
Mat toWritable(const Mat& frame)
{
    Mat out = frame;
    if (out.depth() != CV_8U)
    {
        const double scale = out.depth() == CV_16U ? 1.0 / 257.0 : (out.depth() == CV_32F ? 255.0 : 1.0);
        out.convertTo(out, CV_8U, scale);
    }
    if (out.channels() == 4)
        cvtColor(out, out, COLOR_BGRA2BGR);
    return out;
}

/** A synthetic clip of one camera: four different facades through the same lens, 12 frames
each (a slide show: moving the picture itself would move the distortion centre with it). */
void writeDemoVideo(const std::string& path, double p, bool quiet)
{
    const Size size(640, 360);
    VideoWriter writer(path, VideoWriter::fourcc('M', 'J', 'P', 'G'), 12.0, size, true);
    if (!writer.isOpened())
        fail(EXIT_INPUT, "cannot write the demo video '" + path + "'");
    for (int scene = 0; scene < 4; ++scene)
    {
        ld::SyntheticSceneParams sp;
        sp.kind = scene == 2 ? ld::SCENE_CHECKERBOARD : ld::SCENE_FACADE;
        sp.size = size;
        sp.p = p;
        sp.seed = 1 + scene;
        sp.noiseSigma = 1.5;
        sp.color = true;
        ld::DivisionModel truth;
        const Mat frame = ld::renderDistortedScene(sp, truth);
        for (int k = 0; k < 12; ++k)
            writer.write(frame);
    }
    if (!quiet)
        std::fprintf(stderr, "demo: wrote %s (48 frames 640x360, true p = %.2f)\n", path.c_str(), p);
}

ld::DivisionModel readModel(const std::string& path, Size& imageSize)
{
    ld::DivisionModel model;
    try
    {
        FileStorage fs(path, FileStorage::READ);
        if (!fs.isOpened())
            usageError("cannot open the model file '" + path + "'");
        const FileNode node = fs["model"];
        if (node.empty())
            usageError("the model file '" + path + "' has no 'model' entry (write one with --save-model)");
        node >> model;
        if (!fs["image_width"].empty() && !fs["image_height"].empty())
            imageSize = Size((int)fs["image_width"], (int)fs["image_height"]);
    }
    catch (const cv::Exception& e)
    {
        usageError("the model file '" + path + "' is malformed: " + e.err);
    }
    return model;
}

std::string jsonString(const std::string& s)
{
    std::string out = "\"";
    for (char ch : s)
    {
        if (ch == '"' || ch == '\\')
            out += '\\';
        if ((unsigned char)ch < 0x20)
        {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", (unsigned char)ch);
            out += buf;
            continue;
        }
        out += ch;
    }
    return out + "\"";
}

std::string jsonNumber(double v)
{
    if (!std::isfinite(v))
        return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

/** While it lives, OpenCV's logger is silent (unless the user set OPENCV_LOG_LEVEL): opening a
file tries every video back-end in turn, and each one that cannot open it logs an error of its
own (GStreamer's assertion, CAP_IMAGES' "can't find starting number") before ld says what is
wrong in one line. */
struct QuietBackends
{
    QuietBackends()
        : userLevel_(std::getenv("OPENCV_LOG_LEVEL") != nullptr), before_(utils::logging::getLogLevel())
    {
        if (!userLevel_)
            utils::logging::setLogLevel(utils::logging::LOG_LEVEL_SILENT);
    }
    ~QuietBackends()
    {
        if (!userLevel_)
            utils::logging::setLogLevel(before_);
    }
    const bool userLevel_;
    const utils::logging::LogLevel before_;
};

/** Fails, before any estimate, with what is wrong when the output video cannot be written: its
folder is missing or not writable, it is the input, or no back-end writes this container/codec
(tried with a real writer of the input's size, then removed). */
void checkOutputWritable(const Options& o, Size size, double fps)
{
    namespace fs = std::filesystem;
    const fs::path out(o.output), parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
    std::error_code ec;
    if (!fs::exists(parent, ec))
        fail(EXIT_INPUT, "cannot write the video '" + o.output + "': the folder '" + parent.string() + "' does not exist");
    if (!fs::is_directory(parent, ec))
        fail(EXIT_INPUT, "cannot write the video '" + o.output + "': '" + parent.string() + "' is not a folder");
    if (access(parent.c_str(), W_OK) != 0)
        fail(EXIT_INPUT, "cannot write the video '" + o.output + "': the folder '" + parent.string() + "' is not writable");
    if (fs::exists(out, ec) && fs::equivalent(out, fs::path(o.input), ec))
        fail(EXIT_INPUT, "the output '" + o.output + "' is the input video: refusing to overwrite it");
    if (fs::is_directory(out, ec))
        fail(EXIT_INPUT, "cannot write the video '" + o.output + "': it is a folder");
    const bool existed = fs::exists(out, ec);
    if (existed && access(o.output.c_str(), W_OK) != 0)
        fail(EXIT_INPUT, "cannot write the video '" + o.output + "': the file is not writable");
    if (existed)
        return; // a writer would truncate it now; the folder and the file are writable
    VideoWriter probe;
    {
        QuietBackends quiet;
        probe.open(o.output, fourccFor(o), fps, size.area() > 0 ? size : Size(640, 480), true);
    }
    const bool ok = probe.isOpened();
    probe.release();
    fs::remove(out, ec);
    if (!ok)
        fail(EXIT_INPUT, "cannot write the video '" + o.output + "': no OpenCV video back-end writes this container "
                         "and codec (use .avi, which OpenCV writes itself as Motion JPEG, or --fourcc)");
}

} // namespace

int main(int argc, char** argv)
{
    // OpenCV's video back-ends (FFmpeg, GStreamer) report through OpenCV's logger: keep their
    // warnings out of ld's messages unless the user asked for them.
    if (!std::getenv("OPENCV_LOG_LEVEL"))
    {
        utils::logging::setLogLevel(utils::logging::LOG_LEVEL_ERROR);
        // FFmpeg prints its own lines ("[png @ 0x...] Invalid PNG signature") unless OpenCV's
        // FFmpeg back-end is told a level before it starts: quiet (AV_LOG_QUIET), ld says what failed.
        if (!std::getenv("OPENCV_FFMPEG_LOGLEVEL") && !std::getenv("OPENCV_FFMPEG_DEBUG"))
            setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
    }
    Options o = parseCommandLine(argc, argv);
    const double tStart = nowMs();
    if (o.demo)
    {
        o.input = "demo_distorted.avi";
        writeDemoVideo(o.input, 0.9, o.quiet);
    }
    const bool tty = !o.quiet && isatty(fileno(stderr));

    // Pass 1: the frame count, and the sampled frames. Read in order rather than by seeking:
    // not every backend seeks to an exact frame.
    VideoCapture capture;
    {
        QuietBackends quiet;
        capture.open(o.input);
    }
    if (!capture.isOpened())
        fail(EXIT_INPUT, "cannot open the video '" + o.input + "'");
    const double fps = capture.get(CAP_PROP_FPS) > 0 ? capture.get(CAP_PROP_FPS) : 25.0;
    const int announced = (int)capture.get(CAP_PROP_FRAME_COUNT);
    checkOutputWritable(o, Size((int)capture.get(CAP_PROP_FRAME_WIDTH), (int)capture.get(CAP_PROP_FRAME_HEIGHT)), fps);
    std::vector<Mat> samples;
    std::vector<int> sampledIndices;
    ld::DivisionModel model;
    ld::JointEstimationReport report;
    int frames = 0;
    Size size;
    if (o.applyModel.empty())
    {
        // Evenly spaced over the announced length; a backend that cannot tell the length gets
        // the first frames.
        std::vector<int> wanted;
        const int count = announced > 0 ? announced : o.samples;
        for (int k = 0; k < o.samples; ++k)
            wanted.push_back((int)std::floor((k + 0.5) * count / o.samples));
        Mat frame;
        for (int i = 0; capture.read(frame); ++i)
        {
            if (size.area() == 0)
                size = frame.size();
            if (std::find(wanted.begin(), wanted.end(), i) != wanted.end() && samples.size() < (size_t)o.samples)
            {
                samples.push_back(frame.clone());
                sampledIndices.push_back(i);
            }
            ++frames;
        }
        if (frames == 0)
            fail(EXIT_INPUT, "the video '" + o.input + "' has no frame OpenCV can decode");
        if (samples.empty()) // the announced length was wrong: take the first frame
        {
            capture.open(o.input);
            capture.read(frame);
            samples.push_back(frame.clone());
            sampledIndices.push_back(0);
        }
        if (tty)
            std::fprintf(stderr, "\r\033[Kld_video: estimating from %zu frames...", samples.size());
        const double t = nowMs();
        try
        {
            model = ld::estimateDivisionModelJoint(samples, ld::EstimationParams(), &report);
        }
        catch (const cv::Exception& e)
        {
            if (tty)
                std::fputs("\r\033[K", stderr);
            fail(e.code == Error::StsObjectNotFound ? EXIT_NO_LINES : EXIT_INPUT, e.err);
        }
        report.joint.timings.total = nowMs() - t;
        samples.clear();
        capture.open(o.input);
    }
    Size modelSize; // --apply-model: the size the saved model was made for, when it says
    if (!o.applyModel.empty())
        model = readModel(o.applyModel, modelSize);
    const double estimateMs = o.applyModel.empty() ? report.joint.timings.total : 0.0;

    // Pass 2: maps once, then remap every frame.
    Mat frame;
    if (!capture.isOpened() || !capture.read(frame))
        fail(EXIT_INPUT, "cannot read the video '" + o.input + "'");
    size = frame.size();
    Size rescaledFrom;
    if (modelSize.area() > 0 && modelSize != size)
    {
        try
        {
            model = ld::rescaleDivisionModel(model, modelSize, size);
            rescaledFrom = modelSize;
        }
        catch (const cv::Exception& e)
        {
            fail(EXIT_INPUT, "the model file '" + o.applyModel + "' does not fit this video: " + e.err);
        }
    }
    double t = nowMs();
    Mat map1, map2;
    try
    {
        // A circular fisheye has no border to frame by: --fov frames it.
        ld::initUndistortDivisionMap(model, size, CV_16SC2, map1, map2, o.alpha, Size(), o.fov);
    }
    catch (const cv::Exception& e)
    {
        fail(EXIT_INPUT, "the model cannot correct this video: " + e.err);
    }
    const double mapsMs = nowMs() - t;

    VideoWriter writer;
    Mat corrected;
    int written = 0;
    t = nowMs();
    do
    {
        remap(frame, corrected, map1, map2, INTER_LINEAR, BORDER_CONSTANT);
        corrected = toWritable(corrected);
        if (!writer.isOpened())
        {
            writer.open(o.output, fourccFor(o), fps, corrected.size(), corrected.channels() == 3);
            if (!writer.isOpened())
                fail(EXIT_INPUT, "cannot write the video '" + o.output + "' (codec or container not available)");
        }
        writer.write(corrected);
        ++written;
        if (tty && written % 10 == 0)
        {
            if (announced > 0)
                std::fprintf(stderr, "\r\033[Kld_video: frame %d/%d", written, announced);
            else
                std::fprintf(stderr, "\r\033[Kld_video: frame %d", written);
            std::fflush(stderr);
        }
    } while (capture.read(frame));
    writer.release();
    const double correctMs = nowMs() - t;
    if (tty)
        std::fputs("\r\033[K", stderr);

    int exitCode = EXIT_OK;
    const double p = model.pForImage(size);
    if (!o.quiet)
    {
        if (o.applyModel.empty())
            std::fprintf(stderr, "%s: %s%s (p0 = %.2f) from %zu frames, %d lines, %s; %d frames corrected "
                                 "into %s (%.1f ms per frame)\n",
                         o.input.c_str(),
                         (std::isfinite(p) ? format("p = %.4f +- %.4f", p, report.joint.pStd)
                                           : format("kappa = %.4f +- %.4f (no p: a circular fisheye)",
                                                    report.joint.kappa, report.joint.kappaStd))
                             .c_str(),
                         report.joint.fittedModel == ld::MODEL_K1
                             ? ""
                             : (", " + ld_cli::modelFigure(model, report.joint.fittedModel)).c_str(),
                         report.joint.p0, report.images.size(),
                         report.joint.numLines, report.joint.reliable ? "reliable" : "UNRELIABLE (see the warnings)",
                         written, o.output.c_str(), correctMs / std::max(1, written));
        else
            std::fprintf(stderr, "%s: corrected %d frames with the saved model (p = %.4f%s) into %s\n", o.input.c_str(),
                         written, p,
                         rescaledFrom.area() > 0
                             ? format(", rescaled from %dx%d", rescaledFrom.width, rescaledFrom.height).c_str()
                             : "",
                         o.output.c_str());
        for (const String& w : report.joint.warnings)
            std::fprintf(stderr, "%s: warning: %s\n", o.input.c_str(), w.c_str());
    }
    if (!o.saveModel.empty())
    {
        FileStorage fs(o.saveModel, FileStorage::WRITE);
        if (!fs.isOpened())
        {
            std::fprintf(stderr, "ld_video: cannot write the model file '%s'\n", o.saveModel.c_str());
            exitCode = EXIT_INPUT;
        }
        else
        {
            fs << "model" << model;
            fs << "image_width" << size.width << "image_height" << size.height << "p" << p;
            if (o.applyModel.empty())
            {
                fs << "uncertainty" << "{" << "p_std" << report.joint.pStd << "corner_px" << report.joint.cornerStd
                   << "image_px" << report.joint.imageStd << "}";
                fs << "reliable" << (int)report.joint.reliable;
                fs << "warnings" << "[";
                for (const String& w : report.joint.warnings)
                    fs << w;
                fs << "]";
            }
        }
    }
    if (!o.json.empty())
    {
        std::string j = "{";
        j += "\"input\": " + jsonString(o.input) + ", \"output\": " + jsonString(o.output);
        j += ", \"width\": " + std::to_string(size.width) + ", \"height\": " + std::to_string(size.height);
        j += ", \"fps\": " + jsonNumber(fps) + ", \"frames\": " + std::to_string(written);
        j += ", \"estimated\": " + std::string(o.applyModel.empty() ? "true" : "false");
        j += ", \"sampled_frames\": [";
        for (size_t k = 0; k < sampledIndices.size(); ++k)
            j += (k ? ", " : "") + std::to_string(sampledIndices[k]);
        j += "], \"model\": {\"k1\": " + jsonNumber(model.k1) + ", \"k2\": " + jsonNumber(model.k2) +
             ", \"cx\": " + jsonNumber(model.center.x) + ", \"cy\": " + jsonNumber(model.center.y) +
             ", \"p\": " + jsonNumber(p) + "}";
        if (rescaledFrom.area() > 0)
            j += ", \"model_rescaled_from\": [" + std::to_string(rescaledFrom.width) + ", " +
                 std::to_string(rescaledFrom.height) + "]";
        if (o.applyModel.empty())
        {
            j += ", \"p0\": " + jsonNumber(report.joint.p0) + ", \"error0\": " + jsonNumber(report.joint.error0) +
                 ", \"error\": " + jsonNumber(report.joint.error) +
                 ", \"num_lines\": " + std::to_string(report.joint.numLines) +
                 ", \"num_points\": " + std::to_string(report.joint.numPoints) + ", \"lines_per_frame\": [";
            for (size_t k = 0; k < report.images.size(); ++k)
                j += (k ? ", " : "") + std::to_string(report.images[k].numLines);
            j += "]";
            const ld::EstimationReport& jr = report.joint;
            const ld::EstimationEvidence& ev = jr.evidence;
            j += ", \"uncertainty\": {\"p_std\": " + jsonNumber(jr.pStd) + ", \"corner_px\": " +
                 jsonNumber(jr.cornerStd) + ", \"image_px\": " + jsonNumber(jr.imageStd) + "}";
            j += ", \"evidence\": {\"num_lines\": " + std::to_string(jr.numLines) +
                 ", \"num_points\": " + std::to_string(jr.numPoints) + ", \"reach\": " + jsonNumber(ev.reach) +
                 ", \"line_agreement\": " + jsonNumber(ev.lineAgreement) +
                 ", \"line_spread_p\": " + jsonNumber(ev.lineSpreadP) +
                 ", \"peak_prominence\": " + jsonNumber(ev.peakProminence) + ", \"p_searched\": [" +
                 jsonNumber(ev.pSearchedMin) + ", " + jsonNumber(ev.pSearchedMax) + "], \"at_range_end\": " +
                 (ev.atRangeEnd ? "true" : "false") + "}";
            j += ", \"reliable\": " + std::string(jr.reliable ? "true" : "false") + ", \"warnings\": [";
            for (size_t k = 0; k < jr.warnings.size(); ++k)
                j += (k ? ", " : "") + jsonString(jr.warnings[k]);
            j += "]";
        }
        j += ", \"timings_ms\": {\"estimate\": " + jsonNumber(estimateMs) + ", \"maps\": " + jsonNumber(mapsMs) +
             ", \"correct\": " + jsonNumber(correctMs) + ", \"total\": " + jsonNumber(nowMs() - tStart) + "}}\n";
        if (o.json == "-")
            std::fputs(j.c_str(), stdout);
        else
        {
            std::ofstream f(o.json);
            f << j;
            if (!f)
            {
                std::fprintf(stderr, "ld_video: cannot write the JSON report '%s'\n", o.json.c_str());
                exitCode = EXIT_INPUT;
            }
        }
    }
    return exitCode;
}
