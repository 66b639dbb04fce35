// ld_correct --demo: a distorted synthetic facade rendered, written and corrected, so that the
// program can be tried without a photograph.
#ifndef LD_SAMPLES_CLI_DEMO_HPP
#define LD_SAMPLES_CLI_DEMO_HPP

#include "cli_correct_options.hpp"
#include "cli_input_result.hpp"

#include <opencv2/ld.hpp>

namespace ld_cli {

/** Renders demo_distorted.png and corrects it into -o (demo_corrected.png by default; --alpha 0
unless given), with @p fixedModel when --apply-model gave one; its result for the reports. */
InputResult runDemo(Options& o, const cv::ld::DivisionModel* fixedModel);

} // namespace ld_cli

#endif
