# Sample programs. ld_correct is the main one (its contract is in DESIGN.md).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(ld_correct ld_correct.cpp cli_output.cpp cli_output.hpp)
target_link_libraries(ld_correct PRIVATE ld opencv_imgcodecs)
install(TARGETS ld_correct RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
