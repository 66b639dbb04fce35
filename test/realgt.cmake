# Accuracy on real lenses against their calibrated truth ($LD_TEST_DATA/realgt; skipped without), and
# on a rendered circular fisheye against its projection (ld_synthetic's fisheye room, always); and
# ld_make_realgt's calibration against a rendered camera (always) and the shared truths (with the data).
if(TARGET ld_realgt_eval)
  add_executable(ld_test_realgt ${CMAKE_CURRENT_SOURCE_DIR}/realgt_accuracy.cpp ${CMAKE_CURRENT_SOURCE_DIR}/realgt_calibration.cpp)
  target_compile_definitions(ld_test_realgt PRIVATE LD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                LD_MAKE_REALGT="$<TARGET_FILE:ld_make_realgt>")
  add_dependencies(ld_test_realgt ld_make_realgt)
  target_link_libraries(ld_test_realgt PRIVATE ld_realgt_eval ld_synthetic opencv_imgcodecs GTest::gtest GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(ld_test_realgt DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()
