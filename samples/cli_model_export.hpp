// ld_correct's model files: --apply-model reads one, --save-model writes one, and --export-opencv,
// --export-lensfun, --export-pto, --export-ffmpeg, --export-stmap convert the model for other tools
// (doc/workflows.md).
#ifndef LD_SAMPLES_CLI_MODEL_EXPORT_HPP
#define LD_SAMPLES_CLI_MODEL_EXPORT_HPP

#include "cli_correct_options.hpp"
#include "cli_input_result.hpp"

#include <opencv2/core.hpp>
#include <opencv2/ld.hpp>

#include <string>
#include <vector>

namespace ld_cli {

/** The model saved in @p path (by --save-model or ld_video), and in @p imageSize the image size it
was made for when the file has it; a usage error when the file cannot be read. */
cv::ld::DivisionModel readModel(const std::string& path, cv::Size* imageSize = nullptr);

/** Writes the model files asked for (--save-model, --export-*) from the first input estimated
successfully; EXIT_INPUT (and the reason on stderr) when there is none or a file cannot be
written, else EXIT_OK. */
int writeModelFiles(const Options& o, const std::vector<InputResult>& results);

} // namespace ld_cli

#endif
