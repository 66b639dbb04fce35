// The one place ld_correct writes images, and the protection of inputs and existing files.
#include "cli_image_writer.hpp"
#include "cli_paths.hpp"

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <set>
#include <sys/stat.h>
#include <utility>
#include <vector>

namespace ld_cli {

using namespace cv;

namespace {

//! (device, inode) of every input, to refuse an output that is one of them (whatever the path:
//! symbolic links, hard links, "./", a case-insensitive file system).
std::set<std::pair<dev_t, ino_t>>& inputFiles()
{
    static std::set<std::pair<dev_t, ino_t>> files;
    return files;
}

bool writeOverwrites = false; //!< --overwrite (or the demo, which rewrites its own files)
int writeQuality = -1;        //!< --quality

} // namespace

void protectInput(const std::string& path)
{
    struct stat st;
    if (stat(path.c_str(), &st) == 0)
        inputFiles().insert({ st.st_dev, st.st_ino });
}

void setOverwrite(bool overwrite) { writeOverwrites = overwrite; }

void setWriteQuality(int quality) { writeQuality = quality; }

void guardOutput(const std::string& path)
{
    struct stat st;
    if (stat(path.c_str(), &st) != 0)
        return;
    if (inputFiles().count({ st.st_dev, st.st_ino }))
        throw OutputRefused("output_is_input", "the output '" + path + "' is an input: refusing to overwrite it "
                                               "(choose another -o folder or a --suffix)");
    if (!writeOverwrites)
        throw OutputRefused("output_exists", "the output '" + path + "' exists (--overwrite replaces it)");
}

void writeImage(const std::string& path, const Mat& image)
{
    guardOutput(path);
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent) && !std::filesystem::create_directories(parent, ec) &&
        !std::filesystem::is_directory(parent))
        throw std::runtime_error("cannot create the output folder '" + parent.string() + "': " + ec.message());
    const std::string ext = lowercaseExtensionOf(path);
    const bool jpeg = isJpegPath(path), webp = ext == ".webp";
    std::vector<int> params;
    if (writeQuality > 0 && jpeg)
        params = { IMWRITE_JPEG_QUALITY, writeQuality };
    if (writeQuality > 0 && webp)
        params = { IMWRITE_WEBP_QUALITY, writeQuality };
    Mat out = image;
    // JPEG, WebP and BMP take 8 bits only: a 16-bit or float photo is written scaled to 8 bits.
    if ((jpeg || webp || ext == ".bmp") && out.depth() != CV_8U)
        out.convertTo(out, CV_8U, out.depth() == CV_16U ? 1.0 / 257.0 : (out.depth() == CV_32F ? 255.0 : 1.0));
    bool ok = false;
    try
    {
        ok = imwrite(path, out, params);
    }
    catch (const cv::Exception& e)
    {
        throw std::runtime_error("cannot write '" + path + "': " + e.err);
    }
    if (!ok)
        throw std::runtime_error("cannot write '" + path + "' (unknown extension, unwritable folder, or a format "
                                 "that does not take this image's depth/channels)");
}

} // namespace ld_cli
