# Python tests (pytest), label `python`. They run with the project's venv (.venv, made by
# tools/setup-python.sh) when it exists, else with Debian's python3 (numpy, pytest), where
# the tests that need ovito, gsd, freud or ase skip. Each file has its own scratch
# directory (ctest runs them in parallel). A file whose tools are all missing skips as a
# whole (pytest exit code 5): ctest shows it as skipped.
set(_files test_module.py test_formats.py test_ovito.py test_gsd.py test_freud.py test_shapes.py test_tools.py test_package.py
    test_shear_analysis.py test_docs.py test_scripts.py)
foreach(_file ${_files})
  get_filename_component(_name ${_file} NAME_WE)
  add_test(NAME python_${_name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_pytest.sh ${CMAKE_CURRENT_SOURCE_DIR}/${_file})
  set_tests_properties(python_${_name} PROPERTIES
    LABELS python TIMEOUT 300 SKIP_RETURN_CODE 5
    ENVIRONMENT "STAPLES_SOURCE=${CMAKE_SOURCE_DIR};STAPLES_PYTHONPATH=${CMAKE_BINARY_DIR}/python;STAPLES_BIN=$<TARGET_FILE:staples>;STAPLES_TEST_TMP=${CMAKE_CURRENT_BINARY_DIR}/tmp/${_name}")
endforeach()
