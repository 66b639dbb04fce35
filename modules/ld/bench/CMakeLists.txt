# Benchmarks of ld (Google Benchmark): every bench/*.cpp goes into one program, bin/ld_perf.
# The files register benchmarks only (no main()): the program links benchmark::benchmark_main.
# bench/run_benchmarks.sh runs it and writes the Markdown tables of doc/performance.md.
# The default search of p against the exhaustive one on 300 or 400 rendered scenes (the
# validation doc/performance.md quotes); needs no Google Benchmark.
add_executable(ld_validate_search ${CMAKE_CURRENT_SOURCE_DIR}/tools/ld_validate_search.cpp)
# It compares the fast search with houghScoreAtP, a private reference of src/improved_hough.hpp.
target_link_libraries(ld_validate_search PRIVATE ld ld_private_headers ld_synthetic)
set_target_properties(ld_validate_search PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "ld: Google Benchmark not found (install libbenchmark-dev): the benchmarks (ld_perf) are not built")
  return()
endif()

file(GLOB LD_PERF_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ld_perf ${LD_PERF_SOURCES})
target_include_directories(ld_perf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ld_perf PRIVATE ld ld_synthetic opencv_imgcodecs benchmark::benchmark benchmark::benchmark_main)
set_target_properties(ld_perf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# The benchmarks' scene as an image file, for the peak-memory measurements of run_benchmarks.sh.
add_executable(ld_perf_scene ${CMAKE_CURRENT_SOURCE_DIR}/tools/ld_perf_scene.cpp)
target_link_libraries(ld_perf_scene PRIVATE ld ld_synthetic opencv_imgcodecs)
set_target_properties(ld_perf_scene PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
