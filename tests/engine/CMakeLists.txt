# The engine's GoogleTest suite. Every test executable carries the label `engine`;
# the long physics checks (several seconds each) also carry `validate`.
find_package(GTest REQUIRED)
include(GoogleTest)

# staples_engine_test(<name> [VALIDATE] [CLI]): tests/engine/<name>.cpp as one executable.
function(staples_engine_test name)
  cmake_parse_arguments(ARG "VALIDATE;CLI" "" "" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE staples_internal GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    STAPLES_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
    STAPLES_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    STAPLES_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  if(ARG_CLI)
    target_compile_definitions(${name} PRIVATE STAPLES_BIN="$<TARGET_FILE:staples>")
    add_dependencies(${name} staples)
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS engine TIMEOUT 120)
  if(ARG_VALIDATE)
    # gtest_discover_tests cannot pass a list in PROPERTIES, so a second include file,
    # read after the discovered tests, labels them `engine;validate`.
    set(script ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
    file(WRITE ${script} "set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"engine;validate\")\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
  endif()
endfunction()

staples_engine_test(test_contact)
staples_engine_test(test_geometry)
staples_engine_test(test_forces)
staples_engine_test(test_stress)
staples_engine_test(test_lees_edwards)
staples_engine_test(test_neighbours)
staples_engine_test(test_integrator)
staples_engine_test(test_stepper)
staples_engine_test(test_trigger)
staples_engine_test(test_writers)
staples_engine_test(test_shipped_scenes)
staples_engine_test(test_shear_isolated VALIDATE)
staples_engine_test(test_shapes)
staples_engine_test(test_composite_bodies)
staples_engine_test(test_shapes_shear VALIDATE)
staples_engine_test(test_compression VALIDATE)
staples_engine_test(test_placement)
staples_engine_test(test_io)
staples_engine_test(test_scene)
staples_engine_test(test_cli CLI)
staples_engine_test(test_limits CLI)
staples_engine_test(test_run_dir CLI)
staples_engine_test(test_output_dir)
staples_engine_test(test_minimize)
staples_engine_test(test_energy_run)
staples_engine_test(test_export)
staples_engine_test(test_quasistatic VALIDATE)
staples_engine_test(test_team)
staples_engine_test(test_sum_schedule)
