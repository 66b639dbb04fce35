// Reading and writing ld_correct's model files (see cli_model_export.hpp).
#include "cli_model_export.hpp"
#include "cli_options.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace ld_cli {

using namespace cv;
using cli::usageError;

ld::DivisionModel readModel(const std::string& path, Size* imageSize)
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

namespace {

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
    fs << "uncertainty" << "{" << "p_std" << report.pStd << "corner_px" << report.cornerStd << "image_px"
       << report.imageStd << "}";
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

} // namespace

int writeModelFiles(const Options& o, const std::vector<InputResult>& results)
{
    const bool exportTools = !o.exportLensfun.empty() || !o.exportPto.empty() || !o.exportFfmpeg.empty() ||
                             !o.exportStmap.empty();
    if (o.saveModel.empty() && o.exportOpenCV.empty() && !exportTools)
        return EXIT_OK;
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
        return EXIT_INPUT;
    }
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
        return EXIT_INPUT;
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "ld_correct: %s\n", e.what());
        return EXIT_INPUT;
    }
    return EXIT_OK;
}

} // namespace ld_cli
