// One input of ld_correct from its file to its outputs: read it (upright by its EXIF orientation),
// estimate its model or take the given one, correct it, write the corrected image and the edge,
// line and score pictures; every failure becomes the input's InputFailure.
#ifndef LD_SAMPLES_CLI_PROCESS_IMAGE_HPP
#define LD_SAMPLES_CLI_PROCESS_IMAGE_HPP

#include "cli_correct_options.hpp"
#include "cli_input_result.hpp"

#include <opencv2/core.hpp>
#include <opencv2/ld.hpp>

#include <string>

namespace ld_cli {

//! Milliseconds of a monotonic clock, for the timings of the report.
double nowMs();

//! The failure an estimate's exception means (no lines, not implemented, a bad image).
InputFailure failureOf(const cv::Exception& e);

//! The message of an estimate refused by --require-reliable: its reasons.
std::string unreliableMessage(const cv::ld::EstimationReport& report);

/** Estimates (or, with @p fixedModel, applies) the model of @p image, the input @p name, and writes
its outputs (r.output, --edges, --lines, --score-plot); @p many: several inputs, outputs named in
folders. Failures of the estimate or the correction are in r.failure; a write failure throws. */
void processImage(const Options& o, const std::string& name, const cv::Mat& image, bool many, InputResult& r,
                  const cv::ld::DivisionModel* fixedModel);

//! Reads input @p path into @p image; false (and r.failure says why) when it cannot.
bool readInput(const std::string& path, InputResult& r, cv::Mat& image);

//! processImage, with anything it throws turned into this input's failure.
void processReadImage(const Options& o, const std::string& path, const cv::Mat& image, bool many, InputResult& r,
                      const cv::ld::DivisionModel* fixedModel);

//! readInput then processReadImage, unless the planning refused the input.
void processInput(const Options& o, const std::string& path, bool many, InputResult& r,
                  const cv::ld::DivisionModel* fixedModel);

} // namespace ld_cli

#endif
