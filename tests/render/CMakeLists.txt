# Tests of the headless renderer (label "render"); they need no display: OSMesa and EGL
# surfaceless run on llvmpipe. Regenerate the golden images with
#   STAPLES_UPDATE_GOLDEN=1 ./render_tests --gtest_filter='Golden*'
# and look at every PNG in golden/ before committing it.
find_package(GTest REQUIRED)
pkg_check_modules(RENDER_TEST_FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)

add_executable(render_tests
  image_compare.cpp
  test_backends.cpp
  test_colors.cpp
  test_composite_drawing.cpp
  test_contact_network.cpp
  test_frame_pattern.cpp
  test_frame_worker.cpp
  test_frame_sink.cpp
  test_golden.cpp
  test_periodic_images.cpp
  test_video.cpp
  video_probe.cpp)
target_compile_definitions(render_tests PRIVATE
  STAPLES_RENDER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  STAPLES_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
target_include_directories(render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(render_tests PRIVATE
  staples_render staples_internal staples_fixtures staples_warnings GTest::gtest_main PkgConfig::RENDER_TEST_FFMPEG nlohmann_json::nlohmann_json)
include(GoogleTest)
gtest_discover_tests(render_tests
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES LABELS render
  DISCOVERY_TIMEOUT 60)

# `staples render` interrupted by SIGINT leaves a finished, playable movie.
add_test(NAME render_interrupt_finishes_movie
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_interrupt.sh $<TARGET_FILE:staples>
                 ${CMAKE_CURRENT_BINARY_DIR}/tmp/interrupt)
set_tests_properties(render_interrupt_finishes_movie PROPERTIES LABELS render TIMEOUT 120)
