# Tests that cross module boundaries (C API, FFI consumers, CLI end to end, real images).
# Each area keeps its registrations in its own <area>.cmake file here.
file(GLOB LD_CROSS_TEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${LD_CROSS_TEST_FILES})
  include(${f})
endforeach()
