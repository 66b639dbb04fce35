// Uses the installed ld: renders a distorted scene, estimates its model, corrects it, saves and
// reloads the model. Exit code 0 when the recovered p is within 0.01 of the truth.
#include <opencv2/ld.hpp>

#include <cmath>
#include <cstdio>
#include <string>

int main(int argc, char** argv)
{
    const std::string modelPath = argc > 1 ? argv[1] : "consumer_model.yml";
    cv::ld::SyntheticSceneParams sp;
    sp.p = 0.77;
    cv::ld::DivisionModel truth;
    const cv::Mat image = cv::ld::renderDistortedScene(sp, truth);

    cv::ld::EstimationReport report;
    const cv::ld::DivisionModel model = cv::ld::estimateDivisionModel(image, cv::ld::EstimationParams(), &report);
    cv::Mat map1, map2, fixed;
    cv::ld::initUndistortDivisionMap(model, image.size(), CV_16SC2, map1, map2);
    cv::remap(image, fixed, map1, map2, cv::INTER_LINEAR);

    {
        cv::FileStorage fs(modelPath, cv::FileStorage::WRITE);
        fs << "model" << model;
    }
    cv::ld::DivisionModel back;
    cv::FileStorage(modelPath, cv::FileStorage::READ)["model"] >> back;

    std::printf("ld consumer: p = %.4f (truth %.2f), %d lines, reloaded k1 %s\n", report.p, sp.p, report.numLines,
                back.k1 == model.k1 ? "identical" : "DIFFERENT");
    return std::abs(report.p - sp.p) < 0.01 && back.k1 == model.k1 && fixed.size() == image.size() ? 0 : 1;
}
