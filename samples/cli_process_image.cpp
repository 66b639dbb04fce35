// One input of ld_correct, read, estimated (or given its model), corrected and written; see
// cli_process_image.hpp.
#include "cli_process_image.hpp"
#include "cli_batch_plan.hpp"
#include "cli_image_writer.hpp"
#include "cli_output.hpp"
#include "cli_paths.hpp"
#include "exif_metadata.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <vector>

namespace ld_cli {

using namespace cv;

InputFailure failureOf(const cv::Exception& e)
{
    if (e.code == Error::StsObjectNotFound)
        return { EXIT_NO_LINES, "no_lines", e.err };
    if (e.code == Error::StsNotImplemented)
        return { EXIT_USAGE, "not_implemented", e.err };
    return { EXIT_INPUT, "invalid_image", e.err };
}

std::string unreliableMessage(const ld::EstimationReport& report)
{
    std::string m = "unreliable estimate (p = " + format("%.4f", report.p) + "), nothing written:";
    for (const String& w : report.warnings)
        if (w.rfind("unreliable: ", 0) == 0)
            m += " " + w.substr(12) + ";";
    return m;
}

double nowMs() { return (double)getTickCount() * 1000.0 / getTickFrequency(); }

namespace {

/** The corrected image: framed by --alpha, or, for a lens whose singular circle lies inside the
frame (a circular fisheye: no border to frame by), to the field of view --fov. A --fov that does not
apply says so in @p notes. */
void correct(const Mat& image, Mat& corrected, const ld::DivisionModel& model, const Options& o,
             std::vector<String>& notes)
{
    if (o.fovGiven && ld::singularRadius(model) > ld::maxRadius(image.size(), model.center))
        notes.push_back("--fov applies only to a lens whose singular circle lies inside the frame (a circular fisheye); "
                        "this image was framed by --alpha");
    ld::undistortDivision(image, corrected, model, o.alpha, Size(), INTER_LINEAR, BORDER_CONSTANT, Scalar(), o.fov);
}

/** --edges: the edge map the estimate saw, at the photo's size. A large photo was estimated at
@p workingSize (EstimationParams::reduceLargeImages): its edges are found there and each working
pixel drawn as the block of the photo it stands for. Throws what stage 1 throws for a bad input. */
Mat edgePicture(const Mat& image, Size workingSize, const Options& o)
{
    const bool reduced = workingSize.area() > 0 && workingSize != image.size();
    Mat seen = image;
    if (reduced)
        resize(image, seen, workingSize, 0, 0, INTER_AREA);
    Mat edgeMap;
    std::vector<Point2f> pts;
    std::vector<float> ori;
    ld::detectOrientedEdges(seen, pts, ori, o.params.cannySigma, o.params.cannyLow, o.params.cannyHigh, edgeMap,
                            o.params.subpixelEdges);
    if (reduced)
        resize(edgeMap, edgeMap, image.size(), 0, 0, INTER_NEAREST);
    return edgeMap;
}

} // namespace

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
                try
                {
                    writeImage(outputPath(o.edges, name, r.relDir, "_edges", many, ".png"),
                               edgePicture(image, r.report.workingSize, o));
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
        if (isJpegPath(out))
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
            writeImage(outputPath(o.edges, name, r.relDir, "_edges", many, ".png"),
                       edgePicture(image, r.report.workingSize, o));
        }
        if (!o.lines.empty())
            writeImage(outputPath(o.lines, name, r.relDir, "_lines", many, ".png"), drawLines(image, r.report));
        if (!o.scorePlot.empty())
            writeImage(outputPath(o.scorePlot, name, r.relDir, "_score", many, ".png"), drawScorePlot(r.report));
        r.writeMs += nowMs() - t;
    }
    r.ok = true;
}

namespace {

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

} // namespace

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
    const bool jpeg = isJpegPath(path);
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

} // namespace ld_cli
