# The page's simulation (web/session.cpp) natively, in every build: label `web_session`.
find_package(GTest REQUIRED)
include(GoogleTest)
include(${CMAKE_SOURCE_DIR}/web/presets.cmake)
staples_web_presets(${CMAKE_CURRENT_BINARY_DIR}/embedded _web_preset_headers)
add_executable(test_web_session test_session.cpp ${CMAKE_SOURCE_DIR}/web/session.cpp ${_web_preset_headers})
target_include_directories(test_web_session PRIVATE ${CMAKE_SOURCE_DIR}/web ${CMAKE_CURRENT_BINARY_DIR}/embedded)
target_link_libraries(test_web_session PRIVATE staples_engine GTest::gtest_main staples_warnings)
gtest_discover_tests(test_web_session DISCOVERY_TIMEOUT 60 PROPERTIES LABELS web_session TIMEOUT 120)

if(NOT STAPLES_WEB_SITE)
  return()
endif()

# The page in a real browser (label `web`): headless Chromium (Debian's chromium and
# chromium-driver, SwiftShader for WebGL2) driven by Selenium from the project's venv.
# Added only when configured with -DSTAPLES_WEB_SITE=<the built site folder> (tools/web.sh
# --test does so). Each test loads the page afresh; they take turns on the machine's
# cores (RUN_SERIAL), since they report frame and step rates.
set(_tests
  loads_without_errors_on_webgl2
  screenshot_shows_staples_where_the_state_puts_them
  compression_lands_on_target_and_holds
  state_agrees_with_staples_run
  hostile_values_leave_the_simulation_as_it_was
  downloads_are_files_staples_run_reads
  page_weight_and_rates)
foreach(_test ${_tests})
  add_test(NAME web_${_test}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_pytest.sh ${CMAKE_CURRENT_SOURCE_DIR}/test_page.py -k test_${_test})
  set_tests_properties(web_${_test} PROPERTIES
    LABELS web TIMEOUT 300 SKIP_RETURN_CODE 5 RUN_SERIAL TRUE
    ENVIRONMENT "STAPLES_SOURCE=${CMAKE_SOURCE_DIR};STAPLES_WEB_SITE=${STAPLES_WEB_SITE};STAPLES_BIN=$<TARGET_FILE:staples>;STAPLES_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp/${_test}")
endforeach()
