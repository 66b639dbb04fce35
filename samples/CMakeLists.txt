# Sample programs. ld_correct is the main one (its contract is in DESIGN.md).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
# ld_correct.cpp is main(); the cli_*.cpp files hold one step each (README, Layout).
add_executable(ld_correct ld_correct.cpp
  cli_correct_options.cpp cli_correct_options.hpp cli_correct_usage.cpp
  cli_options.cpp cli_options.hpp cli_paths.cpp cli_paths.hpp
  cli_batch_plan.cpp cli_batch_plan.hpp cli_image_writer.cpp cli_image_writer.hpp
  cli_input_result.hpp cli_process_image.cpp cli_process_image.hpp
  cli_batch_run.cpp cli_batch_run.hpp cli_joint_estimate.cpp cli_joint_estimate.hpp
  cli_camera_cache.cpp cli_camera_cache.hpp cli_model_export.cpp cli_model_export.hpp
  cli_report.hpp cli_report_json.cpp cli_report_summary.cpp cli_model_text.cpp cli_model_text.hpp
  cli_output.cpp cli_output.hpp cli_demo.cpp cli_demo.hpp)
target_link_libraries(ld_correct PRIVATE ld ld_synthetic opencv_imgcodecs)  # ld_synthetic: --demo
install(TARGETS ld_correct RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# EXIF (orientation, camera make/model/focal length for --camera-cache, kept in JPEG outputs)
# through Exiv2 from Debian's libexiv2-dev; optional.
option(LD_WITH_EXIV2 "ld_correct keeps EXIF metadata and keys its camera cache by it (needs Exiv2)" ON)
target_sources(ld_correct PRIVATE exif_metadata.cpp exif_metadata.hpp)
set(LD_HAVE_EXIV2 0)
if(LD_WITH_EXIV2)
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(EXIV2 QUIET IMPORTED_TARGET GLOBAL exiv2)
  endif()
  if(EXIV2_FOUND)
    set(LD_HAVE_EXIV2 1)
    target_link_libraries(ld_correct PRIVATE PkgConfig::EXIV2)
    message(STATUS "Exiv2 ${EXIV2_VERSION}: ld_correct keeps EXIF metadata (orientation, camera, date) and keys --camera-cache by it")
  else()
    message(STATUS "Exiv2 not found (install libexiv2-dev, or -DLD_WITH_EXIV2=OFF to silence this): ld_correct "
                   "writes JPEG outputs without the input's EXIF and --camera-cache has no camera to key by")
  endif()
endif()
target_compile_definitions(ld_correct PRIVATE LD_HAVE_EXIV2=${LD_HAVE_EXIV2})
set(LD_HAVE_EXIV2 ${LD_HAVE_EXIV2} PARENT_SCOPE)

# ld_video needs videoio (libopencv-dev has it; a minimal OpenCV may not).
find_package(OpenCV 4 QUIET COMPONENTS videoio)
if(TARGET opencv_videoio)
  add_executable(ld_video ld_video.cpp cli_options.cpp cli_options.hpp cli_model_text.cpp cli_model_text.hpp)
  target_link_libraries(ld_video PRIVATE ld ld_synthetic opencv_videoio opencv_imgproc)  # ld_synthetic: --demo
  install(TARGETS ld_video RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "opencv_videoio not found: ld_video is not built")
endif()

# The accuracy benchmark on real lenses with a calibrated truth (doc/accuracy.md), and the
# figures it computes as a small library that the real-lens accuracy tests share.
find_package(OpenCV 4 REQUIRED COMPONENTS calib3d)
add_library(ld_realgt_eval STATIC realgt_eval.cpp realgt_eval.hpp relens.cpp relens.hpp
  calibrate_set.cpp calibrate_set.hpp)
target_include_directories(ld_realgt_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ld_realgt_eval PUBLIC ld opencv_calib3d)
add_executable(ld_eval_real ld_eval_real.cpp)
target_link_libraries(ld_eval_real PRIVATE ld_realgt_eval opencv_imgcodecs)
# A calibrated set seen through another lens (relens.hpp): lenses the project has no photos of.
add_executable(ld_make_relensed_set ld_make_relensed_set.cpp cli_options.cpp cli_options.hpp)
target_link_libraries(ld_make_relensed_set PRIVATE ld_realgt_eval opencv_imgcodecs)
# A realgt set from anyone's chessboard photos (calibrate_set.hpp): a truth to measure ld on that camera.
add_executable(ld_make_realgt ld_make_realgt.cpp cli_options.cpp cli_options.hpp)
target_link_libraries(ld_make_realgt PRIVATE ld_realgt_eval opencv_imgcodecs)

# --version of every program: the project's version.
foreach(t ld_correct ld_video ld_eval_real ld_make_relensed_set ld_make_realgt)
  if(TARGET ${t})
    target_compile_definitions(${t} PRIVATE LD_VERSION="${PROJECT_VERSION}")
  endif()
endforeach()
