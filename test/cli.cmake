# End-to-end tests of the command-line programs (ld_correct, ld_video): exit codes, JSON keys,
# output files, saved models in every FileStorage format, the OpenCV export read by a program
# that knows only OpenCV, bad inputs, --joint, parallel batches and progress, video.
# Each test is one command line run by test/cli/check.py, which checks what it did.
if(NOT TARGET ld_correct)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(STATUS "python3 not found: the CLI end-to-end tests are not registered")
  return()
endif()

set(LD_CLI_DIR ${CMAKE_CURRENT_LIST_DIR}/cli)
set(W ${CMAKE_CURRENT_BINARY_DIR}/cli)
set(IN ${W}/in)
file(MAKE_DIRECTORY ${W}/in ${W}/out ${W}/demo ${W}/demo_default ${W}/demo_exhaustive ${W}/video ${W}/empty_folder)

add_executable(ld_cli_images ${LD_CLI_DIR}/make_images.cpp)
target_link_libraries(ld_cli_images PRIVATE ld ld_synthetic opencv_imgcodecs)
add_executable(ld_cli_opencv_undistort ${LD_CLI_DIR}/opencv_undistort.cpp)
# Deliberately not linked with ld: it stands for an existing OpenCV program.
target_link_libraries(ld_cli_opencv_undistort PRIVATE opencv_core opencv_calib3d opencv_imgcodecs)

set(CORRECT $<TARGET_FILE:ld_correct>)
set(CHECK ${Python3_EXECUTABLE} ${LD_CLI_DIR}/check.py)

#! ld_cli_test(NAME name [FIXTURES f...] [SETUP f] [DEPENDS t...] ARGS check.py arguments... -- command...)
function(ld_cli_test name)
  cmake_parse_arguments(T "" "SETUP" "FIXTURES;ARGS" ${ARGN})
  add_test(NAME cli_${name} COMMAND ${CHECK} ${T_ARGS})
  set(fixtures cli_images ${T_FIXTURES})
  set_tests_properties(cli_${name} PROPERTIES LABELS cli TIMEOUT 600 FIXTURES_REQUIRED "${fixtures}")
  if(T_SETUP)
    set_tests_properties(cli_${name} PROPERTIES FIXTURES_SETUP ${T_SETUP})
  endif()
endfunction()

add_test(NAME cli_images COMMAND ld_cli_images ${IN})
set_tests_properties(cli_images PROPERTIES FIXTURES_SETUP cli_images LABELS cli TIMEOUT 300)

# ---- help, version, the demo -------------------------------------------------------------------
ld_cli_test(help ARGS --stdout=--joint "--stdout=--apply-model FILE" "--stdout=--export-opencv FILE"
                      "--stdout=--jobs N" --stdout "Exit codes" -- ${CORRECT} --help)
ld_cli_test(version ARGS --stdout "^ld_correct [0-9]+\\.[0-9]+" -- ${CORRECT} --version)
ld_cli_test(demo ARGS --cwd ${W}/demo --json -
  --expect "near(d['model']['p'], 1.25, 0.02)" --expect "d['num_lines'] >= 10"
  --exists ${W}/demo/demo_distorted.png --exists ${W}/demo/demo_corrected.png --exists ${W}/demo/lines.png
  --exists ${W}/demo/score.png --exists ${W}/demo/edges.png --stderr "demo: wrote demo_corrected.png"
  -- ${CORRECT} --demo --json - --lines lines.png --score-plot score.png --edges edges.png)
# The demo's facade has over 25000 edge points: the default search scores part of the grid (null
# scores in the JSON) and finds the p0 of the exhaustive search, which scores all of it.
ld_cli_test(demo_default_search ARGS --cwd ${W}/demo_default --json -
  --expect "5 <= sum(s['score'] is not None for s in d['hough_scores']) < 12 and d['p0'] == 1.2"
  -- ${CORRECT} --demo -o default_search.png --json -)
ld_cli_test(demo_exhaustive_search ARGS --cwd ${W}/demo_exhaustive --json -
  --expect "all(s['score'] is not None for s in d['hough_scores']) and len(d['hough_scores']) == 31 and d['p0'] == 1.2"
  -- ${CORRECT} --demo -o exhaustive_search.png --json - --exhaustive-search)

# ---- a large photo: estimated halved, everything in its own pixels; --full-resolution -----------
ld_cli_test(large_photo_halved ARGS --json - --absent ${W}/out/large.png --absent ${W}/out/large_edges.png
  --absent ${W}/out/large_lines.png
  --expect "d['evidence']['working_size'] == [1000, 750] and (d['width'], d['height']) == (2000, 1500)"
  --expect "near(d['model']['p'], 0.87, 0.01) and near(d['model']['cx'], 999.5, 1e-9)"
  --expect "png_size('${W}/out/large_edges.png') == (2000, 1500) and png_size('${W}/out/large_lines.png') == (2000, 1500)"
  --expect "max(abs(l['distance']) for l in d['lines']) > 1300"
  --stderr "warning: the photo \\(2000x1500\\) was estimated at 1000x750, reduced 2 times"
  -- ${CORRECT} ${IN}/large.png -o ${W}/out/large.png --edges ${W}/out/large_edges.png
     --lines ${W}/out/large_lines.png --json -)
ld_cli_test(large_photo_full_resolution ARGS --json - --absent ${W}/out/large_full.png
  --expect "d['evidence']['working_size'] == [2000, 1500] and near(d['model']['p'], 0.87, 0.01)"
  --no-stderr "was estimated at"
  -- ${CORRECT} ${IN}/large.png -o ${W}/out/large_full.png --full-resolution --json -)

# ---- a circular fisheye: no p (null), kappa, the image circle, framed by --fov -------------------
ld_cli_test(circular_fisheye ARGS --json -
  --expect "d['model']['p'] is None and d['model']['kappa'] < -1 and d['uncertainty']['p_std'] is None"
  --expect "d['uncertainty']['kappa_std'] > 0 and d['image_circle']['radius'] > 400"
  --expect "abs(d['image_circle']['search_radius'] - 0.8 * d['image_circle']['radius']) < 1e-6"
  --expect "any(w.startswith('circular fisheye: ') for w in d['warnings'])"
  --exists ${W}/out/fisheye_room_fixed.png --stderr "kappa = -[0-9.]+ [+]- [0-9.]+ [(]no p"
  -- ${CORRECT} ${IN}/fisheye_room.png -o ${W}/out/fisheye_room_fixed.png --fov 100 --json - --overwrite)
ld_cli_test(fov_on_an_ordinary_lens ARGS --json -
  --expect "d['image_circle'] is None and d['model']['p'] > 0"
  --expect "any(w.startswith('--fov applies only to a lens whose singular circle') for w in d['warnings'])"
  -- ${CORRECT} ${IN}/cam_0.png -o ${W}/out/cam_0_fov.png --fov 100 --json - --overwrite)
ld_cli_test(fov_out_of_range ARGS --rc 2 --stderr "--fov must be in [(]0, 180[)] degrees"
  -- ${CORRECT} ${IN}/cam_0.png -o ${W}/out/cam_0_fov.png --fov 180)

# ---- one image: JSON keys (DESIGN.md's contract), numbers as numbers, the outputs -------------
set(keys "{'image','width','height','model','p0','error0','error','num_lines','num_points','timings_ms'} <= set(d)")
ld_cli_test(json_keys ARGS --json -
  --expect "${keys}"
  --expect "{'k1','cx','cy','p'} <= set(d['model'])"
  --expect "{'edges','hough','refine','undistort','total'} <= set(d['timings_ms'])"
  --expect "set(d['uncertainty']) == {'p_std','kappa_std','corner_px','image_px'} and 0 < d['uncertainty']['image_px'] < d['uncertainty']['corner_px']"
  --expect "all(isinstance(d[k], (int, float)) and not isinstance(d[k], bool) for k in ['width','height','p0','error0','error','num_lines','num_points'])"
  --expect "all(isinstance(v, (int, float)) for v in list(d['model'].values()) + list(d['timings_ms'].values()))"
  --expect "d['width'] == 640 and d['height'] == 480 and near(d['model']['p'], 0.73, 0.01)"
  --expect "near(d['model']['cx'], 319.5, 1e-9) and near(d['model']['cy'], 239.5, 1e-9)"
  --expect "d['error'] <= d['error0'] and d['num_points'] > d['num_lines'] > 0"
  --expect "len(d['hough_scores']) == 31 and len(d['lines']) == d['num_lines']"
  --exists ${W}/out/cam_0_fixed.png --absent ${W}/out/cam_0_fixed.png
  -- ${CORRECT} ${IN}/cam_0.png -o ${W}/out/cam_0_fixed.png --json -)
ld_cli_test(json_file ARGS --json ${W}/out/report.json --expect "d['image'].endswith('cam_1.png')"
  --expect "near(d['model']['p'], 0.73, 0.01) and d['channels'] == 3" --absent ${W}/out/report.json
  -- ${CORRECT} ${IN}/cam_1.png --json ${W}/out/report.json --quiet)

# ---- saved models: every FileStorage format, applied to a folder with no estimation ------------
foreach(ext yml json xml)
  ld_cli_test(save_model_${ext} SETUP cli_model_${ext} ARGS --exists ${W}/model.${ext} --absent ${W}/model.${ext}
    --json - --expect "near(d['model']['p'], 0.73, 0.01)"
    -- ${CORRECT} ${IN}/cam_0.png --save-model ${W}/model.${ext} --json - --quiet)
  ld_cli_test(apply_model_${ext} FIXTURES cli_model_${ext} cli_model_json ARGS --json -
    --expect "len(d) == 4 and all('p0' not in x and 'num_lines' not in x for x in d)"
    --expect "all(near(x['model']['k1'], json.load(open('${W}/model.json'))['model']['k1'], 1e-9 * abs(x['model']['k1'])) for x in d)"
    --expect "all(near(x['model']['p'], 0.73, 0.01) for x in d)"
    --expect "len(files('${W}/applied_${ext}/cam_*.png')) == 4"
    --stderr "corrected with the saved model"
    -- ${CORRECT} --apply-model ${W}/model.${ext} ${IN}/cam_0.png ${IN}/cam_1.png ${IN}/cam_2.png ${IN}/cam_3.png
       -o ${W}/applied_${ext} --json - --overwrite)
endforeach()
# a folder as input: every image in it, outputs into the -o folder
ld_cli_test(apply_model_folder FIXTURES cli_model_yml ARGS --json -
  --expect "len(d) == 4 and [os.path.basename(x['image']) for x in d] == ['cam_0.png', 'cam_1.png', 'cam_2.jpg', 'cam_3.png']"
  --expect "all(near(x['model']['p'], 0.73, 0.01) for x in d)"
  --expect "[os.path.basename(f) for f in files('${W}/applied_folder/*')] == ['cam_0.png', 'cam_1.png', 'cam_2.jpg', 'cam_3.png']"
  -- ${CORRECT} --apply-model ${W}/model.yml ${IN}/camera -o ${W}/applied_folder --json - --quiet --overwrite)
ld_cli_test(apply_model_empty_folder ARGS --rc 2 --stderr "holds no image file" -- ${CORRECT} --apply-model ${W}/model.yml ${W}/empty_folder)
ld_cli_test(apply_model_missing ARGS --rc 2 --stderr "cannot (open|read) the model file"
  -- ${CORRECT} --apply-model ${W}/no_such_model.yml ${IN}/cam_0.png)
ld_cli_test(apply_model_malformed ARGS --rc 2 --stderr "model file"
  -- ${CORRECT} --apply-model ${IN}/text.png ${IN}/cam_0.png)
ld_cli_test(apply_and_save ARGS --rc 2 --stderr "cannot be combined"
  -- ${CORRECT} --apply-model ${W}/model.yml --save-model ${W}/x.yml ${IN}/cam_0.png)

# ---- the OpenCV export, and an OpenCV-only program correcting held-out images with it -----------
ld_cli_test(export_opencv SETUP cli_export ARGS --json ${W}/camera.json
  --expect "d['rational']['distortion_model'] == 'rational_polynomial' and d['fisheye']['distortion_model'] == 'fisheye'"
  --expect "len(d['rational']['distortion_coefficients']['data']) == 8 and len(d['fisheye']['distortion_coefficients']['data']) == 4"
  --expect "len(d['rational']['camera_matrix']['data']) == 9 and d['rational']['image_width'] == 640"
  --expect "d['rational']['max_error_px'] < 0.05 and d['fisheye']['max_error_px'] < 0.05"
  --expect "{'fit_radius_px','rms_error_px','max_point_error_px','undistort_points_iterations'} <= set(d['rational'])"
  --exists ${W}/out/cam_0_export_ld.png
  -- ${CORRECT} ${IN}/cam_0.png --export-opencv ${W}/camera.json -o ${W}/out/cam_0_export_ld.png --quiet --overwrite)
# camera.yml: the same export as YAML, and ld's own correction of the held-out cam_2 with the
# model of cam_0, to compare cv::undistort's with.
add_test(NAME cli_export_opencv_yml COMMAND ${CHECK} --exists ${W}/camera.yml
  -- ${CORRECT} ${IN}/cam_0.png --export-opencv ${W}/camera.yml --save-model ${W}/export_model.yml --quiet)
set_tests_properties(cli_export_opencv_yml PROPERTIES LABELS cli TIMEOUT 600 FIXTURES_REQUIRED cli_images
                     FIXTURES_SETUP cli_export_yml)
ld_cli_test(held_out_ld SETUP cli_held_out FIXTURES cli_export_yml ARGS --exists ${W}/out/held_out_ld.png
  -- ${CORRECT} --apply-model ${W}/export_model.yml ${IN}/cam_2.png -o ${W}/out/held_out_ld.png --quiet --overwrite)
foreach(node rational fisheye)
  ld_cli_test(opencv_undistort_${node} FIXTURES cli_export_yml cli_held_out
    ARGS --stdout "${node}: .*coefficients" --stdout "mean \\|opencv - ld\\|"
    -- $<TARGET_FILE:ld_cli_opencv_undistort> ${W}/camera.yml ${node} ${IN}/cam_2.png
       ${W}/out/held_out_opencv_${node}.png ${W}/out/held_out_ld.png 2.0)
endforeach()

# ---- bad inputs: one-line message, exit code, JSON status ----------------------------------------
ld_cli_test(bad_missing_file ARGS --rc 1 --stderr "missing\\.png: no such file" --json -
  --expect "d['status'] == 'unreadable' and 'model' not in d" -- ${CORRECT} ${W}/missing.png --json -)
ld_cli_test(bad_empty_file ARGS --rc 1 --stderr "empty\\.png: not an image" --json - --expect "d['status'] == 'unreadable'"
  -- ${CORRECT} ${IN}/empty.png --json -)
ld_cli_test(bad_text_as_png ARGS --rc 1 --stderr "text\\.png: not an image" -- ${CORRECT} ${IN}/text.png)
ld_cli_test(bad_one_pixel ARGS --rc 1 --stderr "one_pixel\\.png: .*8x8" --json - --expect "d['status'] == 'invalid_image'"
  -- ${CORRECT} ${IN}/one_pixel.png --json -)
ld_cli_test(bad_uniform ARGS --rc 3 --stderr "uniform\\.png: no lines found" --json -
  --expect "d['status'] == 'no_lines'" -- ${CORRECT} ${IN}/uniform.png --json -)
foreach(case "canny-sigma:-1:canny" "max-lines:2.5:integer" "p-step:abc:expects a number" "p-min:-0.7:p"
             "alpha:2:alpha" "jobs:0:jobs" "min-length:0:min")
  string(REPLACE ":" ";" parts "${case}")
  list(GET parts 0 option)
  list(GET parts 1 value)
  list(GET parts 2 message)
  ld_cli_test(bad_param_${option} ARGS --rc 2 --stderr "${message}" -- ${CORRECT} ${IN}/cam_0.png --${option} ${value})
endforeach()
ld_cli_test(bad_unknown_option ARGS --rc 2 --stderr "unknown option '--frobnicate'" -- ${CORRECT} ${IN}/cam_0.png --frobnicate)
ld_cli_test(bad_no_input ARGS --rc 2 --stderr "no input image" -- ${CORRECT})
# ld_make_relensed_set's errors (its sets themselves are tested by ld_test_realgt, with the data)
if(TARGET ld_make_relensed_set)
  set(RELENS $<TARGET_FILE:ld_make_relensed_set>)
  ld_cli_test(relens_bad_option ARGS --rc 2 --stderr "unknown option '--frob'" -- ${RELENS} a b --frob)
  ld_cli_test(relens_bad_fov ARGS --rc 2 --stderr "--fov must be in \\(0, 179\\) degrees"
    -- ${RELENS} a b --fov 200)
  ld_cli_test(relens_one_folder ARGS --rc 2 --stderr "a source and an output folder are needed" -- ${RELENS} a)
  ld_cli_test(relens_not_a_set ARGS --rc 1 --stderr "${W}/no_set/gt.json: cannot be read \\(is ${W}/no_set a realgt set\\?\\)"
    --absent ${W}/relens_out -- ${RELENS} ${W}/no_set ${W}/relens_out)
endif()
# ld_make_realgt's errors (its calibrations are tested by ld_test_realgt: RealgtCalibration)
if(TARGET ld_make_realgt)
  set(MKGT $<TARGET_FILE:ld_make_realgt>)
  ld_cli_test(make_realgt_no_folder ARGS --rc 2 --stderr "a folder of chessboard photos is needed" -- ${MKGT})
  ld_cli_test(make_realgt_bad_pattern ARGS --rc 2
    --stderr "--pattern must be COLSxROWS inner corners, each from 2 to 100, got '9by6'" -- ${MKGT} ${IN} --pattern 9by6)
  ld_cli_test(make_realgt_bad_model ARGS --rc 2
    --stderr "--model must be auto, pinhole3, pinhole4, pinhole5, rational or fisheye, got 'k1'" -- ${MKGT} ${IN} --model k1)
  ld_cli_test(make_realgt_not_a_folder ARGS --rc 1 --stderr "${IN}/cam_0.png is not a folder" -- ${MKGT} ${IN}/cam_0.png)
  ld_cli_test(make_realgt_no_boards ARGS --rc 3 --absent ${IN}/gt.json
    --stderr "the board was found in 0 of [0-9]+ photos in ${IN}[;] a calibration needs at least 3"
    -- ${MKGT} ${IN} --pattern 13x11)
endif()
# a boolean parameter's switch (it turns it off) is an option like the others
ld_cli_test(one_parameter ARGS --json -
  --expect "d['fitted_model'] == 'k1' and near(d['model']['p'], 0.73, 0.01)"
  -- ${CORRECT} ${IN}/cam_0.png --one-parameter --json - --quiet)
# the joint estimate fits the extended models too (it refused them before)
if(LD_WITH_CERES)
  ld_cli_test(joint_extended_model ARGS --json - --expect "[x['fitted_model'] for x in d] == ['k1-center'] * 3"
    --expect "len(set((x['model']['cx'], x['model']['cy']) for x in d)) == 1 and d[0]['model']['cx'] != 319.5"
    --stderr "joint p = .*from 3 images, k1 = .*, centre \\([0-9.]+, [0-9.]+\\) \\(k1-center\\)"
    -- ${CORRECT} --joint ${IN}/few_0.png ${IN}/few_1.png ${IN}/few_2.png --model k1-center -o ${W}/joint_centre/
       --json - --overwrite)
  # k1 and k2 about the image centre: the centre stays where it is
  ld_cli_test(model_k1k2 ARGS --json - --expect "d['fitted_model'] == 'k1k2' and d['model']['cx'] == 319.5"
    --expect "d['model']['k2'] != 0 and near(d['model']['p'], 0.73, 0.05)"
    --stderr "k1 = .*, k2 = .* \\(k1k2\\)"
    -- ${CORRECT} ${IN}/cam_0.png --model k1k2 --json - -o ${W}/model_k1k2.png --overwrite)
else()
  # without Ceres the extended models are refused up front, saying how to get them
  ld_cli_test(joint_extended_model_needs_ceres ARGS --rc 2
    --stderr "the models k1-center, k1k2-center and k1k2 need Ceres, and this build of ld has none: rebuild ld with -DLD_WITH_CERES=ON"
    -- ${CORRECT} --joint ${IN}/few_0.png ${IN}/few_1.png ${IN}/few_2.png --model k1-center -o ${W}/joint_centre/
       --overwrite)
endif()
# several inputs with bad ones among them: the others are still processed, the largest code wins
ld_cli_test(mixed_inputs ARGS --rc 1 --json -
  --expect "len(d) == 5 and [('model' in x) for x in d] == [True, False, False, False, True]"
  --expect "[x.get('status') for x in d] == [None, 'unreadable', 'unreadable', 'unreadable', None]"
  --expect "len(files('${W}/mixed/*.png')) == 2" --stderr "missing\\.png: no such file"
  -- ${CORRECT} ${IN}/cam_0.png ${W}/missing.png ${IN}/text.png ${IN}/empty.png ${IN}/cam_1.png -o ${W}/mixed --json - --overwrite)
ld_cli_test(mixed_with_no_lines ARGS --rc 3 --json -
  --expect "'model' in d[0] and d[1]['status'] == 'no_lines'" --exists ${W}/mixed_nl/cam_3.png
  -- ${CORRECT} ${IN}/cam_3.png ${IN}/uniform.png -o ${W}/mixed_nl --json - --quiet --overwrite)

# ---- --joint -------------------------------------------------------------------------------------
ld_cli_test(joint SETUP cli_joint_model ARGS --json -
  --expect "len(d) == 3 and all(x['joint']['num_images'] == 3 for x in d)"
  --expect "len(set(x['model']['k1'] for x in d)) == 1 and near(d[0]['model']['p'], 0.83, 0.03)"
  --expect "sum(x['num_lines'] for x in d) == d[0]['joint']['num_lines'] and all(x['num_lines'] > 0 for x in d)"
  --expect "len(files('${W}/joint/few_?.png')) == 3 and len(files('${W}/joint/few_*_lines.png')) == 3"
  --exists ${W}/joint_model.yml --stderr "joint p = 0\\.8[0-9]+ .*from 3 images"
  -- ${CORRECT} --joint ${IN}/few_0.png ${IN}/few_1.png ${IN}/few_2.png -o ${W}/joint --lines ${W}/joint
     --json - --save-model ${W}/joint_model.yml --overwrite)
ld_cli_test(joint_size_mismatch ARGS --rc 1 --json -
  --expect "d[1]['status'] == 'size_mismatch' and 'model' in d[0] and 'model' in d[2]"
  --expect "d[0]['joint']['num_images'] == 2" --stderr "small\\.png: --joint needs images of one size"
  -- ${CORRECT} --joint ${IN}/cam_0.png ${IN}/small.png ${IN}/cam_1.png --json -)
ld_cli_test(joint_no_lines ARGS --rc 3 --stderr "no lines found" --json - --expect "all(x['status'] == 'no_lines' for x in d)"
  -- ${CORRECT} --joint ${IN}/uniform.png ${IN}/uniform.png --json -)

# ---- batches: parallel and serial agree; progress only on a terminal ------------------------------
set(batch ${IN}/cam_0.png ${IN}/cam_1.png ${IN}/cam_2.png ${IN}/cam_3.png ${IN}/few_0.png ${IN}/small.png)
ld_cli_test(batch_parallel SETUP cli_batch ARGS --json ${W}/batch_parallel.json --expect "len(d) == 6"
  --expect "len(files('${W}/batch_parallel/*.png')) >= 5"
  -- ${CORRECT} ${batch} --jobs 2 -o ${W}/batch_parallel --json ${W}/batch_parallel.json --overwrite)
ld_cli_test(batch_serial_agrees FIXTURES cli_batch ARGS --json -
  --expect "[x.get('model') for x in d] == [x.get('model') for x in json.load(open('${W}/batch_parallel.json'))]"
  -- ${CORRECT} ${batch} --jobs 1 --json - --quiet)
find_program(LD_SCRIPT_PROGRAM script)
if(LD_SCRIPT_PROGRAM)
  ld_cli_test(progress_on_terminal ARGS --tty --stderr "\\[1/3\\]" --stderr "\\[3/3\\]"
    -- ${CORRECT} ${IN}/cam_0.png ${IN}/cam_1.png ${IN}/cam_2.png -o ${W}/progress --overwrite)
endif()
ld_cli_test(no_progress_in_logs ARGS --no-stderr "\\r" --no-stderr "\\[1/3\\]" --stderr "cam_2\\.png: p = "
  -- ${CORRECT} ${IN}/cam_0.png ${IN}/cam_1.png ${IN}/cam_2.png -o ${W}/no_progress --overwrite)

# ---- ld_video ------------------------------------------------------------------------------------
if(TARGET ld_video)
  set(VIDEO $<TARGET_FILE:ld_video>)
  ld_cli_test(video_demo SETUP cli_video ARGS --cwd ${W}/video --json -
    --expect "near(d['model']['p'], 0.9, 0.03) and d['frames'] == 48 and len(d['sampled_frames']) == 8"
    --expect "len(d['lines_per_frame']) == 8 and d['num_lines'] == sum(d['lines_per_frame'])"
    --expect "{'estimate','maps','correct','total'} <= set(d['timings_ms'])"
    --exists ${W}/video/demo_distorted.avi --exists ${W}/video/demo_corrected.avi --exists ${W}/video/video_model.yml
    -- ${VIDEO} --demo --alpha 0 --json - --save-model video_model.yml)
  # The corrected video has straight lines: estimating again finds (almost) no distortion.
  ld_cli_test(video_corrected_is_straight FIXTURES cli_video ARGS --cwd ${W}/video --json -
    --expect "abs(d['model']['p']) < 0.05" --exists ${W}/video/again.avi
    -- ${VIDEO} demo_corrected.avi -o again.avi --samples 4 --json -)
  ld_cli_test(video_apply_model FIXTURES cli_video ARGS --cwd ${W}/video --json -
    --expect "d['estimated'] is False and d['frames'] == 48 and near(d['model']['p'], 0.9, 0.03)"
    --exists ${W}/video/applied.avi --stderr "corrected 48 frames with the saved model"
    -- ${VIDEO} demo_distorted.avi -o applied.avi --apply-model video_model.yml --json -)
  ld_cli_test(video_missing ARGS --rc 1 --stderr "cannot open the video" -- ${VIDEO} ${W}/missing.avi -o ${W}/x.avi)
  ld_cli_test(video_not_a_video ARGS --rc 1 --stderr "ld_video: " -- ${VIDEO} ${IN}/text.png -o ${W}/x.avi)
  ld_cli_test(video_bad_samples ARGS --rc 2 --stderr=--samples -- ${VIDEO} ${W}/x.avi -o ${W}/y.avi --samples 0)
  ld_cli_test(video_no_output ARGS --rc 2 --stderr "no output" -- ${VIDEO} ${W}/x.avi)
endif()
