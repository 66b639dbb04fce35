// ld_correct's joint estimates: --joint (one model from every input), and the first photos of a
// new camera of --camera-cache; each image of one is then corrected with its model.
#ifndef LD_SAMPLES_CLI_JOINT_ESTIMATE_HPP
#define LD_SAMPLES_CLI_JOINT_ESTIMATE_HPP

#include "cli_batch_run.hpp"
#include "cli_correct_options.hpp"
#include "cli_input_result.hpp"

#include <opencv2/core.hpp>
#include <opencv2/ld.hpp>

#include <vector>

namespace ld_cli {

/** One model from @p batch (the images of inputs @p used; @p images is indexed by input), then
each of them corrected with it. False (and their failures set) when the estimate failed. */
bool jointEstimate(const Options& o, const std::vector<size_t>& used, const std::vector<cv::Mat>& batch,
                   const std::vector<cv::Mat>& images, bool many, std::vector<InputResult>& results,
                   Progress& progress, cv::ld::DivisionModel* modelOut);

/** --joint: every readable input of the first one's size feeds one estimate; each is then
corrected with that model. Inputs of another size fail alone, as unreadable ones do. */
void processJoint(const Options& o, std::vector<InputResult>& results, Progress& progress);

} // namespace ld_cli

#endif
