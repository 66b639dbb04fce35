# End-to-end tests of the workflows of issue 16: models that travel to other image sizes, batches
# that lose nothing, metadata kept, the camera cache, exports to other tools, programs that behave.
# Registered after cli.cmake (its ld_cli_test, CHECK, CORRECT, W and IN are used here).
if(NOT TARGET ld_correct OR NOT COMMAND ld_cli_test)
  return()
endif()

set(WF ${W}/wf)
set(JSON_RUNS ${Python3_EXECUTABLE} ${LD_CLI_DIR}/json_runs.py)
add_executable(ld_cli_workflow_images ${LD_CLI_DIR}/make_workflow_images.cpp)
target_link_libraries(ld_cli_workflow_images PRIVATE ld ld_synthetic opencv_imgcodecs)
if(LD_HAVE_EXIV2)
  target_link_libraries(ld_cli_workflow_images PRIVATE PkgConfig::EXIV2)
endif()
target_compile_definitions(ld_cli_workflow_images PRIVATE LD_HAVE_EXIV2=$<BOOL:${LD_HAVE_EXIV2}>)
add_test(NAME cli_workflow_images COMMAND ld_cli_workflow_images ${WF}/in)
set_tests_properties(cli_workflow_images PROPERTIES FIXTURES_SETUP cli_workflow_images LABELS cli TIMEOUT 300)

# ---- models that travel: a saved model knows its image size -------------------------------------
# model.yml was saved for 640x480: on a 320x240 image k1 is 4x, the centre that image's centre.
ld_cli_test(model_rescaled FIXTURES cli_model_yml cli_model_json ARGS --json -
  --expect "d['model_rescaled_from'] == [640, 480] and d['width'] == 320"
  --expect "near(d['model']['k1'], 4 * json.load(open('${W}/model.json'))['model']['k1'], 1e-9 * abs(d['model']['k1']))"
  --expect "near(d['model']['cx'], 159.5, 1e-9) and near(d['model']['cy'], 119.5, 1e-9) and near(d['model']['p'], 0.724, 0.01)"
  --stderr "rescaled from 640x480 to 320x240" --absent ${W}/out/small_rescaled.png --exists ${W}/out/small_rescaled.png
  -- ${CORRECT} --apply-model ${W}/model.yml ${IN}/small.png -o ${W}/out/small_rescaled.png --json -)
# ... and the rescaled model is the one an estimate on the larger photo finds (same lens, 1280x960)
ld_cli_test(model_rescaled_matches_estimate FIXTURES cli_model_json cli_workflow_images ARGS --json -
  --expect "d[0]['model_rescaled_from'] == [640, 480] and near(d[0]['model']['p'], d[1]['model']['p'], 0.02)"
  --expect "abs(d[0]['model']['k1'] / d[1]['model']['k1'] - 1) < 0.05"
  -- ${JSON_RUNS} ${CORRECT} --apply-model ${W}/model.json ${WF}/in/scale/big.png --json - --quiet
     --next ${CORRECT} ${WF}/in/scale/big.png --json - --quiet)
ld_cli_test(model_other_aspect_refused FIXTURES cli_model_yml cli_workflow_images ARGS --rc 1 --json -
  --expect "d['status'] == 'size_mismatch'" --absent ${W}/out/wide_refused.png
  --stderr "made for a 640x480 image .* cannot be applied to a 640x360 image"
  -- ${CORRECT} --apply-model ${W}/model.yml ${WF}/in/scale/wide.png -o ${W}/out/wide_refused.png --json -)
if(TARGET ld_video)
  ld_cli_test(video_model_other_aspect_refused FIXTURES cli_video cli_model_yml ARGS --rc 1 --cwd ${W}/video
    --stderr "does not fit this video: .*640x480.*640x360"
    -- ${VIDEO} demo_distorted.avi -o refused.avi --apply-model ${W}/model.yml)
endif()

# ---- batches that lose nothing --------------------------------------------------------------------
set(B ${WF}/in/batch)
set(APPLY ${CORRECT} --apply-model ${W}/model.yml)
set(same_as_copy "open('${B}/victim.png', 'rb').read() == open('${B}/victim_copy.png', 'rb').read()")
ld_cli_test(batch_output_is_input FIXTURES cli_model_yml cli_workflow_images ARGS --rc 5 --json -
  --expect "d['status'] == 'output_is_input'" --expect "${same_as_copy}" --stderr "is an input: refusing"
  -- ${APPLY} ${B}/victim.png -o ${B}/victim.png --json - --overwrite)
# the same file by another path, and a folder written into itself
ld_cli_test(batch_output_is_input_other_path FIXTURES cli_model_yml cli_workflow_images ARGS --rc 5 --json -
  --expect "d['status'] == 'output_is_input'" --expect "${same_as_copy}"
  -- ${APPLY} ${B}/victim.png -o ${B}/../batch/./victim.png --json -)
ld_cli_test(batch_folder_into_itself FIXTURES cli_model_yml cli_workflow_images ARGS --rc 5 --json -
  --expect "[x['status'] for x in d] == ['output_is_input'] * 2" --expect "${same_as_copy}"
  -- ${APPLY} ${B} -o ${B} --json - --overwrite)
# output folders are created as needed
ld_cli_test(batch_creates_folders FIXTURES cli_model_yml cli_workflow_images ARGS --rmtree ${WF}/out/new
  --exists ${WF}/out/new/sub/victim.png -- ${APPLY} ${B}/victim.png -o ${WF}/out/new/sub/ --quiet)
ld_cli_test(batch_creates_folders_for_a_file FIXTURES cli_model_yml cli_workflow_images ARGS --rmtree ${WF}/out/deeper
  --exists ${WF}/out/deeper/and/deeper/fixed.png -- ${APPLY} ${B}/victim.png -o ${WF}/out/deeper/and/deeper/fixed.png --quiet)
# --recursive keeps the layout; without it, files of the same name collide and the second is refused
ld_cli_test(batch_recursive FIXTURES cli_model_yml cli_workflow_images ARGS --rmtree ${WF}/out/rec --json -
  --expect "len(d) == 4 and all('model' in x for x in d)"
  --expect "[f[len('${WF}/out/rec/'):] for f in files('${WF}/out/rec/**/*.*') + files('${WF}/out/rec/*.*')] == ['a/x.png', 'b/x.png', 'top.png']"
  --exists ${WF}/out/rec/a/deep/y.jpg
  -- ${APPLY} --recursive ${B}/tree -o ${WF}/out/rec --json -)
ld_cli_test(batch_not_recursive FIXTURES cli_model_yml cli_workflow_images ARGS --rmtree ${WF}/out/flat --json -
  --expect "d['image'].endswith('top.png') and 'model' in d" --exists ${WF}/out/flat/top.png
  -- ${APPLY} ${B}/tree -o ${WF}/out/flat/ --json -)
ld_cli_test(batch_collision FIXTURES cli_model_yml cli_workflow_images ARGS --rc 5 --rmtree ${WF}/out/coll --json -
  --expect "'model' in d[0] and d[1]['status'] == 'output_collision'" --stderr "is also the output of .*a/x\\.png"
  --exists ${WF}/out/coll/x.png
  -- ${APPLY} ${B}/tree/a/x.png ${B}/tree/b/x.png -o ${WF}/out/coll --json -)
# an existing output is kept unless --overwrite
ld_cli_test(batch_exists_first SETUP cli_batch_exists FIXTURES cli_model_yml cli_workflow_images
  ARGS --absent ${WF}/out/exists.png --exists ${WF}/out/exists.png
  -- ${APPLY} ${B}/victim.png -o ${WF}/out/exists.png --quiet)
ld_cli_test(batch_exists_refused FIXTURES cli_batch_exists cli_model_yml ARGS --rc 5 --json -
  --expect "d['status'] == 'output_exists'" --stderr "exists \\(--overwrite replaces it\\)"
  -- ${APPLY} ${B}/victim.png -o ${WF}/out/exists.png --json -)
ld_cli_test(batch_exists_overwrite FIXTURES cli_batch_exists cli_model_yml ARGS --json - --expect "'model' in d"
  -- ${APPLY} ${B}/victim.png -o ${WF}/out/exists.png --json - --overwrite)
set_tests_properties(cli_batch_exists_overwrite PROPERTIES DEPENDS cli_batch_exists_refused)
# --suffix, --format, --quality; without -o beside the input
ld_cli_test(batch_format_q95 SETUP cli_batch_q95 FIXTURES cli_model_yml cli_workflow_images ARGS --rmtree ${WF}/out/q95
  --exists ${WF}/out/q95/victim_fixed.jpg
  --expect "open('${WF}/out/q95/victim_fixed.jpg', 'rb').read(3) == b'\\xff\\xd8\\xff'"
  -- ${APPLY} ${B}/victim.png -o ${WF}/out/q95/ --suffix _fixed --format jpg --quality 95 --quiet)
ld_cli_test(batch_format_q40 FIXTURES cli_batch_q95 cli_model_yml ARGS --rmtree ${WF}/out/q40
  --exists ${WF}/out/q40/victim_fixed.jpg
  --expect "0 < os.path.getsize('${WF}/out/q40/victim_fixed.jpg') < 0.7 * os.path.getsize('${WF}/out/q95/victim_fixed.jpg')"
  -- ${APPLY} ${B}/victim.png -o ${WF}/out/q40/ --suffix _fixed --format .JPG --quality 40 --quiet)
ld_cli_test(batch_suffix_beside FIXTURES cli_model_yml cli_workflow_images ARGS --absent ${B}/beside/one_fixed.tif
  --exists ${B}/beside/one_fixed.tif -- ${APPLY} ${B}/beside/one.png --suffix _fixed --format tif --quiet)
ld_cli_test(batch_bad_format ARGS --rc 2 --stderr "cannot write 'xyz'" -- ${CORRECT} ${IN}/cam_0.png -o ${W}/x --format xyz)
ld_cli_test(batch_bad_quality ARGS --rc 2 --stderr "quality" -- ${CORRECT} ${IN}/cam_0.png -o ${W}/x.jpg --quality 0)
ld_cli_test(batch_format_disagrees ARGS --rc 2 --stderr "disagree" -- ${CORRECT} ${IN}/cam_0.png -o ${W}/x.png --format jpg)
ld_cli_test(batch_empty_suffix ARGS --rc 2 --stderr "over its input" -- ${CORRECT} ${IN}/cam_0.png --suffix=)

if(TARGET ld_eval_real)
  ld_cli_test(eval_real_bad_scale ARGS --rc 2 --stderr "^ld_eval_real: --scale must be a number in .0, 8., got 'x'"
    -- $<TARGET_FILE:ld_eval_real> ${IN} --scale x)
  # A set whose gt.json has no corners (a truth from elsewhere): its photos are scored, and the
  # pattern's columns say '-' rather than a straightness of 0. The truth is no distortion, so the
  # figure without correction is exactly 0.
  file(WRITE ${W}/evalset/gt.json [=[{"image_size": [320, 240], "model": "pinhole",
    "K": [[300, 0, 159.5], [0, 300, 119.5], [0, 0, 1]], "dist": [0, 0, 0, 0, 0],
    "coverage_radius_fraction": 1.0, "images": [{"file": "../in/small.png"}]}]=])
  ld_cli_test(eval_real_without_corners ARGS --stdout "no correction 0\\.00 px"
    --stdout "small\\.png +[-0-9. ]+ +100% +- > +- +- +- +[0-9]"
    -- $<TARGET_FILE:ld_eval_real> ${W}/evalset)
  # --sample draws N used photos (all where the set has no more), named with its seed
  ld_cli_test(eval_real_sample ARGS --stdout "sample: 1 of the 1 used photos .seed 7." --stdout "small\\.png "
    -- $<TARGET_FILE:ld_eval_real> ${W}/evalset --sample 3 --seed 7)
  ld_cli_test(eval_real_sample_and_limit ARGS --rc 2
    --stderr "^ld_eval_real: --limit and --sample choose the photos two ways: give one"
    -- $<TARGET_FILE:ld_eval_real> ${W}/evalset --sample 3 --limit 2)
  ld_cli_test(eval_real_seed_without_sample ARGS --rc 2
    --stderr "^ld_eval_real: --seed draws the photos of --sample: give --sample N too"
    -- $<TARGET_FILE:ld_eval_real> ${W}/evalset --seed 3)
  ld_cli_test(eval_real_bad_seed ARGS --rc 2 --stderr "^ld_eval_real: --seed must be an integer in .0, 4294967295., got '-1'"
    -- $<TARGET_FILE:ld_eval_real> ${W}/evalset --sample 2 --seed -1)
endif()

# ---- programs that behave: --version, ld_video checks its output first, no back-end chatter -------
foreach(prog ld_correct ld_video ld_eval_real ld_make_realgt)
  if(TARGET ${prog})
    ld_cli_test(version_${prog} ARGS --stdout "^${prog} ${PROJECT_VERSION} " -- $<TARGET_FILE:${prog}> --version)
  endif()
endforeach()
if(TARGET ld_video)
  # before any estimate (no "p = " summary), with what is wrong
  ld_cli_test(video_output_folder_missing FIXTURES cli_video ARGS --rc 1 --cwd ${W}/video
    --stderr "^ld_video: cannot write the video '/nonexistent/x.avi': the folder '/nonexistent' does not exist\n$"
    -- ${VIDEO} demo_distorted.avi -o /nonexistent/x.avi)
  ld_cli_test(video_output_container FIXTURES cli_video ARGS --rc 1 --cwd ${W}/video
    --stderr "^ld_video: cannot write the video 'x.xyz': no OpenCV video back-end writes this container"
    --no-stderr "GSTREAMER|CAP_IMAGES|ERROR:" --absent ${W}/video/x.xyz
    -- ${VIDEO} demo_distorted.avi -o x.xyz)
  ld_cli_test(video_output_is_input FIXTURES cli_video ARGS --rc 1 --cwd ${W}/video
    --stderr "is the input video" -- ${VIDEO} demo_distorted.avi -o ./demo_distorted.avi)
  # FFmpeg's and GStreamer's lines stay out of ld's message (OPENCV_LOG_LEVEL brings them back)
  ld_cli_test(video_no_backend_chatter ARGS --rc 1
    --stderr "^ld_video: the video '.*text\\.png' has no frame OpenCV can decode\n$"
    -- ${VIDEO} ${IN}/text.png -o ${W}/chatter.avi)
endif()

# ---- metadata kept: EXIF orientation applied on reading, JPEG outputs keep the EXIF --------------
if(LD_HAVE_EXIV2)
  set(EXIF $<TARGET_FILE:ld_cli_workflow_images> --print-exif)
  ld_cli_test(exif_orientation SETUP cli_exif_out FIXTURES cli_workflow_images ARGS --json -
    --absent ${WF}/out/turned.jpg --exists ${WF}/out/turned.jpg
    --expect "d['width'] == 360 and d['height'] == 480 and near(d['model']['p'], 0.73, 0.03)"
    --expect "d['exif'] == {'make': 'Example', 'model': 'Turned 1', 'focal_length': 24, 'orientation': 6}"
    -- ${CORRECT} ${WF}/in/meta/turned.jpg -o ${WF}/out/turned.jpg --json -)
  ld_cli_test(exif_kept FIXTURES cli_exif_out ARGS --json -
    --expect "d['Exif.Image.Make'] == 'Example' and d['Exif.Image.Model'] == 'Turned 1'"
    --expect "d['Exif.Photo.FocalLength'] == '24/1' and d['Exif.Photo.DateTimeOriginal'] == '2024:05:01 10:00:00'"
    --expect "d['Exif.Image.Orientation'] == '1'"
    --expect "d['Exif.Photo.PixelXDimension'] == '360' and d['Exif.Photo.PixelYDimension'] == '480'"
    -- ${EXIF} ${WF}/out/turned.jpg)
endif()

# ---- a camera cache: two cameras (EXIF make/model/focal length), their first photos estimated --
# jointly, the model reused for the rest and by the next run; --refresh-cache estimates again.
if(LD_HAVE_EXIV2)
  set(CAMS ${WF}/in/cameras)
  set(a_then_b "[os.path.basename(x['image'])[0] for x in d] == ['a'] * 5 + ['b'] * 5")
  ld_cli_test(camera_cache_first SETUP cli_camera_cache FIXTURES cli_workflow_images ARGS --json -
    --absent ${WF}/cameras.json --rmtree ${WF}/out/cache1 --exists ${WF}/cameras.json
    --expect "${a_then_b}"
    --expect "[x['camera_cache']['status'] for x in d] == (['estimated'] * 3 + ['hit'] * 2) * 2"
    --expect "all(x['camera_cache']['photos'] == 3 for x in d)"
    --expect "len(set(x['model']['k1'] for x in d[:5])) == 1 and len(set(x['model']['k1'] for x in d[5:])) == 1"
    --expect "near(d[0]['model']['p'], 0.5, 0.03) and near(d[5]['model']['p'], 1.0, 0.03)"
    --expect "d[0]['camera_cache']['key'] == 'CamCo|Alpha|18mm|480x360' and d[0]['joint']['num_images'] == 3"
    --expect "len(json.load(open('${WF}/cameras.json'))['cameras']) == 2"
    --expect "len(files('${WF}/out/cache1/*.jpg')) == 10"
    -- ${CORRECT} ${CAMS} --camera-cache ${WF}/cameras.json --cache-photos 3 -o ${WF}/out/cache1 --json -)
  ld_cli_test(camera_cache_reused FIXTURES cli_camera_cache ARGS --json - --rmtree ${WF}/out/cache2
    --expect "[x['camera_cache']['status'] for x in d] == ['hit'] * 10 and all('p0' not in x for x in d)"
    --expect "near(d[0]['model']['p'], 0.5, 0.03) and near(d[5]['model']['p'], 1.0, 0.03)"
    -- ${CORRECT} ${CAMS} --camera-cache ${WF}/cameras.json -o ${WF}/out/cache2 --json -)
  ld_cli_test(camera_cache_refresh FIXTURES cli_camera_cache ARGS --json - --rmtree ${WF}/out/cache3
    --expect "[x['camera_cache']['status'] for x in d] == ['estimated'] * 2 + ['hit'] * 3 + ['estimated'] * 2 + ['hit'] * 3"
    -- ${CORRECT} ${CAMS} --camera-cache ${WF}/cameras.json --cache-photos 2 --refresh-cache -o ${WF}/out/cache3 --json -)
  set_tests_properties(cli_camera_cache_refresh PROPERTIES DEPENDS cli_camera_cache_reused)
  # a photo without a camera in its EXIF is estimated alone and not cached
  ld_cli_test(camera_cache_no_camera FIXTURES cli_workflow_images ARGS --json -
    --expect "d['camera_cache']['status'] == 'no_camera' and 'p0' in d"
    -- ${CORRECT} ${WF}/in/batch/victim.png --camera-cache ${WF}/no_camera_cache.json --json -)
  ld_cli_test(camera_cache_with_joint ARGS --rc 2 --stderr "camera-cache" -- ${CORRECT} ${IN}/cam_0.png --camera-cache x.json --joint)
endif()
