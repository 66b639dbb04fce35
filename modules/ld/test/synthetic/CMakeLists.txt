# The synthetic scene renderers: test scaffolding, as calib3d keeps its chessboard generator in its
# tests. A small static library for the module tests, the benchmarks, the cross-module tests and
# `ld_correct --demo`; never part of the ld library nor installed.
#  - renderDistortedScene (synthetic_scene.*): straight edges through a division-model lens;
#  - renderFisheyeRoom (fisheye_room.*): a room through an equidistant fisheye, a lens no division
#    model is exactly, with its truth in the realgt format (ld_make_fisheye_room_set).
add_library(ld_synthetic STATIC synthetic_scene.cpp synthetic_scene.hpp synthetic_layout.cpp synthetic_layout.hpp
            fisheye_room.cpp fisheye_room.hpp)
target_include_directories(ld_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# ld for DivisionModel; imgcodecs for the JPEG option, which ld does not link itself.
target_link_libraries(ld_synthetic PUBLIC ld PRIVATE opencv_imgcodecs)

add_executable(ld_make_fisheye_room_set make_fisheye_room_set.cpp)
target_link_libraries(ld_make_fisheye_room_set PRIVATE ld_synthetic)
set_target_properties(ld_make_fisheye_room_set PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
