// Writes the images the CLI tests run on into a folder: synthetic scenes with a known p (one
// camera: same size and lens), few-line crops of them for --joint, and bad inputs.
#include <opencv2/imgcodecs.hpp>
#include <opencv2/ld.hpp>
#include "fisheye_room.hpp"
#include "synthetic_scene.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

int main(int argc, char** argv)
{
    if (argc != 2)
    {
        std::fprintf(stderr, "usage: ld_cli_images FOLDER\n");
        return 2;
    }
    const std::string dir = argv[1];
    auto write = [&](const std::string& name, const cv::Mat& image) {
        if (!cv::imwrite(dir + "/" + name, image))
        {
            std::fprintf(stderr, "cannot write %s/%s\n", dir.c_str(), name.c_str());
            std::exit(1);
        }
    };
    // One camera, p = 0.73, four scenes; also in the folder camera/, which a saved model is applied
    // to as a whole.
    std::filesystem::create_directories(dir + "/camera");
    for (int i = 0; i < 4; ++i)
    {
        cv::ld::SyntheticSceneParams sp;
        sp.kind = i == 3 ? cv::ld::SCENE_CHECKERBOARD : cv::ld::SCENE_FACADE;
        sp.size = cv::Size(640, 480);
        sp.p = 0.73;
        sp.seed = 1 + i;
        sp.noiseSigma = 1.0;
        sp.color = i % 2 == 1;
        cv::ld::DivisionModel truth;
        const cv::Mat image = cv::ld::renderDistortedScene(sp, truth);
        write("cam_" + std::to_string(i) + ".png", image);
        write("camera/cam_" + std::to_string(i) + (i == 2 ? ".jpg" : ".png"), image);
    }
    // Few-line frames of another camera (p = 0.83): one corner of a facade each, the rest flat.
    const cv::Rect corners[3] = { cv::Rect(0, 0, 213, 160), cv::Rect(427, 0, 213, 160), cv::Rect(0, 320, 213, 160) };
    for (int i = 0; i < 3; ++i)
    {
        cv::ld::SyntheticSceneParams sp;
        sp.p = 0.83;
        sp.seed = 11 + i;
        cv::ld::DivisionModel truth;
        const cv::Mat full = cv::ld::renderDistortedScene(sp, truth);
        cv::Mat sorted;
        cv::sort(full.reshape(1, 1), sorted, cv::SORT_ASCENDING);
        cv::Mat few(full.size(), full.type(), cv::Scalar::all(sorted.at<uchar>(0, sorted.cols / 2)));
        full(corners[i]).copyTo(few(corners[i]));
        write("few_" + std::to_string(i) + ".png", few);
    }
    {
        cv::ld::SyntheticSceneParams sp;
        sp.size = cv::Size(320, 240);
        sp.p = 0.83;
        cv::ld::DivisionModel truth;
        write("small.png", cv::ld::renderDistortedScene(sp, truth));
    }
    // A photo larger than the method's size (its diagonal 2500 px): estimated halved.
    {
        cv::ld::SyntheticSceneParams sp;
        sp.size = cv::Size(2000, 1500);
        sp.p = 0.87;
        sp.noiseSigma = 2.0;
        cv::ld::DivisionModel truth;
        write("large.png", cv::ld::renderDistortedScene(sp, truth));
    }
    // A circular fisheye (190 degrees, its image circle cut by the frame's top and bottom): no p.
    write("fisheye_room.png", cv::ld::renderFisheyeRoom(cv::ld::FisheyeRoomParams()).image);
    write("one_pixel.png", cv::Mat(1, 1, CV_8UC1, cv::Scalar(100)));
    write("uniform.png", cv::Mat(240, 320, CV_8UC3, cv::Scalar(90, 120, 150)));
    std::ofstream(dir + "/empty.png").flush();
    std::ofstream(dir + "/text.png") << "this is not a PNG image\n";
    return 0;
}
