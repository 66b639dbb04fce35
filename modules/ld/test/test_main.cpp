// GoogleTest entry point of the module's tests (opencv_contrib layout: test/test_main.cpp).
#include <gtest/gtest.h>

int main(int argc, char** argv)
{
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
