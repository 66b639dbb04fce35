# Tests of the flat C API (capi/) and of its consumers: C, C++ (gtest), Python (ctypes), Go (cgo).
# Everything the consumers load is the freshly built libld_c.so, named by LD_C_LIBRARY.
if(NOT TARGET ld_c)
  return()
endif()

set(LD_CAPI_TEST_DIR ${CMAKE_CURRENT_LIST_DIR}/capi)
set(LD_CAPI_SRC_DIR ${PROJECT_SOURCE_DIR}/capi)
set(LD_CAPI_WORK ${CMAKE_CURRENT_BINARY_DIR}/capi)
file(MAKE_DIRECTORY ${LD_CAPI_WORK})

# ---- test images: a helper renders synthetic distorted scenes as PGM/PPM ----------------------
add_executable(ld_capi_scene ${LD_CAPI_TEST_DIR}/make_scene.cpp)
target_link_libraries(ld_capi_scene PRIVATE ld ld_synthetic)

add_test(NAME capi_scene_images
  COMMAND ${CMAKE_COMMAND} -DSCENE=$<TARGET_FILE:ld_capi_scene> -DOUT=${LD_CAPI_WORK}
          -P ${LD_CAPI_TEST_DIR}/make_images.cmake)
set_tests_properties(capi_scene_images PROPERTIES FIXTURES_SETUP capi_images LABELS capi)

# ---- the header alone, as C99 and as C++, warnings as errors ------------------------------------
set(LD_CAPI_STRICT -Wall -Wextra -pedantic -Werror)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  add_test(NAME capi_header_c99
    COMMAND ${CMAKE_C_COMPILER} -std=c99 ${LD_CAPI_STRICT} -Wstrict-prototypes -Wmissing-prototypes
            -fsyntax-only -x c ${LD_CAPI_SRC_DIR}/include/ld/ld.h)
  add_test(NAME capi_header_c11
    COMMAND ${CMAKE_C_COMPILER} -std=c11 ${LD_CAPI_STRICT} -fsyntax-only -x c ${LD_CAPI_SRC_DIR}/include/ld/ld.h)
  set_tests_properties(capi_header_c99 capi_header_c11 PROPERTIES LABELS capi)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  foreach(std 98 11 17)
    add_test(NAME capi_header_cxx${std}
      COMMAND ${CMAKE_CXX_COMPILER} -std=c++${std} ${LD_CAPI_STRICT} -fsyntax-only -x c++
              ${LD_CAPI_SRC_DIR}/include/ld/ld.h)
    set_tests_properties(capi_header_cxx${std} PROPERTIES LABELS capi)
  endforeach()
endif()

# ---- the C example, end to end: estimate, correct, write, check p against the truth ------------
foreach(case gray_p1:scene_p1.pgm:1.0 color_p05:scene_p05.ppm:0.5 gray16_p2:scene_p2_16.pgm:2.0)
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 name)
  list(GET parts 1 image)
  list(GET parts 2 truth)
  get_filename_component(ext ${image} EXT)
  add_test(NAME capi_c_example_${name}
    COMMAND ld_correct_c ${LD_CAPI_WORK}/${image} -o ${LD_CAPI_WORK}/corrected_${name}${ext}
            --expect-p ${truth} --tolerance 0.05
    WORKING_DIRECTORY ${LD_CAPI_WORK})
  set_tests_properties(capi_c_example_${name} PROPERTIES FIXTURES_REQUIRED capi_images LABELS capi TIMEOUT 300)
endforeach()

# ---- bad input, compiled as C: exact status and message for each ---------------------------------
add_executable(ld_capi_test_errors ${LD_CAPI_TEST_DIR}/test_capi_errors.c)
set_target_properties(ld_capi_test_errors PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                                     LINKER_LANGUAGE C)
target_compile_options(ld_capi_test_errors PRIVATE -Wall -Wextra -pedantic)
target_link_libraries(ld_capi_test_errors PRIVATE ld_c m)
add_test(NAME capi_c_errors COMMAND ld_capi_test_errors)
set_tests_properties(capi_c_errors PROPERTIES LABELS capi TIMEOUT 300)

# ---- the C API against the C++ API (static C library), and concurrency (shared library) ----------
include(GoogleTest)
add_executable(ld_capi_test_semantics ${LD_CAPI_TEST_DIR}/test_capi_semantics.cpp)
# renderDistortedScene uses imgcodecs (see ld_capi_scene).
target_link_libraries(ld_capi_test_semantics PRIVATE ld_c_static ld ld_synthetic opencv_imgcodecs GTest::gtest GTest::gtest_main)
# ld_c_param_field.hpp: ld_params' fields read through ld_param_info's offsets, as libld_c reads them.
target_include_directories(ld_capi_test_semantics PRIVATE ${PROJECT_SOURCE_DIR}/capi/src)
gtest_discover_tests(ld_capi_test_semantics TEST_PREFIX capi_semantics. PROPERTIES LABELS capi TIMEOUT 300
                     DISCOVERY_TIMEOUT 60)

find_package(Threads REQUIRED)
add_executable(ld_capi_test_threads ${LD_CAPI_TEST_DIR}/test_capi_threads.cpp)
target_link_libraries(ld_capi_test_threads PRIVATE ld_c ld ld_synthetic opencv_imgcodecs GTest::gtest GTest::gtest_main
                                                   Threads::Threads)
gtest_discover_tests(ld_capi_test_threads TEST_PREFIX capi_threads. PROPERTIES LABELS capi TIMEOUT 600
                     DISCOVERY_TIMEOUT 60)

# With LD_SANITIZE, libld_c.so needs the sanitizer runtimes loaded first in interpreters and Go
# binaries, which are not built with them; their own allocations are not ours to leak-check.
set(LD_CAPI_FFI_ENV "")
set(LD_CAPI_SAN_FLAGS "")  # programs linked by hand against a sanitized libld_c need the runtimes
if(LD_SANITIZE)
  set(LD_CAPI_SAN_FLAGS "-fsanitize=address,undefined")
endif()
if(LD_SANITIZE AND CMAKE_C_COMPILER_ID STREQUAL "GNU")
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(LD_CAPI_FFI_ENV "LD_PRELOAD=${asan}:${ubsan}" "ASAN_OPTIONS=detect_leaks=0")
endif()

# ---- Python: the ldcorrect package (ctypes, no compile step) under pytest ------------------------
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME capi_python
    COMMAND ${Python3_EXECUTABLE} ${LD_CAPI_TEST_DIR}/run_pytest.py ${LD_CAPI_SRC_DIR}/python/tests
            --basetemp=${LD_CAPI_WORK}/pytest
    WORKING_DIRECTORY ${LD_CAPI_SRC_DIR}/python)
  set_tests_properties(capi_python PROPERTIES LABELS capi TIMEOUT 600 SKIP_RETURN_CODE 77
    ENVIRONMENT "LD_C_LIBRARY=$<TARGET_FILE:ld_c>;PYTHONPATH=${LD_CAPI_SRC_DIR}/python;PYTHONDONTWRITEBYTECODE=1;$<$<TARGET_EXISTS:ld_correct>:LD_CORRECT=$<TARGET_FILE:ld_correct>>;${LD_CAPI_FFI_ENV}")
endif()

# ---- Python: the wheel (pip wheel ./capi/python, scikit-build-core), installed in a fresh venv ------
if(Python3_Interpreter_FOUND AND NOT LD_SANITIZE)
  add_test(NAME capi_python_wheel
    COMMAND ${Python3_EXECUTABLE} ${LD_CAPI_TEST_DIR}/check_wheel.py ${PROJECT_SOURCE_DIR} ${LD_CAPI_WORK}/wheel)
  # It builds the core again (in a temporary folder): one at a time, after the other builds' tests.
  set_tests_properties(capi_python_wheel PROPERTIES LABELS "capi;python" TIMEOUT 2400 SKIP_RETURN_CODE 77
                       RUN_SERIAL ON)
endif()

# ---- Go: the cgo binding (capi/go/ld) under go test, and the example program end to end ----------
find_program(LD_GO_EXECUTABLE go)
find_program(LD_GO_PKG_CONFIG pkg-config)
if(LD_GO_EXECUTABLE AND NOT LD_GO_PKG_CONFIG)
  message(STATUS "go found but not pkg-config (the binding's #cgo pkg-config: ld-c needs it): the Go binding "
                 "of the C API is not tested")
elseif(LD_GO_EXECUTABLE)
  set(LD_GO_WORK ${LD_CAPI_WORK}/go)
  # Module-local and offline: no proxy, no toolchain download, caches inside the build tree. The
  # flags come from pkg-config, as for a user: the build tree's ld-c-uninstalled.pc.
  set(LD_GO_COMMON_ENV
    "CGO_ENABLED=1" "CC=${CMAKE_C_COMPILER}" "PKG_CONFIG=${LD_GO_PKG_CONFIG}"
    "GOCACHE=${LD_GO_WORK}/cache" "GOPATH=${LD_GO_WORK}/path" "GOMODCACHE=${LD_GO_WORK}/path/pkg/mod"
    "GOPROXY=off" "GOTOOLCHAIN=local" "GOFLAGS=-buildvcs=false" "GOTELEMETRY=off" "GOENV=off" ${LD_CAPI_FFI_ENV})
  set(LD_GO_ENV "PKG_CONFIG_PATH=${PROJECT_BINARY_DIR}/capi/pkgconfig" ${LD_GO_COMMON_ENV})
  add_test(NAME capi_go_test COMMAND ${LD_GO_EXECUTABLE} test -count=1 ./...
           WORKING_DIRECTORY ${LD_CAPI_SRC_DIR}/go)
  add_test(NAME capi_go_build COMMAND ${LD_GO_EXECUTABLE} build -o ${LD_GO_WORK}/ldcorrect-go ./example
           WORKING_DIRECTORY ${LD_CAPI_SRC_DIR}/go)
  add_test(NAME capi_go_example
    COMMAND ${LD_GO_WORK}/ldcorrect-go -o ${LD_CAPI_WORK}/corrected_go.pgm -expect-p 1.0 -tolerance 0.05
            ${LD_CAPI_WORK}/scene_p1.pgm
    WORKING_DIRECTORY ${LD_CAPI_WORK})
  set_tests_properties(capi_go_test capi_go_build capi_go_example PROPERTIES
    LABELS capi TIMEOUT 600 ENVIRONMENT "${LD_GO_ENV}")
  # go test and go build share the build cache: run them one after the other
  set_tests_properties(capi_go_build PROPERTIES FIXTURES_SETUP capi_go_bin DEPENDS capi_go_test)
  set_tests_properties(capi_go_example PROPERTIES FIXTURES_REQUIRED "capi_images;capi_go_bin")
  # Another module using the binding through `replace` (doc/capi.md): against the build tree, and
  # against the installed prefix of the packaging tests (its ld-c.pc, a run path to its lib).
  add_test(NAME capi_go_consumer_build_tree
    COMMAND ${CMAKE_COMMAND} -DGO=${LD_GO_EXECUTABLE} -DSRC=${LD_CAPI_SRC_DIR}/go -DWORK=${LD_GO_WORK}/consumer
            -P ${LD_CAPI_TEST_DIR}/go_consumer.cmake)
  set_tests_properties(capi_go_consumer_build_tree PROPERTIES LABELS capi TIMEOUT 600 ENVIRONMENT "${LD_GO_ENV}"
                       DEPENDS capi_go_build PASS_REGULAR_EXPRESSION "go consumer: ld [0-9.]+, k1 = ")
  set(LD_GO_PREFIX ${CMAKE_CURRENT_BINARY_DIR}/packaging/prefix)  # test/packaging.cmake's LD_PKG_PREFIX
  add_test(NAME capi_go_consumer_installed
    COMMAND ${CMAKE_COMMAND} -DGO=${LD_GO_EXECUTABLE} -DSRC=${LD_CAPI_SRC_DIR}/go -DWORK=${LD_GO_WORK}/consumer_installed
            -DRPATH=${LD_GO_PREFIX}/${CMAKE_INSTALL_LIBDIR} -P ${LD_CAPI_TEST_DIR}/go_consumer.cmake)
  set_tests_properties(capi_go_consumer_installed PROPERTIES LABELS "capi;packaging" TIMEOUT 600
                       ENVIRONMENT "PKG_CONFIG_PATH=${LD_GO_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig;${LD_GO_COMMON_ENV}"
                       FIXTURES_REQUIRED ld_installed RESOURCE_LOCK ld_install_prefix
                       DEPENDS capi_go_consumer_build_tree PASS_REGULAR_EXPRESSION "go consumer: ld [0-9.]+, k1 = ")
else()
  message(STATUS "go not found (no 'go' on PATH): the Go binding of the C API is not tested "
                 "(capi_go_* tests not registered)")
endif()

# ---- install rules and pkg-config: a C program built against the installed C API ---------------
add_test(NAME capi_install
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DWORK=${LD_CAPI_WORK}/install-check
          -DCC=${CMAKE_C_COMPILER} -DSRC=${LD_CAPI_TEST_DIR}/installed_smoke.c "-DEXTRA=${LD_CAPI_SAN_FLAGS}"
          -P ${LD_CAPI_TEST_DIR}/check_install.cmake)
set_tests_properties(capi_install PROPERTIES LABELS capi TIMEOUT 300)

# ---- the examples of doc/capi.md build and run ----------------------------------------------------
add_test(NAME capi_doc_example_c
  COMMAND ${CMAKE_COMMAND} -DDOC=${PROJECT_SOURCE_DIR}/doc/capi.md -DWORK=${LD_CAPI_WORK}/doc
          -DCC=${CMAKE_C_COMPILER} -DINCLUDE=${LD_CAPI_SRC_DIR}/include -DLIBDIR=$<TARGET_FILE_DIR:ld_c>
          -DIMAGE=${LD_CAPI_WORK}/scene_p1.pgm "-DEXTRA=${LD_CAPI_SAN_FLAGS}" -P ${LD_CAPI_TEST_DIR}/run_doc_example.cmake)
set_tests_properties(capi_doc_example_c PROPERTIES LABELS capi TIMEOUT 300 FIXTURES_REQUIRED capi_images)

# ---- the fuzz harness without libFuzzer: past findings and deterministic random inputs -----------
add_executable(ld_capi_fuzz_replay ${LD_CAPI_SRC_DIR}/fuzz/fuzz_capi.c ${LD_CAPI_TEST_DIR}/fuzz_replay.c)
set_target_properties(ld_capi_fuzz_replay PROPERTIES C_STANDARD 99 LINKER_LANGUAGE C)
target_link_libraries(ld_capi_fuzz_replay PRIVATE ld_c m)
file(GLOB LD_CAPI_FUZZ_REGRESSIONS ${LD_CAPI_SRC_DIR}/fuzz/regressions/*)
add_test(NAME capi_fuzz_replay
  COMMAND ld_capi_fuzz_replay -n 300 -pack ${LD_CAPI_SRC_DIR}/fuzz/seeds.bin ${LD_CAPI_FUZZ_REGRESSIONS})
set_tests_properties(capi_fuzz_replay PROPERTIES LABELS capi TIMEOUT 600 ENVIRONMENT "OPENCV_FOR_THREADS_NUM=1")

# ---- the last section of ld.h (joint estimates, model files, OpenCV export), compiled as C ------
add_executable(ld_capi_test_io ${LD_CAPI_TEST_DIR}/test_capi_io.c)
set_target_properties(ld_capi_test_io PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                                 LINKER_LANGUAGE C)
target_compile_options(ld_capi_test_io PRIVATE -Wall -Wextra -pedantic)
target_link_libraries(ld_capi_test_io PRIVATE ld_c m)
file(MAKE_DIRECTORY ${LD_CAPI_WORK}/io)
add_test(NAME capi_c_io COMMAND ld_capi_test_io ${LD_CAPI_WORK}/io)
set_tests_properties(capi_c_io PROPERTIES LABELS capi TIMEOUT 300 PASS_REGULAR_EXPRESSION " 0 failed")

# ---- soak: 1000 estimates and corrections in one process keep the resident memory flat ----------
# (C through libld_c, C++ through libopencv_ld; the Python one is in capi/python/tests, marked soak)
add_executable(ld_capi_soak ${LD_CAPI_TEST_DIR}/soak_capi.c)
set_target_properties(ld_capi_soak PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF LINKER_LANGUAGE C)
target_compile_options(ld_capi_soak PRIVATE -Wall -Wextra -pedantic)
target_link_libraries(ld_capi_soak PRIVATE ld_c m)
add_executable(ld_cxx_soak ${LD_CAPI_TEST_DIR}/soak_cxx.cpp)
target_link_libraries(ld_cxx_soak PRIVATE ld opencv_imgproc)
add_test(NAME capi_c_soak COMMAND ld_capi_soak 1000 5)
add_test(NAME cxx_soak COMMAND ld_cxx_soak 1000 5)
# Sanitizers keep freed memory in quarantine: resident memory says nothing there.
if(LD_SANITIZE)
  set_tests_properties(capi_c_soak cxx_soak PROPERTIES DISABLED ON)
endif()
set_tests_properties(capi_c_soak cxx_soak PROPERTIES LABELS "capi;soak" TIMEOUT 600 SKIP_RETURN_CODE 77)

# ---- every runnable code block of README.md and doc/capi.md builds and runs --------------------
if(Python3_Interpreter_FOUND AND NOT LD_SANITIZE)
  get_target_property(LD_DOC_CORE_TYPE ld TYPE)
  set(LD_DOC_ARGS --work ${CMAKE_CURRENT_BINARY_DIR}/doc_blocks --image ${LD_CAPI_WORK}/scene_p1.pgm
      --source ${PROJECT_SOURCE_DIR} --cc ${CMAKE_C_COMPILER} --cxx ${CMAKE_CXX_COMPILER}
      --libdir $<TARGET_FILE_DIR:ld_c>)
  if(LD_DOC_CORE_TYPE STREQUAL "STATIC_LIBRARY")
    list(APPEND LD_DOC_ARGS --core-static)
  endif()
  if(LD_GO_EXECUTABLE AND LD_GO_PKG_CONFIG)
    list(APPEND LD_DOC_ARGS --go ${LD_GO_EXECUTABLE} --pkgconfig-path ${PROJECT_BINARY_DIR}/capi/pkgconfig)
  endif()
  add_test(NAME doc_code_blocks
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/run_doc_blocks.py ${LD_DOC_ARGS}
            ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/doc/capi.md)
  set_tests_properties(doc_code_blocks PROPERTIES LABELS "capi;doc" TIMEOUT 900 FIXTURES_REQUIRED capi_images
    ENVIRONMENT "LD_C_LIBRARY=$<TARGET_FILE:ld_c>;PYTHONPATH=${LD_CAPI_SRC_DIR}/python;${LD_GO_COMMON_ENV}")
endif()
