// What one input of ld_correct produced (or why it failed): filled by the planning, the reading,
// the estimate and the writing, read by the JSON report, the summary and the model exports.
#ifndef LD_SAMPLES_CLI_INPUT_RESULT_HPP
#define LD_SAMPLES_CLI_INPUT_RESULT_HPP

#include "exif_metadata.hpp"

#include <opencv2/core.hpp>
#include <opencv2/ld.hpp>

#include <memory>
#include <string>

namespace ld_cli {

//! Failure of one input, with the exit code it maps to.
struct InputFailure
{
    int code;
    std::string status;
    std::string message;
};

//! Everything one input produced, for the JSON report and the summary.
struct InputResult
{
    std::string image;
    bool ok = false;
    InputFailure failure;
    cv::Size size;
    int channels = 0;
    cv::ld::DivisionModel model;
    cv::ld::EstimationReport report;
    bool estimated = false;
    //! --joint: the estimate this input took part in (shared by every input of it).
    std::shared_ptr<const cv::ld::JointEstimationReport> joint;
    //! --apply-model with a model saved for another size: that size (the model was rescaled).
    cv::Size rescaledFrom;
    //! Where its corrected image goes ("" none) and the subfolder of the outputs (--recursive).
    std::string output, relDir;
    bool planFailed = false; //!< refused before reading (its output is protected): not processed
    ExifInfo exif; //!< the input's EXIF (with Exiv2), copied into a JPEG output
    //! --camera-cache: its key for this photo and what the cache did (hit, estimated, no_camera).
    std::string cacheKey, cacheStatus;
    int cachePhotos = 0; //!< photos the cached model was estimated from
    double readMs = 0, estimateMs = 0, undistortMs = 0, writeMs = 0, totalMs = 0;
};

} // namespace ld_cli

#endif
