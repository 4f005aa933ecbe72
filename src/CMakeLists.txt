staples_embed_text(${CMAKE_CURRENT_BINARY_DIR}/generated/demo_scene_text.hpp staples_demo_scene
                   ${CMAKE_SOURCE_DIR}/assets/scenes/demo.toml)
# The version (git describe) is taken at build time: a target that always runs rewrites
# generated/version.cpp when the description changed (cmake/version.cmake).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/generated/version.hpp
     "#pragma once\n/// git describe of the source tree when the engine was built.\nextern const char staples_version[];\n")
set(STAPLES_VERSION_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp)
set(STAPLES_VERSION_COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${STAPLES_VERSION_CPP}
    -DFALLBACK=${PROJECT_VERSION} -DGIT=${GIT_EXECUTABLE} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake)
execute_process(COMMAND ${STAPLES_VERSION_COMMAND})
add_custom_target(staples_version_file COMMAND ${STAPLES_VERSION_COMMAND} BYPRODUCTS ${STAPLES_VERSION_CPP}
                  COMMENT "staples version from git describe")

add_library(staples_engine STATIC
  error.cpp
  team.cpp
  staple.cpp
  shape.cpp
  contact.cpp
  state.cpp
  rods.cpp
  spatial_order.cpp
  neighbours.cpp
  pair_kernel.cpp
  forces.cpp
  integrator.cpp
  placement.cpp
  packing.cpp
  observables.cpp
  observables_blocks.cpp
  observables_angles.cpp
  observables_correlations.cpp
  observables_rotation.cpp
  observables_fabric.cpp
  observables_overlaps.cpp
  state_checks.cpp
  observables_stress.cpp
  io.cpp
  scene.cpp
  scene_keys.cpp
  output_dir.cpp
  snapshot_builder.cpp
  stepper.cpp
  run.cpp
  minimize.cpp
  rattlers.cpp
  quasistatic.cpp
  energy_run.cpp
  run_writers.cpp
  trigger.cpp
  checkpoint.cpp
  trajectory_export.cpp
  rods_outline.cpp
  frame_sink.cpp
  ${STAPLES_VERSION_CPP}
  ${CMAKE_CURRENT_BINARY_DIR}/generated/demo_scene_text.hpp)
add_dependencies(staples_engine staples_version_file)
# The public headers are include/staples/*.hpp: code outside the engine writes
# #include "staples/scene.hpp" and sees nothing of src/. The engine's own sources (and
# the tests, through staples_internal) name both kinds without a prefix.
target_include_directories(staples_engine
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include/staples ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(staples_engine
  PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json Boost::headers staples_warnings)
set_target_properties(staples_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The SIMD layer (cmake/simd.cmake) stays private: only the kernels' .cpp files see xsimd.
if(STAPLES_USE_XSIMD)
  target_include_directories(staples_engine PRIVATE ${XSIMD_INCLUDE_DIR})
  target_compile_definitions(staples_engine PRIVATE STAPLES_HAVE_XSIMD=1)
endif()

# The engine's internal headers (src/*.hpp) for white-box tests, which alone link this.
add_library(staples_internal INTERFACE)
target_include_directories(staples_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/include/staples)
target_link_libraries(staples_internal INTERFACE staples_engine nlohmann_json::nlohmann_json)
# Boost.Geometry's templates take long to optimise, and the union runs once per export.
set_source_files_properties(rods_outline.cpp PROPERTIES COMPILE_OPTIONS "-O1")
