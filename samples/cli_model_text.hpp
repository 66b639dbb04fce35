// The fitted model as the summary lines of ld_correct and ld_video print it.
#ifndef LD_CLI_MODEL_TEXT_HPP
#define LD_CLI_MODEL_TEXT_HPP

#include <opencv2/ld.hpp>
#include <string>

namespace ld_cli {

//! "k1 = ..." and, for the extended models, k2 and the centre with the model's name.
std::string modelFigure(const cv::ld::DivisionModel& m, int fittedModel);

} // namespace ld_cli

#endif
