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

#include <sstream>

// OpenCV 4.6 bundles a GoogleTest older than the tests' (1.10 names, GTEST_SKIP). Its EXPECT_EQ
// looks for a null literal in sizeof(), where a lambda may not stand before C++20; the tests
// compare no null literal, and GoogleTest has this definition for compilers without the test.
#undef GTEST_IS_NULL_LITERAL_
#define GTEST_IS_NULL_LITERAL_(x) false
#ifndef INSTANTIATE_TEST_SUITE_P
#define INSTANTIATE_TEST_SUITE_P INSTANTIATE_TEST_CASE_P
#endif
#ifndef GTEST_SKIP
namespace opencv_test {
namespace ld_skip {
//! The message of `GTEST_SKIP() << ...`.
struct Message
{
    std::ostringstream text;
    template <typename T>
    Message& operator<<(const T& v)
    {
        text << v;
        return *this;
    }
};
//! Ends the test as OpenCV's tests skip: a SkipTestException with the message.
struct Skip
{
    [[noreturn]] void operator=(const Message& m) const { throw cvtest::SkipTestException(m.text.str()); }
};
} // namespace ld_skip
} // namespace opencv_test
#define GTEST_SKIP() return ::opencv_test::ld_skip::Skip() = ::opencv_test::ld_skip::Message()
#endif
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
