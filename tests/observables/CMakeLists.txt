# Tests of the paper's observables (issue 5): label `observables`.
find_package(GTest REQUIRED)
include(GoogleTest)

function(staples_observables_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE staples_internal GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE
    STAPLES_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
    STAPLES_TEST_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
    STAPLES_BIN="$<TARGET_FILE:staples>")
  add_dependencies(${name} staples)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS observables TIMEOUT 120)
endfunction()

staples_observables_test(test_observables_units)
staples_observables_test(test_observables_run)
staples_observables_test(test_sweep)
staples_observables_test(test_sweep_threads)
staples_observables_test(test_shear_checks)
