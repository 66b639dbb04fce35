// Where the real photographs of the regression tests are: $LD_TEST_DATA, a folder that may be
// given relative to the project's root (as CI does with ../shared/data) or to the current folder;
// when it is unset, $OPENCV_TEST_DATA_PATH/ld (OpenCV's convention, opencv_extra/testdata/<module>).
#ifndef LD_TEST_DATA_HPP
#define LD_TEST_DATA_HPP

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <string>

namespace ld_test {

//! The image `name` from that folder, or an empty Mat when neither variable is set or the file
//! is not there (tests then skip, saying so).
inline cv::Mat loadTestImage(const std::string& name, int flags = cv::IMREAD_UNCHANGED)
{
    const char* dir = std::getenv("LD_TEST_DATA");
    std::string d = dir ? dir : "";
    if (d.empty())
    {
        const char* opencvData = std::getenv("OPENCV_TEST_DATA_PATH");
        if (!opencvData || !*opencvData)
            return cv::Mat();
        d = std::string(opencvData) + "/ld";
    }
    cv::Mat img = cv::imread(d + "/" + name, flags);
#ifdef LD_SOURCE_DIR
    if (img.empty() && d[0] != '/')
        img = cv::imread(std::string(LD_SOURCE_DIR) + "/" + d + "/" + name, flags);
#endif
    return img;
}

} // namespace ld_test

#endif
