// The figures of shared/data/realgt/README.md; see realgt_eval.hpp.
#include "realgt_eval.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <random>
#include <regex>
#include <sstream>
#include <limits>
#include <stdexcept>

namespace ld_realgt {

using namespace cv;

namespace {

[[noreturn]] void malformed(const std::string& file, const std::string& what)
{
    throw std::runtime_error(file + ": " + what);
}

std::vector<double> readNumbers(const FileNode& n, const std::string& file, const char* key)
{
    if (n.empty() || !n.isSeq())
        malformed(file, std::string("'") + key + "' must be a list of numbers");
    std::vector<double> v;
    for (const FileNode& x : n)
    {
        if (!x.isReal() && !x.isInt())
            malformed(file, std::string("'") + key + "' holds something that is not a number");
        v.push_back((double)x);
    }
    return v;
}

//! Grid of README figure 1: 40 x 30 positions spanning the photo's pixel centres.
std::vector<Point2d> evaluationGrid(Size size)
{
    std::vector<Point2d> g;
    const int nx = 40, ny = 30;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
            g.emplace_back((size.width - 1) * i / double(nx - 1), (size.height - 1) * j / double(ny - 1));
    return g;
}

double bboxDiagonal(const std::vector<Point2d>& p)
{
    if (p.empty())
        return 0;
    double x0 = p[0].x, x1 = p[0].x, y0 = p[0].y, y1 = p[0].y;
    for (const Point2d& q : p)
    {
        x0 = std::min(x0, q.x);
        x1 = std::max(x1, q.x);
        y0 = std::min(y0, q.y);
        y1 = std::max(y1, q.y);
    }
    return std::hypot(x1 - x0, y1 - y0);
}

//! Whether @p model maps radius r one-to-one and finitely: inside its singular circle (where
//! 1 + k1 r^2 + k2 r^4 vanishes) and its monotonic radius. A margin of 2 % of the denominator keeps
//! out the points that it sends to near infinity, whose positions no homography can weigh sensibly.
bool undistortable(const ld::DivisionModel& m, Point2d x)
{
    const double r = norm(x - m.center);
    const double r2 = r * r;
    const double den = 1.0 + m.k1 * r2 + m.k2 * r2 * r2;
    return den > 0.02 && r < m.monotonicRadius();
}

//! Cached truth of the evaluation grid: the covered grid points and their truth positions.
struct GridTruth
{
    std::vector<Point2d> photo, truth;
    double scale = 1; //!< photo's bounding-box diagonal over the truth's, for the covered points
};

GridTruth gridTruth(const TruthSet& t)
{
    GridTruth g;
    const std::vector<Point2d> grid = evaluationGrid(t.imageSize);
    const Point2d pp(t.K(0, 2), t.K(1, 2));
    const double limit = t.coverageFraction * farthestGridCorner(t.imageSize, pp);
    for (const Point2d& p : grid)
        if (norm(p - pp) <= limit)
            g.photo.push_back(p);
    g.truth = t.undistort(g.photo);
    const double d = bboxDiagonal(g.truth);
    g.scale = d > 0 ? bboxDiagonal(g.photo) / d : 1.0;
    return g;
}

/** The kappa in [lo, hi) that minimises @p cost: a scan in steps of @p step (the figures have
local minima where points leave a model's valid disc), then a golden-section search in the best
step; 0 when nothing beats it. */
double minimiseOverKappa(const std::function<double(double)>& cost, double lo, double hi, double step)
{
    double best = 0, bestCost = cost(0);
    for (double kappa = lo; kappa < hi; kappa += step)
    {
        const double v = cost(kappa);
        if (v < bestCost)
        {
            bestCost = v;
            best = kappa;
        }
    }
    double a = best - step, b = best + step;
    const double phi = (std::sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 40; ++it)
    {
        const double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
        if (cost(x1) < cost(x2))
            b = x2;
        else
            a = x1;
    }
    return cost((a + b) / 2) < bestCost ? (a + b) / 2 : best;
}

/** Figure 1 from the covered grid points' corrected positions under some correction (@p corrected,
one per point of @p g; a point the correction cannot undistort is not finite and left out): the
least-squares homography to the truth's positions taken out, the RMS of what is left at the
photo's scale. */
ModelError errorOfCorrection(const GridTruth& g, const std::vector<Point2d>& corrected)
{
    ModelError e;
    std::vector<Point2f> src, dst;
    for (size_t i = 0; i < g.photo.size(); ++i)
    {
        if (!std::isfinite(corrected[i].x) || !std::isfinite(corrected[i].y))
            continue;
        src.emplace_back((float)corrected[i].x, (float)corrected[i].y);
        dst.emplace_back((float)g.truth[i].x, (float)g.truth[i].y);
    }
    e.points = (int)src.size();
    e.validFraction = g.photo.empty() ? 0.0 : double(src.size()) / g.photo.size();
    if (src.size() < 8)
    {
        e.rmsPx = std::numeric_limits<double>::infinity();
        return e;
    }
    // Method 0: least squares on all points (DLT, then Levenberg-Marquardt on the residuals).
    const Mat H = findHomography(src, dst, 0);
    if (H.empty())
    {
        e.rmsPx = std::numeric_limits<double>::infinity();
        return e;
    }
    std::vector<Point2f> mapped;
    perspectiveTransform(src, mapped, H);
    double ss = 0;
    for (size_t i = 0; i < mapped.size(); ++i)
    {
        const Point2f d = mapped[i] - dst[i];
        ss += (double)d.x * d.x + (double)d.y * d.y;
    }
    e.rmsPx = g.scale * std::sqrt(ss / mapped.size());
    return e;
}

ModelError errorOnGrid(const GridTruth& g, const ld::DivisionModel& model)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<Point2d> corrected;
    corrected.reserve(g.photo.size());
    for (const Point2d& p : g.photo)
        corrected.push_back(undistortable(model, p) ? model.undistortPoint(p) : Point2d(nan, nan));
    return errorOfCorrection(g, corrected);
}

} // namespace

std::vector<bool> drawPhotos(int used, int n, unsigned long seed)
{
    std::vector<bool> kept(used, n >= used);
    if (n >= used)
        return kept;
    std::vector<int> order(used);
    for (int i = 0; i < used; ++i)
        order[i] = i;
    std::mt19937 rng((std::mt19937::result_type)seed);
    for (int i = 0; i < n; ++i)
    {
        // the modulo's bias, about used / 2^32, is nothing for a set of photos
        const int j = i + (int)(rng() % (std::mt19937::result_type)(used - i));
        std::swap(order[i], order[j]);
        kept[order[i]] = true;
    }
    return kept;
}

double farthestGridCorner(Size size, Point2d from)
{
    double farthest = 0;
    for (Point2d c : { Point2d(0, 0), Point2d(size.width - 1, 0), Point2d(0, size.height - 1),
                       Point2d(size.width - 1, size.height - 1) })
        farthest = std::max(farthest, norm(c - from));
    return farthest;
}

double cornerReachFraction(const TruthSet& t)
{
    const Point2d pp(t.K(0, 2), t.K(1, 2));
    double reach = 0;
    for (const Photo& p : t.photos)
        if (p.used)
            for (const Point2d& c : p.corners)
                reach = std::max(reach, norm(c - pp));
    const double far = farthestGridCorner(t.imageSize, pp);
    return far > 0 ? reach / far : 0.0;
}

TruthSet TruthSet::load(const std::string& folder)
{
    const std::string file = folder + "/gt.json";
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw std::runtime_error(file + ": cannot be read (is " + folder + " a realgt set?)");
    std::stringstream text;
    text << in.rdbuf();
    // OpenCV's JSON reader has no null (gt.json writes one for the view_rms of an unused photo):
    // a null value becomes the string "null", which the reader below treats as absent.
    const std::string json = std::regex_replace(text.str(), std::regex(":\\s*null\\b"), ": \"null\"");
    FileStorage fs;
    try
    {
        fs.open(json, FileStorage::READ | FileStorage::MEMORY | FileStorage::FORMAT_JSON);
    }
    catch (const cv::Exception& e)
    {
        malformed(file, "not valid JSON (" + e.err + ")");
    }
    if (!fs.isOpened())
        throw std::runtime_error(file + ": cannot be read (is " + folder + " a realgt set?)");
    TruthSet t;
    t.folder = folder;
    const FileNode root = fs.root();
    t.name = root["set"].empty() ? folder : (std::string)root["set"];
    const std::vector<double> size = readNumbers(root["image_size"], file, "image_size");
    if (size.size() != 2 || size[0] < 8 || size[1] < 8)
        malformed(file, "'image_size' must be [width, height]");
    t.imageSize = Size((int)size[0], (int)size[1]);
    const std::string model = root["model"].empty() ? "" : (std::string)root["model"];
    if (model != "fisheye" && model != "pinhole")
        malformed(file, "'model' must be \"fisheye\" or \"pinhole\", got \"" + model + "\"");
    t.fisheye = model == "fisheye";
    if (!root["model_variant"].empty() && root["model_variant"].isString())
        t.variant = (std::string)root["model_variant"];
    const FileNode k = root["K"];
    if (k.empty() || !k.isSeq() || k.size() != 3)
        malformed(file, "'K' must be a 3x3 list of lists");
    for (int r = 0; r < 3; ++r)
    {
        const std::vector<double> row = readNumbers(k[r], file, "K");
        if (row.size() != 3)
            malformed(file, "'K' must be a 3x3 list of lists");
        for (int c = 0; c < 3; ++c)
            t.K(r, c) = row[c];
    }
    t.dist = readNumbers(root["dist"], file, "dist");
    if (t.fisheye && t.dist.size() != 4)
        malformed(file, "a fisheye truth needs 4 coefficients in 'dist'");
    if (root["rms"].isReal())
        t.rms = (double)root["rms"];
    if (!root["coverage_radius_fraction"].empty())
        t.coverageFraction = (double)root["coverage_radius_fraction"];
    int cols = 0;
    const FileNode pattern = root["pattern"];
    if (!pattern.empty() && !pattern["size"].empty())
        cols = (int)readNumbers(pattern["size"], file, "pattern.size").at(0);
    const FileNode images = root["images"];
    if (images.empty() || !images.isSeq())
        malformed(file, "'images' must be a list");
    for (const FileNode& im : images)
    {
        Photo p;
        if (im["file"].empty())
            malformed(file, "an entry of 'images' has no 'file'");
        p.file = (std::string)im["file"];
        p.used = im["used"].empty() ? true : (int)im["used"] != 0;
        p.viewRms = im["view_rms"].isReal() ? (double)im["view_rms"] : 0.0;
        p.cols = cols;
        const FileNode c = im["corners"];
        if (!c.empty())
            for (const FileNode& xy : c)
            {
                const std::vector<double> v = readNumbers(xy, file, "corners");
                if (v.size() != 2)
                    malformed(file, "a corner must be [x, y]");
                p.corners.emplace_back(v[0], v[1]);
            }
        t.photos.push_back(std::move(p));
    }
    return t;
}

std::vector<Point2d> TruthSet::undistort(const std::vector<Point2d>& pts) const
{
    std::vector<Point2d> out;
    if (pts.empty())
        return out;
    const Mat src(pts, true);
    Mat dst;
    const Mat Km(K);
    // Many iterations: the default 5 (pinhole) or 10 (fisheye) leave tenths of a pixel on a
    // fisheye's border, as large as the figures being measured.
    const TermCriteria crit(TermCriteria::COUNT + TermCriteria::EPS, 200, 1e-12);
    if (fisheye)
        fisheye::undistortPoints(src, dst, Km, Mat(dist), noArray(), Km, crit);
    else
        undistortPoints(src, dst, Km, Mat(dist), noArray(), Km, crit);
    dst.reshape(2, (int)pts.size()).copyTo(out);
    return out;
}

TruthSet TruthSet::scaled(double scale) const
{
    if (!(scale > 0) || !std::isfinite(scale))
        throw std::invalid_argument("the scale must be a positive number");
    TruthSet out = *this;
    out.imageSize = Size(std::max(1, (int)std::lround(imageSize.width * scale)),
                         std::max(1, (int)std::lround(imageSize.height * scale)));
    const double sx = (double)out.imageSize.width / imageSize.width, sy = (double)out.imageSize.height / imageSize.height;
    out.K(0, 0) *= sx;
    out.K(0, 1) *= sx;
    out.K(1, 1) *= sy;
    out.K(0, 2) = (K(0, 2) + 0.5) * sx - 0.5;
    out.K(1, 2) = (K(1, 2) + 0.5) * sy - 0.5;
    for (Photo& p : out.photos)
        for (Point2d& c : p.corners)
            c = Point2d((c.x + 0.5) * sx - 0.5, (c.y + 0.5) * sy - 0.5);
    return out;
}

Mat TruthSet::scaledPhoto(const Mat& photo) const
{
    if (photo.size() == imageSize)
        return photo;
    Mat out;
    resize(photo, out, imageSize, 0, 0, photo.cols > imageSize.width ? INTER_AREA : INTER_CUBIC);
    return out;
}

std::vector<Point2d> TruthSet::project(const std::vector<Point2d>& rays) const
{
    std::vector<Point2d> out;
    if (rays.empty())
        return out;
    Mat dst;
    if (fisheye)
        fisheye::distortPoints(Mat(rays, true), dst, Mat(K), Mat(dist));
    else
    {
        std::vector<Point3d> objects;
        objects.reserve(rays.size());
        for (const Point2d& r : rays)
            objects.emplace_back(r.x, r.y, 1.0);
        projectPoints(objects, Vec3d(0, 0, 0), Vec3d(0, 0, 0), Mat(K), Mat(dist), dst);
    }
    dst.reshape(2, (int)rays.size()).copyTo(out);
    return out;
}

ModelError wholeImageError(const TruthSet& truth, const ld::DivisionModel& model)
{
    return errorOnGrid(gridTruth(truth), model);
}

double truthDifference(const TruthSet& a, const TruthSet& b)
{
    const GridTruth g = gridTruth(a);
    return errorOfCorrection(g, b.undistort(g.photo)).rmsPx;
}

Floor divisionFloor(const TruthSet& truth, double minValid)
{
    const GridTruth g = gridTruth(truth);
    const Point2d c = ld::imageCenter(truth.imageSize);
    const double R = ld::maxRadius(truth.imageSize, c);
    auto at = [&](double kappa) { return ld::DivisionModel(kappa / (R * R), c); };
    auto cost = [&](double kappa) {
        const ModelError e = errorOnGrid(g, at(kappa));
        return e.validFraction >= minValid ? e.rmsPx : std::numeric_limits<double>::infinity();
    };
    // kappa = k1 r_max^2 over [-4, 1): from pincushion through every barrel to a singular circle at
    // half r_max.
    const double kappa = minimiseOverKappa(cost, -4.0, 1.0, 0.01);
    Floor f;
    f.model = at(kappa);
    f.error = errorOnGrid(g, f.model);
    return f;
}

namespace {

//! RMS orthogonal distance of @p pts to their total-least-squares line, and their extent.
void tlsResidual(const std::vector<Point2d>& pts, double& sumSq, double& extent)
{
    Point2d m(0, 0);
    for (const Point2d& p : pts)
        m += p;
    m *= 1.0 / pts.size();
    double sxx = 0, sxy = 0, syy = 0;
    for (const Point2d& p : pts)
    {
        const Point2d d = p - m;
        sxx += d.x * d.x;
        sxy += d.x * d.y;
        syy += d.y * d.y;
    }
    // The smallest eigenvalue of the scatter matrix is the sum of squared orthogonal distances.
    const double tr = sxx + syy, det = sxx * syy - sxy * sxy;
    const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
    sumSq = std::max(0.0, tr / 2 - disc);
    extent = norm(pts.front() - pts.back());
}

} // namespace

namespace {

//! Figure 3 with any correction: @p correct maps the photo's corners (all at once) to corrected ones.
Straightness straightnessWith(const Photo& photo,
                              const std::function<std::vector<Point2d>(const std::vector<Point2d>&)>& correct)
{
    Straightness s;
    if (photo.cols < 2 || photo.corners.size() < 2 * (size_t)photo.cols || photo.corners.size() % photo.cols)
        return s;
    const int cols = photo.cols, rows = (int)photo.corners.size() / cols;
    const std::vector<Point2d> corrected = correct(photo.corners);
    std::vector<std::vector<int>> lines;
    for (int r = 0; r < rows; ++r)
    {
        lines.emplace_back();
        for (int c = 0; c < cols; ++c)
            lines.back().push_back(r * cols + c);
    }
    for (int c = 0; c < cols; ++c)
    {
        lines.emplace_back();
        for (int r = 0; r < rows; ++r)
            lines.back().push_back(r * cols + c);
    }
    double rawSq = 0, corrSq = 0;
    size_t n = 0;
    for (const std::vector<int>& line : lines)
    {
        if (line.size() < 3)
            continue;
        std::vector<Point2d> raw, corr;
        for (int i : line)
        {
            raw.push_back(photo.corners[i]);
            corr.push_back(corrected[i]);
        }
        double sq, ext, csq, cext;
        tlsResidual(raw, sq, ext);
        tlsResidual(corr, csq, cext);
        const double scale = cext > 0 ? ext / cext : 1.0;
        rawSq += sq;
        corrSq += csq * scale * scale;
        n += raw.size();
    }
    if (n)
    {
        s.rawRms = std::sqrt(rawSq / n);
        s.correctedRms = std::sqrt(corrSq / n);
    }
    return s;
}

} // namespace

Straightness patternStraightness(const Photo& photo, const ld::DivisionModel& model)
{
    return straightnessWith(photo, [&](const std::vector<Point2d>& pts) {
        std::vector<Point2d> out;
        for (const Point2d& q : pts)
            out.push_back(model.undistortPoint(q));
        return out;
    });
}

Straightness patternStraightness(const Photo& photo, const TruthSet& truth)
{
    return straightnessWith(photo, [&](const std::vector<Point2d>& pts) { return truth.undistort(pts); });
}

double patternKappa(const Photo& photo, Size imageSize)
{
    const Point2d c = ld::imageCenter(imageSize);
    const double R = ld::maxRadius(imageSize, c);
    auto cost = [&](double kappa) {
        const ld::DivisionModel m(kappa / (R * R), c);
        // the corners must stay inside the model's singular circle
        for (const Point2d& q : photo.corners)
            if (1.0 + m.k1 * (q - c).dot(q - c) <= 0.02 || norm(q - c) >= m.monotonicRadius())
                return std::numeric_limits<double>::infinity();
        return patternStraightness(photo, m).correctedRms;
    };
    // kappa in [-0.98, 0.5): p from -0.33 to 49, pincushion to a full-frame fisheye
    return minimiseOverKappa(cost, -0.98, 0.5, 0.005);
}

double median(std::vector<double> v)
{
    if (v.empty())
        return std::numeric_limits<double>::quiet_NaN();
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void writeTruth(const TruthSet& t, const std::string& file, const std::string& lens)
{
    std::ofstream o(file);
    if (!o)
        throw std::runtime_error(file + ": cannot be written");
    auto num = [](double v) { return format("%.17g", v); };
    auto quoted = [](const std::string& s) {
        std::string q = "\"";
        for (char ch : s)
            q += ch == '"' || ch == '\\' ? std::string("\\") + ch : std::string(1, ch);
        return q + "\"";
    };
    int cols = 0, rows = 0;
    for (const Photo& p : t.photos)
        if (p.cols > 0 && !p.corners.empty())
        {
            cols = p.cols;
            rows = (int)p.corners.size() / p.cols;
            break;
        }
    o << "{\n  \"set\": " << quoted(t.name) << ",\n  \"lens\": " << quoted(lens) << ",\n";
    o << "  \"image_size\": [" << t.imageSize.width << ", " << t.imageSize.height << "],\n";
    o << "  \"model\": \"" << (t.fisheye ? "fisheye" : "pinhole") << "\",\n";
    if (!t.variant.empty())
        o << "  \"model_variant\": " << quoted(t.variant) << ",\n";
    o << "  \"K\": [";
    for (int r = 0; r < 3; ++r)
        o << (r ? ", " : "") << "[" << num(t.K(r, 0)) << ", " << num(t.K(r, 1)) << ", " << num(t.K(r, 2)) << "]";
    o << "],\n  \"dist\": [";
    for (size_t i = 0; i < t.dist.size(); ++i)
        o << (i ? ", " : "") << num(t.dist[i]);
    o << "],\n  \"rms\": " << num(t.rms) << ",\n  \"views\": " << t.photos.size() << ",\n";
    o << "  \"pattern\": {\"kind\": \"chessboard\", \"size\": [" << cols << ", " << rows << "]},\n";
    o << "  \"coverage_radius_fraction\": " << num(t.coverageFraction) << ",\n  \"images\": [\n";
    for (size_t i = 0; i < t.photos.size(); ++i)
    {
        const Photo& p = t.photos[i];
        o << "    {\"file\": " << quoted(p.file) << ", \"used\": " << (p.used ? "true" : "false")
          << ", \"view_rms\": " << num(p.viewRms) << ", \"corners\": [";
        for (size_t k = 0; k < p.corners.size(); ++k)
            o << (k ? ", " : "") << "[" << num(p.corners[k].x) << ", " << num(p.corners[k].y) << "]";
        o << "]}" << (i + 1 < t.photos.size() ? "," : "") << "\n";
    }
    o << "  ]\n}\n";
    if (!o)
        throw std::runtime_error(file + ": cannot be written");
}

} // namespace ld_realgt
