// The entry point of the module's tests (opencv_contrib layout: test/test_main.cpp): OpenCV's test
// main inside OpenCV, GoogleTest's standalone (test_precomp.hpp).
#include "test_precomp.hpp"

CV_TEST_MAIN("ld")
