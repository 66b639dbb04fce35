# Renders the test images of the C API's consumers (cmake -P, run by the capi_images fixture).
# Each entry: file name, then ld_capi_scene's options, separated by "|". The truth is the --p.
set(images
  "scene_p1.pgm|--p|1.0|--size|640x480|--kind|facade|--seed|1"
  "scene_p05.ppm|--p|0.5|--size|640x480|--kind|facade|--seed|2"
  "scene_p2_16.pgm|--p|2.0|--size|640x480|--kind|facade|--seed|3|--depth|16")
foreach(spec IN LISTS images)
  string(REPLACE "|" ";" spec "${spec}")
  list(GET spec 0 name)
  list(REMOVE_AT spec 0)
  execute_process(COMMAND ${SCENE} ${OUT}/${name} ${spec} RESULT_VARIABLE rc OUTPUT_VARIABLE truth)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "ld_capi_scene ${name} failed (${rc})")
  endif()
  string(STRIP "${truth}" truth)
  message(STATUS "${name}: p k1 cx cy = ${truth}")
endforeach()
