// Calibrating a realgt set from its chessboard corners; see calibrate_set.hpp.
#include "calibrate_set.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ld_realgt {

using namespace cv;

namespace {

const std::vector<std::pair<std::string, CameraModel>> kModels = {
    { "pinhole3", CameraModel::Pinhole3 }, { "pinhole4", CameraModel::Pinhole4 },
    { "pinhole5", CameraModel::Pinhole5 }, { "rational", CameraModel::Rational },
    { "fisheye", CameraModel::Fisheye }
};

//! The calibrations' stopping rule: far past the default (30 iterations), as the truth is what is
//! measured against; a coefficient that still moves then is one the views do not determine.
const TermCriteria kCalibrationCriteria(TermCriteria::COUNT + TermCriteria::EPS, 200, 1e-12);

//! The board's inner corners in its own plane, row by row, one square a unit.
std::vector<Point3d> boardPoints(Size pattern)
{
    std::vector<Point3d> board;
    for (int r = 0; r < pattern.height; ++r)
        for (int c = 0; c < pattern.width; ++c)
            board.emplace_back(c, r, 0);
    return board;
}

} // namespace

std::string cameraModelName(CameraModel m)
{
    for (const auto& c : kModels)
        if (c.second == m)
            return c.first;
    return "?";
}

CameraModel cameraModelFromName(const std::string& name)
{
    for (const auto& c : kModels)
        if (c.first == name)
            return c.second;
    throw std::invalid_argument("the camera model must be pinhole3, pinhole4, pinhole5, rational or fisheye, got '" +
                                name + "'");
}

CameraModel cameraModelOf(const TruthSet& t)
{
    if (t.fisheye)
        return CameraModel::Fisheye;
    for (const auto& c : kModels)
        if (c.first == t.variant && c.second != CameraModel::Fisheye)
            return c.second;
    // No variant named: what the coefficients free. OpenCV writes 4, 5, 8, 12 or 14 of them.
    if (t.dist.size() >= 8)
        return CameraModel::Rational;
    if (t.dist.size() == 5)
        return CameraModel::Pinhole5;
    return t.dist.size() == 4 && (t.dist[2] != 0 || t.dist[3] != 0) ? CameraModel::Pinhole4 : CameraModel::Pinhole3;
}

bool findChessboard(const Mat& photo, Size pattern, std::vector<Point2d>& corners)
{
    corners.clear();
    if (photo.empty())
        return false;
    Mat grey = photo;
    if (photo.channels() == 3)
        cvtColor(photo, grey, COLOR_BGR2GRAY);
    else if (photo.channels() == 4)
        cvtColor(photo, grey, COLOR_BGRA2GRAY);
    else if (photo.channels() != 1) // grey and alpha, or more: no colour conversion takes them, the
        extractChannel(photo, grey, 0); // detector takes one channel, and the first is the grey
    if (grey.depth() != CV_8U)
    {   // the detector takes 8 bits: the range of the photo stretched to it
        double lo = 0, hi = 0;
        minMaxLoc(grey, &lo, &hi);
        grey.convertTo(grey, CV_8U, hi > lo ? 255.0 / (hi - lo) : 1.0, hi > lo ? -lo * 255.0 / (hi - lo) : 0.0);
    }
    std::vector<Point2f> found;
    // The sector-based detector: sub-pixel corners of its own, more accurate than cornerSubPix on
    // blurred or distorted boards, and robust to a board partly in shadow.
    if (!findChessboardCornersSB(grey, pattern, found, CALIB_CB_NORMALIZE_IMAGE | CALIB_CB_EXHAUSTIVE | CALIB_CB_ACCURACY))
        return false;
    if ((int)found.size() != pattern.area())
        return false;
    for (const Point2f& p : found)
        corners.emplace_back(p.x, p.y);
    return true;
}

TruthSet calibrate(const TruthSet& views, Size pattern, CameraModel model, int leaveOut)
{
    if (pattern.width < 2 || pattern.height < 2)
        throw std::runtime_error("the pattern needs at least 2 x 2 inner corners");
    const std::vector<Point3d> boardD = boardPoints(pattern);
    const std::vector<Point3f> board(boardD.begin(), boardD.end()); // calibrateCamera's float points
    std::vector<std::vector<Point3d>> objectD;
    std::vector<std::vector<Point2d>> imageD;
    std::vector<std::vector<Point3f>> objectF;
    std::vector<std::vector<Point2f>> imageF;
    std::vector<size_t> which; // index into views.photos of each calibrated view
    int used = -1;
    for (size_t i = 0; i < views.photos.size(); ++i)
    {
        const Photo& p = views.photos[i];
        if (!p.used)
            continue;
        ++used;
        if (used == leaveOut)
            continue;
        if ((int)p.corners.size() != pattern.area())
            throw std::runtime_error(p.file + ": " + std::to_string(p.corners.size()) + " corners for a pattern of " +
                                     std::to_string(pattern.width) + " x " + std::to_string(pattern.height));
        std::vector<Point2f> f;
        for (const Point2d& c : p.corners)
            f.emplace_back((float)c.x, (float)c.y);
        objectD.push_back(boardD);
        imageD.push_back(p.corners);
        objectF.push_back(board);
        imageF.push_back(f);
        which.push_back(i);
    }
    if (which.size() < 3)
        throw std::runtime_error("a calibration needs the board in at least 3 photos, " +
                                 std::to_string(which.size()) + " have it");
    TruthSet t = views;
    t.fisheye = model == CameraModel::Fisheye;
    t.variant = cameraModelName(model);
    Mat K, D;
    std::vector<Mat> rvecs, tvecs;
    try
    {
        if (t.fisheye)
        {
            // The fisheye model's own calibration needs double precision points, one view a row.
            t.rms = fisheye::calibrate(objectD, imageD, views.imageSize, K, D, rvecs, tvecs,
                                       fisheye::CALIB_RECOMPUTE_EXTRINSIC | fisheye::CALIB_FIX_SKEW,
                                       kCalibrationCriteria);
        }
        else
        {
            int flags = 0;
            if (model == CameraModel::Pinhole3)
                flags = CALIB_FIX_K3 | CALIB_ZERO_TANGENT_DIST;
            else if (model == CameraModel::Pinhole4)
                flags = CALIB_FIX_K3;
            else if (model == CameraModel::Rational)
                flags = CALIB_RATIONAL_MODEL;
            t.rms = calibrateCamera(objectF, imageF, views.imageSize, K, D, rvecs, tvecs, flags, kCalibrationCriteria);
        }
    }
    catch (const cv::Exception& e)
    {
        throw std::runtime_error("OpenCV could not calibrate these views (" + e.err + ")");
    }
    K.convertTo(K, CV_64F);
    D.convertTo(D, CV_64F);
    t.K = Matx33d((const double*)K.ptr<double>());
    t.dist.assign(D.ptr<double>(), D.ptr<double>() + D.total());
    if (model == CameraModel::Pinhole3 || model == CameraModel::Pinhole4)
        t.dist.resize(5, 0.0); // as OpenCV returns them; k3 (and p1, p2) at 0
    // Each view's reprojection error.
    for (size_t v = 0; v < which.size(); ++v)
    {
        std::vector<Point2d> projected;
        if (t.fisheye)
            fisheye::projectPoints(objectD[v], projected, rvecs[v], tvecs[v], K, D);
        else
            projectPoints(objectD[v], rvecs[v], tvecs[v], K, D, projected);
        double ss = 0;
        for (size_t k = 0; k < projected.size(); ++k)
        {
            const Point2d d = projected[k] - imageD[v][k];
            ss += d.dot(d);
        }
        t.photos[which[v]].viewRms = std::sqrt(ss / projected.size());
    }
    t.coverageFraction = cornerReachFraction(t);
    return t;
}

HeldOutError heldOutError(const TruthSet& views, Size pattern, CameraModel model)
{
    if (model == CameraModel::Fisheye)
        throw std::runtime_error("the held-out error is for the pinhole models (OpenCV 4 has no fisheye pose solver)");
    const std::vector<Point3d> board = boardPoints(pattern);
    HeldOutError e;
    double ss = 0;
    size_t n = 0;
    std::vector<double> viewMse;
    int used = -1;
    for (const Photo& p : views.photos)
    {
        if (!p.used)
            continue;
        ++used;
        e.leftOut.push_back(calibrate(views, pattern, model, used));
        const TruthSet& t = e.leftOut.back();
        const Mat K(t.K), D(t.dist);
        Mat rvec, tvec;
        if (!solvePnP(board, p.corners, K, D, rvec, tvec, false, SOLVEPNP_ITERATIVE))
            throw std::runtime_error(p.file + ": no pose fits its corners");
        solvePnPRefineLM(board, p.corners, K, D, rvec, tvec);
        std::vector<Point2d> projected;
        projectPoints(board, rvec, tvec, K, D, projected);
        double view = 0;
        for (size_t k = 0; k < projected.size(); ++k)
        {
            const Point2d d = projected[k] - p.corners[k];
            view += d.dot(d);
        }
        ss += view;
        n += projected.size();
        viewMse.push_back(view / projected.size());
    }
    if (viewMse.size() < 2)
        throw std::runtime_error("the held-out error needs at least 2 views");
    e.rms = std::sqrt(ss / n);
    double mean = 0, var = 0;
    for (double v : viewMse)
        mean += v / viewMse.size();
    for (double v : viewMse)
        var += (v - mean) * (v - mean) / (viewMse.size() - 1);
    e.mse = mean;
    e.mseSe = std::sqrt(var / viewMse.size());
    return e;
}

CameraModel chooseCameraModel(const TruthSet& views, Size pattern, std::vector<HeldOutError>* report)
{
    const CameraModel order[] = { CameraModel::Pinhole3, CameraModel::Pinhole4, CameraModel::Pinhole5,
                                  CameraModel::Rational };
    std::vector<HeldOutError> e;
    size_t best = 0;
    for (CameraModel m : order)
    {
        e.push_back(heldOutError(views, pattern, m));
        if (e.back().mse < e[best].mse)
            best = e.size() - 1;
    }
    if (report)
        *report = e;
    for (size_t i = 0; i < e.size(); ++i)
        if (e[i].mse <= e[best].mse + e[best].mseSe)
            return order[i];
    return order[best];
}

TruthSpread truthSpread(const TruthSet& truth, const std::vector<TruthSet>* leftOut)
{
    TruthSpread s;
    const CameraModel model = cameraModelOf(truth);
    s.model = cameraModelName(model);
    int cols = 0, corners = 0;
    std::vector<std::string> usedFiles;
    for (const Photo& p : truth.photos)
        if (p.used)
        {
            cols = p.cols;
            corners = (int)p.corners.size();
            usedFiles.push_back(p.file);
        }
    if (cols <= 0 || corners % cols != 0)
        throw std::runtime_error(truth.name + ": the pattern's size is not known (gt.json 'pattern.size')");
    const Size pattern(cols, corners / cols);
    const TruthSet full = calibrate(truth, pattern, model);
    s.recalibrated = truthDifference(truth, full);
    std::vector<double> d;
    for (int i = 0; i < (int)usedFiles.size(); ++i)
    {
        try
        {
            const double di = truthDifference(full, leftOut && leftOut->size() == usedFiles.size()
                                                        ? (*leftOut)[i]
                                                        : calibrate(truth, pattern, model, i));
            if (!std::isfinite(di))
                continue;
            if (di > s.worstPx)
            {
                s.worstPx = di;
                s.worstView = usedFiles[i];
            }
            d.push_back(di);
        }
        catch (const std::runtime_error&)
        {   // a subset OpenCV refuses (a fisheye calibration's ill-conditioned view) is left out
        }
    }
    s.views = (int)d.size();
    s.medianPx = median(d);
    double ss = 0;
    for (double x : d)
        ss += x * x;
    s.jackknifePx = d.empty() ? std::numeric_limits<double>::quiet_NaN() : std::sqrt((d.size() - 1.0) / d.size() * ss);
    return s;
}

} // namespace ld_realgt
