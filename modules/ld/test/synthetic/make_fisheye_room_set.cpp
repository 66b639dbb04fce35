// ld_make_fisheye_room_set: writes a set of synthetic equidistant-fisheye photos with their truth
// in the format of shared/data/realgt, for ld_eval_real and the accuracy tests.
#include "fisheye_room.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/stat.h>

int main(int argc, char** argv)
{
    const char* usage =
        "usage: ld_make_fisheye_room_set DIR [--photos N] [--half-fov DEG] [--circle FRACTION]\n"
        "                                [--offset-x PX] [--offset-y PX] [--surround GREY]\n"
        "Renders N (default 8) photos of a room with a chessboard through an equidistant fisheye\n"
        "(r = f theta) of the given half field of view (default 95 degrees) whose image circle has\n"
        "the given radius as a fraction of the half diagonal (default 0.72), and writes them with\n"
        "DIR/gt.json (the realgt format) into DIR, which is created. --offset-x/-y move the lens's\n"
        "axis off the image centre (default 0), --surround is the grey level outside the circle (6).\n";
    if (argc < 2 || std::string(argv[1]) == "--help")
    {
        std::fputs(usage, argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    cv::ld::FisheyeRoomParams params;
    int count = 8;
    for (int i = 2; i < argc; i += 2)
    {
        const std::string opt = argv[i];
        if (i + 1 >= argc)
        {
            std::fprintf(stderr, "ld_make_fisheye_room_set: %s needs a value\n%s", opt.c_str(), usage);
            return 2;
        }
        char* end = nullptr;
        const double v = std::strtod(argv[i + 1], &end);
        const bool ok = end && *end == '\0';
        if (opt == "--photos" && ok && v >= 1 && v <= 100)
            count = (int)v;
        else if (opt == "--half-fov" && ok && v > 10 && v < 120)
            params.halfFovDeg = v;
        else if (opt == "--circle" && ok && v > 0.1 && v <= 3)
            params.circleFraction = v;
        else if (opt == "--offset-x" && ok && std::abs(v) < 200)
            params.principalOffset.x = v;
        else if (opt == "--offset-y" && ok && std::abs(v) < 200)
            params.principalOffset.y = v;
        else if (opt == "--surround" && ok && v >= 0 && v <= 255)
            params.surround = v;
        else
        {
            std::fprintf(stderr, "ld_make_fisheye_room_set: bad option or value: %s %s\n%s", opt.c_str(), argv[i + 1], usage);
            return 2;
        }
    }
    mkdir(argv[1], 0755);
    try
    {
        cv::ld::writeFisheyeRoomSet(argv[1], params, count);
    }
    catch (const std::exception& e)
    {
        std::fprintf(stderr, "ld_make_fisheye_room_set: %s\n", e.what());
        return 1;
    }
    return 0;
}
