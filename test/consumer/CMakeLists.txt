# A project that uses an installed ld the way a user's would: find_package(ld), link ld::ld.
# Configured by test/packaging.cmake against a scratch install prefix; never part of ld's build.
cmake_minimum_required(VERSION 3.16)
project(ld_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ld 0.1 REQUIRED)
message(STATUS "ld ${ld_VERSION} from ${ld_DIR} (shared: ${ld_LIBRARY_SHARED})")
# The test passes the prefix it installed into, so that a build tree or a system copy of ld
# cannot stand in for the installed package unnoticed.
if(LD_EXPECTED_PREFIX)
  get_filename_component(expected "${LD_EXPECTED_PREFIX}" REALPATH)
  get_filename_component(found "${ld_DIR}" REALPATH)
  string(FIND "${found}" "${expected}/" at)
  if(NOT at EQUAL 0)
    message(FATAL_ERROR "ld was found in ${ld_DIR}, not under ${LD_EXPECTED_PREFIX}")
  endif()
endif()

add_executable(ld_consumer main.cpp)
target_link_libraries(ld_consumer PRIVATE ld::ld)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(ld_consumer PRIVATE -Wall -Wextra -Werror)
endif()

# The C API comes with the same package when it was built.
if(TARGET ld::ld_c)
  enable_language(C)
  add_executable(ld_consumer_c main_c.c)
  target_link_libraries(ld_consumer_c PRIVATE ld::ld_c)
endif()
