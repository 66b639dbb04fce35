// ld_make_realgt: a set in the shared/data/realgt format from anyone's chessboard photos, so that
// ld_eval_real can measure ld on that camera against a calibrated truth.
#include "calibrate_set.hpp"
#include "cli_options.hpp"

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

namespace {

#ifndef LD_VERSION
#define LD_VERSION "0.1.0"
#endif

const char* kUsage =
    "usage: ld_make_realgt DIR [--pattern COLSxROWS] [--model M] [--set NAME] [--lens TEXT] [--overwrite]\n"
    "\n"
    "Finds the chessboard in every photo of the folder DIR (JPEG, PNG, TIFF, BMP, WebP), calibrates\n"
    "the camera with OpenCV from the boards found, and writes DIR/gt.json: the truth in the\n"
    "shared/data/realgt format, which `ld_eval_real DIR` measures ld's estimates against. Photos\n"
    "without a whole board are left out and listed; every other photo is marked used (set \"used\"\n"
    "to false by hand for a view whose sheet was visibly bent). It prints each view's reprojection\n"
    "error, the calibration and how far its views determine it (leave-one-out, as ld_eval_real\n"
    "--truth-spread).\n"
    "\n"
    "  --pattern COLSxROWS  inner corners of the chessboard (default 9x6)\n"
    "  --model M            auto (default), pinhole3 (k1, k2), pinhole4 (and p1, p2), pinhole5 (and\n"
    "                       k3: OpenCV's default), rational (k1..k6, p1, p2) or fisheye (cv::fisheye).\n"
    "                       auto: the simplest of the four pinhole models that predicts the views it\n"
    "                       was not calibrated on (each view left out in turn, its pose fitted to its\n"
    "                       corners) within one standard error of the best: a coefficient the views\n"
    "                       do not determine fits them better and extrapolates wildly between and\n"
    "                       beyond them. A fisheye model is only fitted when asked for.\n"
    "  --set NAME           the set's name in gt.json (default: the folder's name)\n"
    "  --lens TEXT          what the camera is, in words\n"
    "  --overwrite          replace an existing DIR/gt.json (kept otherwise: exit 1)\n"
    "\n"
    "The photos are read, never written. Exit codes: 0 done, 1 the folder or a file cannot be read or\n"
    "written, 2 bad command line, 3 fewer than 3 photos with a board, or OpenCV refused the\n"
    "calibration.\n";

bool isPhoto(const std::filesystem::path& p)
{
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return (char)std::tolower(c); });
    for (const char* e : { ".jpg", ".jpeg", ".png", ".tif", ".tiff", ".bmp", ".webp" })
        if (ext == e)
            return true;
    return false;
}

} // namespace

int main(int argc, char** argv)
{
    using namespace ld_realgt;
    namespace fs = std::filesystem;
    std::string dir, setName, lens;
    cv::Size pattern(9, 6);
    CameraModel model = CameraModel::Pinhole5;
    bool autoModel = true;
    bool overwrite = false;
    cli::Arguments args(argc, argv, "ld_make_realgt", "ld_make_realgt " LD_VERSION " (ld: a realgt truth from chessboard photos)",
                        [] { std::fputs(kUsage, stdout); });
    while (args.next())
    {
        if (args.positional())
        {
            if (!dir.empty())
                cli::usageError("one folder of photos, got a second: '" + args.arg() + "'");
            dir = args.arg();
            continue;
        }
        const std::string& name = args.name();
        if (name == "pattern")
        {
            const std::string v = args.value();
            int cols = 0, rows = 0;
            char x = 0, extra = 0;
            if (std::sscanf(v.c_str(), "%d%c%d%c", &cols, &x, &rows, &extra) != 3 || (x != 'x' && x != 'X') ||
                cols < 2 || rows < 2 || cols > 100 || rows > 100)
                cli::usageError("--pattern must be COLSxROWS inner corners, each from 2 to 100, got '" + v + "'");
            pattern = cv::Size(cols, rows);
        }
        else if (name == "model")
        {
            const std::string v = args.value();
            autoModel = v == "auto";
            try
            {
                if (!autoModel)
                    model = cameraModelFromName(v);
            }
            catch (const std::invalid_argument&)
            {
                cli::usageError("--model must be auto, pinhole3, pinhole4, pinhole5, rational or fisheye, got '" + v + "'");
            }
        }
        else if (name == "set")
            setName = args.nonEmptyValue("name");
        else if (name == "lens")
            lens = args.value();
        else if (name == "overwrite")
            overwrite = true;
        else
            args.unknown();
    }
    if (dir.empty())
        cli::usageError("a folder of chessboard photos is needed");
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        cli::fail(1, dir + " is not a folder");
    const fs::path out = fs::path(dir) / "gt.json";
    if (fs::exists(out) && !overwrite)
        cli::fail(1, out.string() + " exists already (--overwrite replaces it)");

    std::vector<fs::path> files;
    for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
        if (e.is_regular_file() && isPhoto(e.path()))
            files.push_back(e.path());
    if (ec)
        cli::fail(1, dir + " cannot be listed (" + ec.message() + ")");
    std::sort(files.begin(), files.end());

    TruthSet views;
    views.folder = dir;
    views.name = setName.empty() ? fs::absolute(dir).lexically_normal().filename().string() : setName;
    if (views.name.empty())
        views.name = fs::absolute(dir).lexically_normal().parent_path().filename().string();
    int unreadable = 0;
    for (const fs::path& f : files)
    {
        const cv::Mat photo = cv::imread(f.string(), cv::IMREAD_UNCHANGED);
        if (photo.empty())
        {
            std::fprintf(stderr, "ld_make_realgt: %s cannot be read as an image: left out\n", f.string().c_str());
            ++unreadable;
            continue;
        }
        if (views.imageSize.area() == 0)
            views.imageSize = photo.size();
        else if (photo.size() != views.imageSize)
        {
            std::fprintf(stderr, "ld_make_realgt: %s is %dx%d, the first photo %dx%d: one camera, one size; left out\n",
                         f.string().c_str(), photo.cols, photo.rows, views.imageSize.width, views.imageSize.height);
            continue;
        }
        Photo p;
        p.file = f.filename().string();
        p.cols = pattern.width;
        if (!findChessboard(photo, pattern, p.corners))
        {
            std::printf("%-28s no whole %dx%d board: left out\n", p.file.c_str(), pattern.width, pattern.height);
            continue;
        }
        views.photos.push_back(std::move(p));
    }
    if (views.photos.size() < 3)
        cli::fail(3, "the board was found in " + std::to_string(views.photos.size()) + " of " +
                         std::to_string(files.size()) + " photos in " + dir + "; a calibration needs at least 3");

    TruthSet truth;
    TruthSpread spread;
    try
    {
        std::vector<HeldOutError> e;
        const std::vector<TruthSet>* leftOut = nullptr; // the chosen model's, made by the choice
        if (autoModel)
        {
            model = chooseCameraModel(views, pattern, &e);
            const char* names[] = { "pinhole3", "pinhole4", "pinhole5", "rational" };
            for (size_t i = 0; i < e.size(); ++i)
            {
                const bool chosen = names[i] == cameraModelName(model);
                std::printf("%-28s held-out reprojection %.4f px (mean square %.5f +- %.5f px^2)%s\n", names[i], e[i].rms,
                            e[i].mse, e[i].mseSe, chosen ? ": chosen" : "");
                if (chosen)
                    leftOut = &e[i].leftOut;
            }
        }
        truth = calibrate(views, pattern, model);
        spread = truthSpread(truth, leftOut);
    }
    catch (const std::runtime_error& e)
    {
        cli::fail(3, e.what());
    }
    for (const Photo& p : truth.photos)
        std::printf("%-28s board found, reprojection %.3f px\n", p.file.c_str(), p.viewRms);
    try
    {
        writeTruth(truth, out.string(), lens.empty() ? "calibrated by ld_make_realgt" : lens);
    }
    catch (const std::runtime_error& e)
    {
        cli::fail(1, e.what());
    }
    std::string dist;
    for (double d : truth.dist)
        dist += (dist.empty() ? "" : ", ") + cv::format("%.6g", d);
    std::printf("%s: %s from %d of %d photos, RMS %.3f px, f %.1f px, principal point (%.1f, %.1f), dist [%s], "
                "corners reach %.0f %% of the corner radius\n",
                out.string().c_str(), cameraModelName(model).c_str(), (int)truth.photos.size(), (int)files.size() - unreadable,
                truth.rms, truth.K(0, 0), truth.K(0, 2), truth.K(1, 2), dist.c_str(), 100 * truth.coverageFraction);
    std::printf("truth spread: leave-one-out median %.3f px, worst %.3f px (without %s), jackknife %.3f px: whole-image "
                "errors below about twice that cannot be told from this truth's own uncertainty\n",
                spread.medianPx, spread.worstPx, spread.worstView.c_str(), spread.jackknifePx);
    return 0;
}
