# Tests of `staples view` (label "ui"). The viewer needs a display, so the test binary
# runs under xvfb-run and starts the staples executable as a child; without xvfb-run
# the tests are not added.
find_package(GTest REQUIRED)
find_program(XVFB_RUN xvfb-run)

pkg_check_modules(UI_TEST_FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)

add_executable(ui_tests test_view.cpp ${PROJECT_SOURCE_DIR}/tests/render/video_probe.cpp)
target_compile_definitions(ui_tests PRIVATE STAPLES_EXECUTABLE="$<TARGET_FILE:staples>"
                           STAPLES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(ui_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/render)
target_link_libraries(ui_tests PRIVATE staples_viewer staples_render staples_internal staples_fixtures staples_warnings GTest::gtest_main
                      PkgConfig::UI_TEST_FFMPEG nlohmann_json::nlohmann_json)
add_dependencies(ui_tests staples)

if(XVFB_RUN)
  # One ctest entry per test (each under its own xvfb-run, each with its own time limit),
  # so that a slow machine cannot push the whole set past one limit. `xvfb-run -a` picks
  # a free display number racily, so the entries take turns (a resource lock) while the
  # rest of the suite runs beside them.
  include(GoogleTest)
  set_target_properties(ui_tests PROPERTIES CROSSCOMPILING_EMULATOR
                        "${XVFB_RUN};-a;-s;-screen 0 1920x1080x24")
  gtest_discover_tests(ui_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_MODE PRE_TEST
                       PROPERTIES LABELS ui TIMEOUT 240 RESOURCE_LOCK xvfb)
else()
  message(STATUS "tests/ui: xvfb-run not found, the viewer tests are not added")
endif()

# The physics thread alone (no display needed).
add_executable(physics_thread_tests test_physics_thread.cpp)
target_link_libraries(physics_thread_tests PRIVATE staples_viewer staples_internal staples_warnings GTest::gtest_main)
add_test(NAME physics_thread_tests COMMAND $<TARGET_FILE:physics_thread_tests>)
set_tests_properties(physics_thread_tests PROPERTIES LABELS ui TIMEOUT 180)

# The viewer's logic without a display: the recording's cadence with a fake clock, the
# layout of panels and canvas for a window size and scale.
add_executable(viewer_logic_tests test_record_cadence.cpp test_layout.cpp)
target_link_libraries(viewer_logic_tests PRIVATE staples_viewer staples_warnings GTest::gtest_main)
add_test(NAME viewer_logic_tests COMMAND $<TARGET_FILE:viewer_logic_tests>)
set_tests_properties(viewer_logic_tests PROPERTIES LABELS ui TIMEOUT 60)
