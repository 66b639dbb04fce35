// The fitted model as the summary lines print it (cli_model_text.hpp).
#include "cli_model_text.hpp"

namespace ld_cli {

std::string modelFigure(const cv::ld::DivisionModel& m, int fittedModel)
{
    if (fittedModel == cv::ld::MODEL_K1)
        return cv::format("k1 = %.6g", m.k1);
    if (fittedModel == cv::ld::MODEL_K1K2)
        return cv::format("k1 = %.6g, k2 = %.6g (k1k2)", m.k1, m.k2);
    const std::string centre = cv::format("centre (%.1f, %.1f)", m.center.x, m.center.y);
    if (fittedModel == cv::ld::MODEL_K1_CENTER)
        return cv::format("k1 = %.6g, %s (k1-center)", m.k1, centre.c_str());
    return cv::format("k1 = %.6g, k2 = %.6g, %s (k1k2-center)", m.k1, m.k2, centre.c_str());
}

} // namespace ld_cli
