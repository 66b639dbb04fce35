// Where the real photographs of the regression tests are: $LD_TEST_DATA, a folder that may be
// given relative to the project's root (as CI does with ../shared/data) or to the current folder.
#ifndef LD_TEST_DATA_HPP
#define LD_TEST_DATA_HPP

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <string>

namespace ld_test {

//! The image `name` from $LD_TEST_DATA, or an empty Mat when the variable is unset or the file
//! is not there (tests then skip, saying so).
inline cv::Mat loadTestImage(const std::string& name, int flags = cv::IMREAD_UNCHANGED)
{
    const char* dir = std::getenv("LD_TEST_DATA");
    if (!dir || !*dir)
        return cv::Mat();
    const std::string d(dir);
    cv::Mat img = cv::imread(d + "/" + name, flags);
#ifdef LD_SOURCE_DIR
    if (img.empty() && d[0] != '/')
        img = cv::imread(std::string(LD_SOURCE_DIR) + "/" + d + "/" + name, flags);
#endif
    return img;
}

} // namespace ld_test

#endif
