# The `staples` Python package: build/python/staples/ holds __init__.py and the pybind11
# extension _core, so `PYTHONPATH=build/python python3 -c "import staples"` works from
# the build tree; `pip install .` (pyproject.toml) installs the same two files.
# The package directory is made only by the module's POST_BUILD step, with the module
# and __init__.py together: the extension is linked in build/python-module/ (a directory
# CMake may create at configure time), then copied in. So build/python/staples/ is all
# there or not there: a configured but unbuilt tree has no half package that imports
# and then lacks read_state (issue 25).
pybind11_add_module(staples_python MODULE staples_module.cpp)
set_target_properties(staples_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python-module)
target_link_libraries(staples_python PRIVATE staples_engine staples_warnings)
if(TARGET staples_render)
  # The renderer is a static library: position-independent so that it links into the module.
  set_target_properties(staples_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_link_libraries(staples_python PRIVATE staples_render)
  target_compile_definitions(staples_python PRIVATE STAPLES_HAVE_RENDER=1)
endif()
add_custom_command(TARGET staples_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/python/staples
  COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:staples_python> ${CMAKE_BINARY_DIR}/python/staples/
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/staples/__init__.py
          ${CMAKE_BINARY_DIR}/python/staples/__init__.py
  COMMENT "Python package in ${CMAKE_BINARY_DIR}/python/staples")
# Re-copy __init__.py when only it changed (after the module: never a package without it).
add_custom_target(staples_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/staples/__init__.py
          ${CMAKE_BINARY_DIR}/python/staples/__init__.py
  DEPENDS staples_python)
add_dependencies(staples_python_files staples_python)
# pip (scikit-build-core) installs into the wheel's root; `cmake --install build --prefix
# DIR` into DIR/lib/pythonX.Y/site-packages, where that Python finds it for DIR = ~/.local
# (the user site) or a virtual environment's directory.
if(SKBUILD)
  set(_staples_python_dir staples)
else()
  set(STAPLES_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
      CACHE STRING "Where `cmake --install` puts the Python package, relative to the prefix")
  set(_staples_python_dir ${STAPLES_PYTHON_INSTALL_DIR}/staples)
endif()
install(TARGETS staples_python LIBRARY DESTINATION ${_staples_python_dir})
install(FILES staples/__init__.py DESTINATION ${_staples_python_dir})
