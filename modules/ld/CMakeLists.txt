# The ld module. Two ways in:
#  - inside an OpenCV build (OPENCV_EXTRA_MODULES_PATH=<ld>/modules): ocv_define_module;
#  - standalone, from ld's top-level CMakeLists.txt against the system OpenCV.
if(COMMAND ocv_define_module)
  set(the_description "Automatic lens distortion correction with one-parameter division models")
  ocv_define_module(ld opencv_core opencv_imgproc opencv_calib3d WRAP python)
  return()
endif()

file(GLOB LD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB LD_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/opencv2/*.hpp
                                       ${CMAKE_CURRENT_SOURCE_DIR}/include/opencv2/ld/*.hpp)

# Build-time configuration goes into a generated private header, never into the public ones.
set(LD_HAVE_CERES 0)
if(LD_WITH_CERES AND Ceres_FOUND)
  set(LD_HAVE_CERES 1)
endif()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/src/ld_config.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/ld_config.hpp @ONLY)

add_library(ld ${LD_SOURCES} ${LD_HEADERS})
add_library(ld::ld ALIAS ld)
set_target_properties(ld PROPERTIES OUTPUT_NAME opencv_ld VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(ld
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(ld PUBLIC opencv_core opencv_imgproc opencv_calib3d PRIVATE Eigen3::Eigen)
if(LD_HAVE_CERES)
  target_link_libraries(ld PRIVATE Ceres::ceres)
endif()

if(LD_BUILD_TESTS)
  file(GLOB LD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*.cpp)
  add_executable(ld_test_module ${LD_TEST_SOURCES})
  target_include_directories(ld_test_module PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
  target_link_libraries(ld_test_module PRIVATE ld opencv_imgcodecs GTest::gtest)
  include(GoogleTest)
  gtest_discover_tests(ld_test_module DISCOVERY_TIMEOUT 60)
endif()

if(LD_BUILD_PERF AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/perf/CMakeLists.txt)
  add_subdirectory(perf)
endif()
