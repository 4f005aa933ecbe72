# Restart, determinism and provenance tests (issue 7): label `restart`.
# Shell tests drive the built `staples`; test_list_order checks that forces do not
# depend on the neighbour list's contents.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(test_list_order ${CMAKE_CURRENT_LIST_DIR}/test_list_order.cpp)
target_link_libraries(test_list_order PRIVATE staples_internal GTest::gtest_main)
gtest_discover_tests(test_list_order DISCOVERY_TIMEOUT 60 PROPERTIES LABELS restart TIMEOUT 120)

set(_here ${CMAKE_CURRENT_LIST_DIR})
set(_tmp ${CMAKE_CURRENT_BINARY_DIR}/tmp)
set(_bin $<TARGET_FILE:staples>)

add_test(NAME restart_sigkill_resume
         COMMAND bash ${_here}/kill_resume.sh ${_bin} ${_here}/kill.toml ${_tmp}/kill 5 KILL)
add_test(NAME restart_sigint_resume
         COMMAND bash ${_here}/kill_resume.sh ${_bin} ${_here}/kill.toml ${_tmp}/int 3 INT)
add_test(NAME restart_adaptive_resume
         COMMAND bash ${_here}/kill_resume.sh ${_bin} ${_here}/adaptive.toml ${_tmp}/adaptive 4 KILL)
add_test(NAME restart_threads_determinism
         COMMAND bash ${_here}/determinism.sh ${_bin} ${_here}/threads.toml ${_tmp}/threads)
add_test(NAME restart_provenance
         COMMAND bash ${_here}/provenance.sh ${_bin} ${_here}/kill.toml ${_tmp}/provenance)
add_test(NAME restart_directory_lock
         COMMAND bash ${_here}/lock.sh ${_bin} ${_here}/lock.toml ${_tmp}/lock)
add_test(NAME restart_old_checkpoint
         COMMAND bash ${_here}/old_checkpoint.sh ${_bin} ${_here}/old_checkpoint ${_tmp}/old_checkpoint)
set_tests_properties(restart_sigkill_resume restart_sigint_resume restart_adaptive_resume
                     restart_threads_determinism restart_provenance restart_directory_lock restart_old_checkpoint
                     PROPERTIES LABELS restart TIMEOUT 180)
if(TARGET staples_render)
  add_test(NAME restart_render_resume
           COMMAND bash ${_here}/render_resume.sh ${_bin} ${_here}/render.toml ${_tmp}/render)
  set_tests_properties(restart_render_resume PROPERTIES LABELS restart TIMEOUT 180 RUN_SERIAL TRUE)
endif()
# The kill tests time the machine: keep them off each other's cores.
set_tests_properties(restart_sigkill_resume restart_sigint_resume restart_adaptive_resume
                     PROPERTIES RUN_SERIAL TRUE)
