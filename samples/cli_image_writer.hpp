// Every image ld_correct writes goes through writeImage, so that no output replaces an input or
// (without --overwrite) an existing file, whatever path names it; see DESIGN.md, exit code 5.
#ifndef LD_SAMPLES_CLI_IMAGE_WRITER_HPP
#define LD_SAMPLES_CLI_IMAGE_WRITER_HPP

#include <opencv2/core.hpp>

#include <stdexcept>
#include <string>

namespace ld_cli {

//! An output refused to protect a file (exit code 5), with its JSON status.
struct OutputRefused : std::runtime_error
{
    OutputRefused(const std::string& status_, const std::string& message) : std::runtime_error(message), status(status_)
    {
    }
    std::string status;
};

//! Records @p path as an input: no output may be written over it.
void protectInput(const std::string& path);
//! --overwrite (or the demo, which rewrites its own files): existing outputs are replaced.
void setOverwrite(bool overwrite);
//! --quality: the JPEG / WebP quality (-1: OpenCV's default).
void setWriteQuality(int quality);

//! Throws OutputRefused when writing @p path would replace an input or (without --overwrite) a file.
void guardOutput(const std::string& path);

/** Writes @p image to @p path (guardOutput first; its folders created as needed; scaled to 8 bits
for a format that takes only those); std::runtime_error when it cannot. */
void writeImage(const std::string& path, const cv::Mat& image);

} // namespace ld_cli

#endif
