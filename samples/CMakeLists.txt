# Sample programs. ld_correct is the main one (its contract is in DESIGN.md).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(ld_correct ld_correct.cpp cli_output.cpp cli_output.hpp)
target_link_libraries(ld_correct PRIVATE ld opencv_imgcodecs)
install(TARGETS ld_correct RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ld_video needs videoio (libopencv-dev has it; a minimal OpenCV may not).
find_package(OpenCV 4 QUIET COMPONENTS videoio)
if(TARGET opencv_videoio)
  add_executable(ld_video ld_video.cpp)
  target_link_libraries(ld_video PRIVATE ld opencv_videoio opencv_imgproc)
  install(TARGETS ld_video RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "opencv_videoio not found: ld_video is not built")
endif()
