# The flat C API of ld: libld_c.so (SONAME libld_c.so.<major>) and libld_c.a, one C99 header,
# a pkg-config file, install rules exported in the set ldTargets, and the C example program.
option(LD_CAPI_FUZZ "Build the libFuzzer harness of the C API (needs clang and -fsanitize=fuzzer-no-link flags)" OFF)

# The header is the single source of the C API's version: the library's VERSION and SOVERSION
# follow it, so the SONAME cannot drift from the ABI the header promises.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/ld/ld.h LD_C_VERSION_LINES REGEX "^#define LD_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(part MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*#define LD_VERSION_${part} ([0-9]+).*" "\\1" LD_C_VERSION_${part} "${LD_C_VERSION_LINES}")
endforeach()
set(LD_C_VERSION ${LD_C_VERSION_MAJOR}.${LD_C_VERSION_MINOR}.${LD_C_VERSION_PATCH})
if(PROJECT_VERSION AND NOT LD_C_VERSION VERSION_EQUAL PROJECT_VERSION)
  message(AUTHOR_WARNING "capi/include/ld/ld.h says version ${LD_C_VERSION}, the project ${PROJECT_VERSION}: "
                         "update LD_VERSION_* in ld.h (and read its ABI rules first)")
endif()

add_library(ld_c_objects OBJECT
  src/ld_c.cpp src/ld_c_params.cpp src/ld_c_estimate.cpp src/ld_c_undistort.cpp src/ld_c_points.cpp src/ld_c_io.cpp
  src/ld_c_internal.hpp src/ld_c_param_field.hpp include/ld/ld.h)
target_include_directories(ld_c_objects PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# ld_private_headers: the core's table of parameters (params_table.hpp).
target_link_libraries(ld_c_objects PRIVATE ld ld_private_headers)
target_compile_definitions(ld_c_objects PRIVATE LD_C_BUILDING)
set_target_properties(ld_c_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

set(LD_C_MAP ${CMAKE_CURRENT_SOURCE_DIR}/src/ld_c.map)
add_library(ld_c SHARED $<TARGET_OBJECTS:ld_c_objects>)
add_library(ld::ld_c ALIAS ld_c)
target_include_directories(ld_c PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ld_c PRIVATE ld)
target_link_options(ld_c PRIVATE "LINKER:--version-script=${LD_C_MAP}" "LINKER:--no-undefined"
                                 "LINKER:--exclude-libs,ALL")
set_target_properties(ld_c PROPERTIES
  OUTPUT_NAME ld_c VERSION ${LD_C_VERSION} SOVERSION ${LD_C_VERSION_MAJOR} EXPORT_NAME ld_c
  LINK_DEPENDS ${LD_C_MAP} LINKER_LANGUAGE CXX)

add_library(ld_c_static STATIC $<TARGET_OBJECTS:ld_c_objects>)
add_library(ld::ld_c_static ALIAS ld_c_static)
target_include_directories(ld_c_static PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# A static C library still needs the C++ core and the C++ runtime at the final link, which a C
# program's link (the C compiler driver) does not add: the target carries them in its interface
# (the C++ compiler's implicit libraries that the C compiler lacks: libstdc++ and libm with GCC),
# so that target_link_libraries(app ld::ld_c_static) links a C program. The core's own
# dependencies (OpenCV, and Ceres when the core is static) come through ld.
set(LD_C_CXX_RUNTIME ${CMAKE_CXX_IMPLICIT_LINK_LIBRARIES})
if(CMAKE_C_IMPLICIT_LINK_LIBRARIES)
  list(REMOVE_ITEM LD_C_CXX_RUNTIME ${CMAKE_C_IMPLICIT_LINK_LIBRARIES})
endif()
list(REMOVE_DUPLICATES LD_C_CXX_RUNTIME)
target_link_libraries(ld_c_static PUBLIC ld INTERFACE ${LD_C_CXX_RUNTIME})
set_target_properties(ld_c_static PROPERTIES OUTPUT_NAME ld_c EXPORT_NAME ld_c_static LINKER_LANGUAGE CXX)

# pkg-config: ld-c.pc (the shared library; --static adds what libld_c.a needs). The prefix is
# found from the file's own place, so an installed tree can be moved (or installed with --prefix).
include(${PROJECT_SOURCE_DIR}/cmake/ld_install_helpers.cmake)
set(LD_C_PC_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
ld_pkgconfig_dirs(LD_C_PC ${LD_C_PC_DIR})  # LD_C_PC_PREFIX, _LIBDIR, _INCLUDEDIR
set(LD_C_PC_PRIVATE_LIBS "")
if(LD_WITH_CERES AND Ceres_FOUND)
  set(LD_C_PC_PRIVATE_LIBS "-lceres")
endif()
configure_file(cmake/ld-c.pc.in ${CMAKE_CURRENT_BINARY_DIR}/ld-c.pc @ONLY)
# The build tree's own: PKG_CONFIG_PATH=<build>/capi/pkgconfig (the Go binding's tests use it).
set(LD_C_UNINSTALLED_INCLUDEDIR ${CMAKE_CURRENT_SOURCE_DIR}/include)
set(LD_C_UNINSTALLED_LIBDIR ${CMAKE_LIBRARY_OUTPUT_DIRECTORY})
if(NOT LD_C_UNINSTALLED_LIBDIR)
  set(LD_C_UNINSTALLED_LIBDIR ${CMAKE_CURRENT_BINARY_DIR})
endif()
configure_file(cmake/ld-c-uninstalled.pc.in ${CMAKE_CURRENT_BINARY_DIR}/pkgconfig/ld-c-uninstalled.pc @ONLY)

# Component ld_c, so that the C API alone can be installed: cmake --install B --component ld_c.
ld_install_exported(ld_c ld_c ld_c_static)
install(FILES include/ld/ld.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ld COMPONENT ld_c)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ld-c.pc DESTINATION ${LD_C_PC_DIR} COMPONENT ld_c)

# The C example: plain C99 against the shared library, as a C user would build it.
add_executable(ld_correct_c examples/ld_correct_c.c)
set_target_properties(ld_correct_c PROPERTIES LINKER_LANGUAGE C C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(ld_correct_c PRIVATE ld_c m)

if(LD_CAPI_FUZZ)
  add_executable(ld_capi_fuzz fuzz/fuzz_capi.c)
  set_target_properties(ld_capi_fuzz PROPERTIES C_STANDARD 99 LINKER_LANGUAGE CXX)
  target_compile_options(ld_capi_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(ld_capi_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(ld_capi_fuzz PRIVATE ld_c_static)
endif()

# The Python package's wheel (capi/python/pyproject.toml: scikit-build-core sets LD_PYTHON_PACKAGE
# and installs the component "ldcorrect" alone): libld_c.so under its SONAME, inside the package's
# folder, where ldcorrect looks first. One file, no symbolic links (wheels cannot hold them); with
# LD_BUILD_SHARED=OFF the C++ core is linked into it, so nothing but system libraries remain.
option(LD_PYTHON_PACKAGE "Install libld_c.so into the ldcorrect package (component ldcorrect)" OFF)
if(LD_PYTHON_PACKAGE)
  get_target_property(LD_C_CORE_TYPE ld TYPE)
  if(NOT LD_C_CORE_TYPE STREQUAL "STATIC_LIBRARY")
    message(WARNING "LD_PYTHON_PACKAGE with a shared libopencv_ld: the wheel's libld_c.so will need it at run time")
  endif()
  install(FILES $<TARGET_FILE:ld_c> DESTINATION ldcorrect RENAME $<TARGET_SONAME_FILE_NAME:ld_c>
          COMPONENT ldcorrect)
endif()
