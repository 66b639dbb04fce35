#include "fisheye_room.hpp"

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace cv {
namespace ld {

namespace {

// The room, in metres, camera axes for the identity pose (x right, y down, z forward): the floor
// is y = kFloor, the ceiling y = kCeiling.
const double kRoomX = 4.0, kCeiling = -2.6, kFloor = 1.4, kRoomZMin = -5.0, kRoomZMax = 5.0;
//! The chessboard: inner corners, square side (m).
const int kBoardCols = 9, kBoardRows = 6;
const double kSquare = 0.12;
//! The truth is scored within this angle of the axis (gt.json's coverage).
const double kCoverageDeg = 80.0;

struct Rect2dFace
{
    double u0, v0, u1, v1;
};

//! The same room for every photo: windows and doors per face drawn from a fixed seed.
struct Room
{
    std::array<std::vector<Rect2dFace>, 6> openings;
    Room()
    {
        RNG rng(20261216);
        for (int f = 0; f < 6; ++f)
            for (int k = 0; k < 3; ++k)
            {
                const double w = rng.uniform(0.6, 1.4), h = rng.uniform(0.5, 1.6);
                const double u = rng.uniform(-3.0, 3.0 - w), v = rng.uniform(-2.0, 1.0 - h);
                openings[f].push_back({ u, v, u + w, v + h });
            }
    }
};

struct Pose
{
    Matx33d cameraToWorld;
    Vec3d position;
};

struct Board
{
    Vec3d origin, e1, e2, normal; // origin: the outer corner of the first square
};

Matx33d rotX(double a) { return Matx33d(1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a)); }
Matx33d rotY(double a) { return Matx33d(std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)); }
Matx33d rotZ(double a) { return Matx33d(std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1); }

bool insideRoom(const Vec3d& p, double margin)
{
    return std::abs(p[0]) < kRoomX - margin && p[1] > kCeiling + margin && p[1] < kFloor - margin &&
           p[2] > kRoomZMin + margin && p[2] < kRoomZMax - margin;
}

//! Grey level and face tint of the wall point @p p on face @p face (0..5: -x, +x, -y, +y, -z, +z).
Vec3d wallColour(const Room& room, int face, const Vec3d& p)
{
    static const double base[6] = { 170, 150, 205, 120, 185, 140 };
    static const Vec3d tint[6] = { { 1.0, 0.95, 0.9 }, { 0.9, 1.0, 1.0 }, { 1, 1, 1 },
                                   { 0.85, 0.95, 1.05 }, { 1.05, 1.0, 0.9 }, { 0.95, 0.95, 1.0 } };
    double u, v;
    if (face < 2) { u = p[2]; v = p[1]; }
    else if (face < 4) { u = p[0]; v = p[2]; }
    else { u = p[0]; v = p[1]; }
    double g = base[face];
    for (const Rect2dFace& r : room.openings[face])
        if (u >= r.u0 && u <= r.u1 && v >= r.v0 && v <= r.v1)
        {
            const double frame = 0.07;
            const bool inFrame = u < r.u0 + frame || u > r.u1 - frame || v < r.v0 + frame || v > r.v1 - frame;
            return tint[face] * (inFrame ? 235.0 : 55.0);
        }
    // Tiles: walls 0.5 m, floor 0.8 m, ceiling 1 m, dark grout 2.5 cm wide.
    const double tile = face == 3 ? 0.8 : face == 2 ? 1.0 : 0.5;
    auto nearGrid = [&](double x) { return std::abs(x / tile - std::round(x / tile)) * tile < 0.0125; };
    if (nearGrid(u) || nearGrid(v))
        g -= 75;
    return tint[face] * g;
}

//! Colour seen along the ray from @p o in direction @p d (unit, world).
Vec3d trace(const Room& room, const Board& board, const Vec3d& o, const Vec3d& d)
{
    // The wall the ray leaves the box through.
    const double lo[3] = { -kRoomX, kCeiling, kRoomZMin }, hi[3] = { kRoomX, kFloor, kRoomZMax };
    double sWall = std::numeric_limits<double>::infinity();
    int face = 0;
    for (int a = 0; a < 3; ++a)
    {
        if (d[a] == 0)
            continue;
        const double s = ((d[a] > 0 ? hi[a] : lo[a]) - o[a]) / d[a];
        if (s > 0 && s < sWall)
        {
            sWall = s;
            face = 2 * a + (d[a] > 0 ? 1 : 0);
        }
    }
    const double dn = d.dot(board.normal);
    if (std::abs(dn) > 1e-9)
    {
        const double s = (board.origin - o).dot(board.normal) / dn;
        if (s > 0 && s < sWall)
        {
            const Vec3d q = o + s * d - board.origin;
            const double a = q.dot(board.e1) / kSquare, b = q.dot(board.e2) / kSquare;
            const double margin = 0.6; // white border, in squares
            if (a >= -margin && a <= kBoardCols + 1 + margin && b >= -margin && b <= kBoardRows + 1 + margin)
            {
                if (a < 0 || b < 0 || a > kBoardCols + 1 || b > kBoardRows + 1)
                    return Vec3d(225, 225, 225);
                const bool dark = (((int)std::floor(a) + (int)std::floor(b)) & 1) == 0;
                return dark ? Vec3d(25, 25, 25) : Vec3d(220, 220, 220);
            }
        }
    }
    return wallColour(room, face, o + sWall * d);
}

//! Pixel of a camera-frame point through the equidistant lens; false behind the lens's field.
bool project(const Vec3d& pc, double f, Point2d c, double maxTheta, Point2d& px)
{
    const double rho = std::hypot(pc[0], pc[1]);
    const double theta = std::atan2(rho, pc[2]);
    if (theta > maxTheta)
        return false;
    const double r = f * theta;
    px = rho > 0 ? Point2d(c.x + r * pc[0] / rho, c.y + r * pc[1] / rho) : c;
    return true;
}

} // namespace

FisheyeRoomPhoto renderFisheyeRoom(const FisheyeRoomParams& params)
{
    if (params.size.width < 16 || params.size.height < 16 || !(params.halfFovDeg > 10 && params.halfFovDeg < 120) ||
        !(params.circleFraction > 0.1))
        throw std::invalid_argument("renderFisheyeRoom: bad parameters");
    static const Room room;
    FisheyeRoomPhoto out;
    out.cols = kBoardCols;
    out.rows = kBoardRows;
    const Point2d centre((params.size.width - 1) / 2.0, (params.size.height - 1) / 2.0);
    out.principal = centre + params.principalOffset;
    const double rMax = std::hypot(centre.x, centre.y);
    const double maxTheta = params.halfFovDeg * CV_PI / 180.0;
    out.focal = params.circleFraction * rMax / maxTheta;
    const double coverTheta = std::min(kCoverageDeg, params.halfFovDeg - 5.0) * CV_PI / 180.0;

    // The pose and the board, redrawn until the board lies in the room and its corners within the
    // scored part of the field (so that every corner is where the truth is defined).
    RNG rng((uint64)(0x5eed0000 + params.seed));
    Pose pose;
    Board board;
    for (int attempt = 0;; ++attempt)
    {
        if (attempt > 1000)
            throw std::runtime_error("renderFisheyeRoom: no pose found");
        pose.position = Vec3d(rng.uniform(-1.5, 1.5), rng.uniform(-0.3, 0.3), rng.uniform(-2.0, 1.0));
        pose.cameraToWorld = rotY(rng.uniform(-CV_PI, CV_PI)) * rotX(rng.uniform(-0.45, 0.45)) *
                             rotZ(rng.uniform(-0.15, 0.15));
        // The board: off the axis by up to 65 degrees, 0.9-2 m away, facing the camera within 35
        // degrees, in camera coordinates first.
        const double off = rng.uniform(0.0, 65.0) * CV_PI / 180.0, az = rng.uniform(-CV_PI, CV_PI);
        const Vec3d dir(std::sin(off) * std::cos(az), std::sin(off) * std::sin(az), std::cos(off));
        const double dist = rng.uniform(0.9, 2.0);
        const Matx33d tilt = rotX(rng.uniform(-0.6, 0.6)) * rotY(rng.uniform(-0.6, 0.6)) * rotZ(rng.uniform(-0.5, 0.5));
        // A frame whose normal points from the board back to the camera.
        Vec3d n = -dir, e1 = Vec3d(0, 1, 0).cross(n);
        e1 = e1 * (1.0 / norm(e1));
        Vec3d e2 = n.cross(e1);
        e1 = tilt * e1;
        e2 = tilt * e2;
        n = e1.cross(e2);
        const Vec3d centreC = dist * dir;
        const double bw = (kBoardCols + 1) * kSquare, bh = (kBoardRows + 1) * kSquare;
        const Vec3d originC = centreC - 0.5 * bw * e1 - 0.5 * bh * e2;
        const Matx33d& R = pose.cameraToWorld;
        board.origin = R * originC + pose.position;
        board.e1 = R * e1;
        board.e2 = R * e2;
        board.normal = R * n;
        bool ok = insideRoom(pose.position, 0.3);
        for (int k = 0; k < 4 && ok; ++k)
        {
            const Vec3d corner = board.origin + ((k & 1) ? bw : 0.0) * board.e1 + ((k & 2) ? bh : 0.0) * board.e2;
            ok = insideRoom(corner, 0.05);
        }
        out.corners.clear();
        for (int r = 1; r <= kBoardRows && ok; ++r)
            for (int c = 1; c <= kBoardCols && ok; ++c)
            {
                const Vec3d w = board.origin + (c * kSquare) * board.e1 + (r * kSquare) * board.e2;
                const Vec3d pc = R.t() * (w - pose.position);
                Point2d px;
                ok = project(pc, out.focal, out.principal, coverTheta, px) && px.x > 1 && px.y > 1 &&
                     px.x < params.size.width - 2 && px.y < params.size.height - 2;
                out.corners.push_back(px);
            }
        if (ok)
            break;
    }

    Mat3b image(params.size);
    const int ss = 4;
    parallel_for_(Range(0, params.size.height), [&](const Range& rows) {
        for (int y = rows.start; y < rows.end; ++y)
            for (int x = 0; x < params.size.width; ++x)
            {
                Vec3d sum(0, 0, 0);
                for (int sy = 0; sy < ss; ++sy)
                    for (int sx = 0; sx < ss; ++sx)
                    {
                        const double ux = x + (sx + 0.5) / ss - 0.5 - out.principal.x;
                        const double uy = y + (sy + 0.5) / ss - 0.5 - out.principal.y;
                        const double r = std::hypot(ux, uy), theta = r / out.focal;
                        if (theta > maxTheta)
                        {
                            sum += Vec3d::all(params.surround);
                            continue;
                        }
                        const double s = r > 0 ? std::sin(theta) / r : 0.0;
                        const Vec3d dc(s * ux, s * uy, std::cos(theta));
                        sum += trace(room, board, pose.position, pose.cameraToWorld * dc);
                    }
                sum *= 1.0 / (ss * ss);
                image(y, x) = Vec3b(saturate_cast<uchar>(sum[0]), saturate_cast<uchar>(sum[1]), saturate_cast<uchar>(sum[2]));
            }
    });
    if (params.noiseSigma > 0)
    {
        Mat noise(image.size(), CV_32FC3);
        RNG noiseRng((uint64)(0xab5e0000 + params.seed));
        noiseRng.fill(noise, RNG::NORMAL, 0.0, params.noiseSigma);
        Mat f;
        image.convertTo(f, CV_32FC3);
        f += noise;
        f.convertTo(image, CV_8UC3);
    }
    if (params.jpegQuality > 0)
    {
        std::vector<uchar> buf;
        imencode(".jpg", image, buf, { IMWRITE_JPEG_QUALITY, params.jpegQuality });
        image = imdecode(buf, IMREAD_COLOR);
    }
    out.image = image;
    return out;
}

void writeFisheyeRoomSet(const std::string& folder, FisheyeRoomParams params, int count)
{
    std::ofstream json(folder + "/gt.json");
    if (!json)
        throw std::runtime_error(folder + "/gt.json: cannot be written");
    json.precision(17);
    std::vector<FisheyeRoomPhoto> photos;
    for (int i = 0; i < count; ++i)
    {
        params.seed = i;
        photos.push_back(renderFisheyeRoom(params));
        const std::string name = format("room%02d.png", i);
        if (!imwrite(folder + "/" + name, photos.back().image))
            throw std::runtime_error(folder + "/" + name + ": cannot be written");
    }
    const FisheyeRoomPhoto& p0 = photos.front();
    // The coverage is a fraction of the distance from the principal point to the farthest corner.
    double rMax = 0;
    for (int k = 0; k < 4; ++k)
        rMax = std::max(rMax, std::hypot((k & 1) ? params.size.width - 1 - p0.principal.x : p0.principal.x,
                                         (k & 2) ? params.size.height - 1 - p0.principal.y : p0.principal.y));
    const double coverTheta = std::min(kCoverageDeg, params.halfFovDeg - 5.0) * CV_PI / 180.0;
    json << "{\n \"set\": \"fisheye_room\",\n \"lens\": \"synthetic equidistant fisheye, half field "
         << params.halfFovDeg << " deg, image circle " << params.circleFraction << " r_max\",\n"
         << " \"image_size\": [" << params.size.width << ", " << params.size.height << "],\n"
         << " \"model\": \"fisheye\",\n"
         << " \"K\": [[" << p0.focal << ", 0.0, " << p0.principal.x << "], [0.0, " << p0.focal << ", "
         << p0.principal.y << "], [0.0, 0.0, 1.0]],\n"
         << " \"dist\": [0.0, 0.0, 0.0, 0.0],\n \"rms\": 0.0,\n"
         << " \"pattern\": {\"kind\": \"chessboard\", \"size\": [" << p0.cols << ", " << p0.rows << "]},\n"
         << " \"coverage_radius_fraction\": " << p0.focal * coverTheta / rMax << ",\n \"images\": [\n";
    for (int i = 0; i < count; ++i)
    {
        json << "  {\"file\": \"" << format("room%02d.png", i) << "\", \"used\": true, \"view_rms\": 0.0, \"corners\": [";
        for (size_t k = 0; k < photos[i].corners.size(); ++k)
            json << (k ? ", " : "") << "[" << photos[i].corners[k].x << ", " << photos[i].corners[k].y << "]";
        json << "]}" << (i + 1 < count ? "," : "") << "\n";
    }
    json << " ]\n}\n";
}

} // namespace ld
} // namespace cv
