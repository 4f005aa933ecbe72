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

# The engine in rooms, lowest first; a room sees the headers of its own folder and of the
# rooms below it, never of those above (tests/boundary checks the public headers too).
#   base         errors, the version string
#   simd         the SIMD layer (xsimd types, gathers, masks)
#   geometry     the staple and other shapes, contacts of segments, the state
#   engine       rod arrays, thread team, spatial order, neighbour list, pair kernel,
#                forces, integrators, FIRE, rattlers, placement
#   io           state files, checkpoints, exports, output directories, snapshots, packings
#   scene        scene files and their key table, triggers, the writer interface
#   observables  the paper's measurements
#   run          stages to legs, the run loop, its writers, energy scenes, quasistatic
set(STAPLES_ROOMS base simd geometry engine io scene observables run)
set(staples_room_base_sources base/error.cpp ${STAPLES_VERSION_CPP})
set(staples_room_simd_sources)
set(staples_room_geometry_sources geometry/staple.cpp geometry/shape.cpp geometry/contact.cpp geometry/state.cpp)
set(staples_room_engine_sources engine/team.cpp engine/rods.cpp engine/spatial_order.cpp engine/neighbours.cpp
    engine/pair_kernel.cpp engine/forces.cpp engine/integrator.cpp engine/minimize.cpp engine/rattlers.cpp
    engine/placement.cpp)
set(staples_room_io_sources io/io.cpp io/checkpoint.cpp io/output_dir.cpp io/trajectory_export.cpp
    io/rods_outline.cpp io/snapshot_builder.cpp io/packing.cpp)
set(staples_room_scene_sources scene/scene.cpp scene/scene_keys.cpp scene/trigger.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/generated/demo_scene_text.hpp)
set(staples_room_observables_sources observables/observables.cpp observables/paper_settings.cpp
    observables/paper_observable.cpp observables/paper_angles.cpp observables/paper_rotation.cpp
    observables/paper_fabric.cpp observables/paper_stress.cpp observables/paper_correlations.cpp
    observables/observables_blocks.cpp
    observables/observables_angles.cpp observables/observables_correlations.cpp observables/observables_rotation.cpp
    observables/observables_fabric.cpp observables/observables_stress.cpp observables/observables_overlaps.cpp
    observables/state_checks.cpp)
set(staples_room_run_sources run/budget.cpp run/stepper.cpp run/run.cpp run/run_writers.cpp run/energy_run.cpp run/quasistatic.cpp
    run/frame_sink.cpp)

add_library(staples_engine STATIC)
set(_below "")
foreach(room IN LISTS STAPLES_ROOMS)
  list(APPEND _below ${CMAKE_CURRENT_SOURCE_DIR}/${room})
  if(NOT staples_room_${room}_sources)
    continue()  # header-only
  endif()
  add_library(staples_room_${room} OBJECT ${staples_room_${room}_sources})
  target_include_directories(staples_room_${room}
    PRIVATE ${_below} ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/include/staples
            ${CMAKE_CURRENT_BINARY_DIR}/generated)
  target_link_libraries(staples_room_${room}
    PRIVATE Eigen3::Eigen tomlplusplus::tomlplusplus Threads::Threads nlohmann_json::nlohmann_json Boost::headers
            staples_warnings)
  set_target_properties(staples_room_${room} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(STAPLES_USE_XSIMD)
    # The SIMD layer stays private: only the engine's own .cpp files see xsimd.
    target_include_directories(staples_room_${room} PRIVATE ${XSIMD_INCLUDE_DIR})
    target_compile_definitions(staples_room_${room} PRIVATE STAPLES_HAVE_XSIMD=1)
  endif()
  add_dependencies(staples_room_${room} staples_version_file)
  target_link_libraries(staples_engine PRIVATE staples_room_${room})
endforeach()
set(STAPLES_ROOM_DIRS ${_below} PARENT_SCOPE)
add_dependencies(staples_engine staples_version_file)
# The public headers are include/staples/*.hpp: code outside the engine writes
# #include "staples/scene.hpp" and sees nothing of src/. The engine's own sources (and
# the tests, through staples_internal) name both kinds without a prefix.
target_include_directories(staples_engine PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(staples_engine PUBLIC Eigen3::Eigen tomlplusplus::tomlplusplus Threads::Threads)
set_target_properties(staples_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The engine's internal headers (src/<room>/*.hpp) for white-box tests, which alone link this.
add_library(staples_internal INTERFACE)
target_include_directories(staples_internal INTERFACE ${_below} ${PROJECT_SOURCE_DIR}/include/staples
                           ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(staples_internal INTERFACE staples_engine nlohmann_json::nlohmann_json)
if(STAPLES_USE_XSIMD)
  # White-box tests of the SIMD layer see the engine's vector types.
  target_include_directories(staples_internal INTERFACE ${XSIMD_INCLUDE_DIR})
  target_compile_definitions(staples_internal INTERFACE STAPLES_HAVE_XSIMD=1)
endif()
# Boost.Geometry's templates take long to optimise, and the union runs once per export.
set_source_files_properties(io/rods_outline.cpp PROPERTIES COMPILE_OPTIONS "-O1")
