// The tests' common header, as in every opencv_contrib module. The same test files build two ways:
//  - inside OpenCV (opencv_test_ld, ocv_define_module with BUILD_TESTS=ON): OpenCV's test
//    framework, opencv2/ts.hpp, which defines namespace opencv_test and CV_TEST_MAIN;
//  - standalone (ld_test_module, ld's own CMakeLists.txt): GoogleTest, with the same two names
//    defined here, so that a test file reads alike in both.
// Each test file includes this first and puts its tests in namespace opencv_test { namespace { .
#ifndef LD_TEST_PRECOMP_HPP
#define LD_TEST_PRECOMP_HPP

#ifdef __OPENCV_TESTS   // set by OpenCV's build for opencv_test_<module>
#include "opencv2/ts.hpp"
#else
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

namespace opencv_test {
using namespace cv;
} // namespace opencv_test

//! The tests' main(): OpenCV's reads its resource folder and options; this one GoogleTest's only.
#define CV_TEST_MAIN(resourcesubdir, ...)                                                         \
    int main(int argc, char** argv)                                                                \
    {                                                                                              \
        ::testing::InitGoogleTest(&argc, argv);                                                    \
        return RUN_ALL_TESTS();                                                                    \
    }
#endif

#include "opencv2/ld.hpp"

namespace opencv_test {
using namespace cv::ld;
} // namespace opencv_test

#endif
