# The ld module. Two ways in:
#  - inside an OpenCV build (OPENCV_EXTRA_MODULES_PATH=<ld>/modules): ocv_define_module;
#  - standalone, from ld's top-level CMakeLists.txt against the system OpenCV.
if(COMMAND ocv_define_module)
  set(the_description "Automatic lens distortion correction with one-parameter division models")
  # OpenCV's build has no Ceres for its modules; the sources still include the private config
  # header, and ocv_define_module puts this binary dir on their include path.
  set(LD_HAVE_CERES 0)
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/src/ld_config.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/ld_config.hpp @ONLY)
  # test/synthetic's programs (make_*.cpp, each with its own main()) stay out of opencv_test_ld,
  # which ocv_define_module makes from every test/**.cpp.
  file(GLOB ld_synthetic_programs ${CMAKE_CURRENT_SOURCE_DIR}/test/synthetic/make_*.cpp)
  set_source_files_properties(${ld_synthetic_programs} PROPERTIES HEADER_FILE_ONLY ON)
  # The Hough kernels also for SSE4.1, chosen at run time, as in the standalone build.
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64|i.86)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/hough_kernels_sse41.cpp
                                PROPERTIES COMPILE_DEFINITIONS LD_WITH_SSE41_KERNELS=1)
  endif()
  ocv_define_module(ld opencv_core opencv_imgproc opencv_calib3d opencv_imgcodecs WRAP python)
  # With BUILD_TESTS / BUILD_PERF_TESTS (and ts among the modules), ocv_define_module has made
  # opencv_test_ld from test/**.cpp (the tests and the scene renderer of test/synthetic) and
  # opencv_perf_ld from perf/**.cpp (PERF_TEST_P). Both also read the private headers of src/ and
  # ld_config.hpp; the perf tests render their scenes with test/synthetic too. The real photographs
  # come from $LD_TEST_DATA or $OPENCV_TEST_DATA_PATH/ld (test/test_data.hpp).
  # ld is C++17 (if constexpr, aggregates with default member initializers), as its standalone
  # build; OpenCV 4.x compiles its modules as C++11 unless CMAKE_CXX_STANDARD says otherwise.
  foreach(ld_target opencv_ld opencv_test_ld opencv_perf_ld)
    if(TARGET ${ld_target})
      set_target_properties(${ld_target} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
    endif()
  endforeach()
  foreach(ld_test_target opencv_test_ld opencv_perf_ld)
    if(TARGET ${ld_test_target})
      ocv_target_include_directories(${ld_test_target} "${CMAKE_CURRENT_SOURCE_DIR}/src" "${CMAKE_CURRENT_SOURCE_DIR}/test"
                                     "${CMAKE_CURRENT_SOURCE_DIR}/test/synthetic" "${CMAKE_CURRENT_BINARY_DIR}")
      ocv_target_compile_definitions(${ld_test_target} PRIVATE LD_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")
    endif()
  endforeach()
  if(TARGET opencv_perf_ld)
    target_sources(opencv_perf_ld PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test/synthetic/synthetic_scene.cpp
                                          ${CMAKE_CURRENT_SOURCE_DIR}/test/synthetic/synthetic_layout.cpp)
  endif()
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

# Shared by default: an installed shared ld carries its private dependencies (Ceres) inside, so a
# consumer needs only OpenCV. BUILD_SHARED_LIBS, when set, or LD_BUILD_SHARED choose. Symbols keep
# the default visibility (CV_EXPORTS is visibility("default") anyway).
if(DEFINED BUILD_SHARED_LIBS)
  set(LD_BUILD_SHARED_DEFAULT ${BUILD_SHARED_LIBS})
else()
  set(LD_BUILD_SHARED_DEFAULT ON)
endif()
option(LD_BUILD_SHARED "Build libopencv_ld as a shared library (OFF: static)" ${LD_BUILD_SHARED_DEFAULT})
if(LD_BUILD_SHARED)
  set(LD_LIBRARY_TYPE SHARED)
else()
  set(LD_LIBRARY_TYPE STATIC)
endif()
add_library(ld ${LD_LIBRARY_TYPE} ${LD_SOURCES} ${LD_HEADERS})
# Two of the warnings OpenCV's own build adds when ld is built as a contrib module
# (scripts/build_opencv_contrib.sh), so that the standalone build meets them first.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(ld PRIVATE -Wshadow -Wmissing-declarations)
endif()

# The Hough row kernels compiled a second time for SSE4.1, chosen at run time on processors that
# have it (src/hough_kernels_sse41.cpp): x86 with GCC or Clang.
option(LD_SSE41_KERNELS "Also build the Hough kernels for SSE4.1 (x86), chosen at run time" ON)
set(LD_HAVE_SSE41_KERNELS OFF)
if(LD_SSE41_KERNELS AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64|i.86)$"
   AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(LD_HAVE_SSE41_KERNELS ON)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/hough_kernels_sse41.cpp
                              PROPERTIES COMPILE_DEFINITIONS LD_WITH_SSE41_KERNELS=1)
endif()
add_library(ld::ld ALIAS ld)
set_target_properties(ld PROPERTIES OUTPUT_NAME opencv_ld VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(ld
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(ld PUBLIC opencv_core opencv_imgproc opencv_calib3d opencv_imgcodecs PRIVATE Eigen3::Eigen)
if(LD_HAVE_CERES)
  target_link_libraries(ld PRIVATE Ceres::ceres)
endif()

# ld's private headers (src/: the table of parameters, the detail references of the Hough stage,
# ld_config.hpp) for ld's own C API, tests and tools; never installed nor exported.
add_library(ld_private_headers INTERFACE)
target_include_directories(ld_private_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR})

# The scene renderer of the tests, the benchmarks and ld_correct --demo (not part of ld).
add_subdirectory(test/synthetic)

if(LD_BUILD_TESTS)
  file(GLOB LD_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*.cpp)
  add_executable(ld_test_module ${LD_TEST_SOURCES})
  # test_hough_kernels.cpp builds both voting kernels through the library's internal header
  target_include_directories(ld_test_module PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)
  # test_data.hpp resolves a relative LD_TEST_DATA (CI: ../shared/data) against the project root
  target_compile_definitions(ld_test_module PRIVATE LD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(ld_test_module PRIVATE ld ld_private_headers ld_synthetic opencv_imgcodecs GTest::gtest)
  include(GoogleTest)
  gtest_discover_tests(ld_test_module DISCOVERY_TIMEOUT 60)
  # The same tests of the Hough stage on the baseline kernels, as a processor without SSE4.1 runs
  # them (OpenCV then reports no SSE4.1 to HoughAccumulator::create).
  add_test(NAME hough_baseline_kernels COMMAND ld_test_module --gtest_filter=*Hough*:*FastSearch*)
  set_tests_properties(hough_baseline_kernels PROPERTIES ENVIRONMENT "OPENCV_CPU_DISABLE=SSE4.1" TIMEOUT 600)
  if(LD_HAVE_SSE41_KERNELS)
    find_package(Python3 COMPONENTS Interpreter)
    if(Python3_Interpreter_FOUND)
      add_test(NAME hough_sse41_isolated
               COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/check_sse41_isolation.py
                       $<TARGET_OBJECTS:ld>
               COMMAND_EXPAND_LISTS)
      set_tests_properties(hough_sse41_isolated PROPERTIES SKIP_RETURN_CODE 77)
    endif()
  endif()
endif()

# The benchmarks of the standalone build (Google Benchmark: bin/ld_perf, doc/performance.md); perf/
# holds the PERF_TEST_P tests that OpenCV's build makes into opencv_perf_ld.
if(LD_BUILD_PERF AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
