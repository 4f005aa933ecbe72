add_executable(staples main.cpp commands.cpp sweep.cpp sweep_file.cpp sweep_identity.cpp sweep_runners.cpp
               sweep_collect.cpp export_command.cpp)
target_link_libraries(staples PRIVATE staples_engine CLI11::CLI11 nlohmann_json::nlohmann_json staples_warnings)
# Command-line code lives here (app/), never in the libraries: `staples render` and
# `staples view` are built with the renderer and the viewer they drive.
if(TARGET staples_render)
  target_sources(staples PRIVATE render_command.cpp)
  target_link_libraries(staples PRIVATE staples_render)
  target_compile_definitions(staples PRIVATE STAPLES_HAVE_RENDER=1)
endif()
if(TARGET staples_viewer)
  target_sources(staples PRIVATE view_command.cpp)
  target_link_libraries(staples PRIVATE staples_viewer)
  target_compile_definitions(staples PRIVATE STAPLES_HAVE_VIEWER=1)
endif()
# `staples sweep --mpi` (an MPI job's ranks share a grid): built where MPI is found
# (Debian: libopenmpi-dev). The engine and every other command never call MPI.
option(STAPLES_MPI "Build `staples sweep --mpi` when an MPI library is found" ON)
if(STAPLES_MPI)
  find_package(MPI COMPONENTS C QUIET)
endif()
if(STAPLES_MPI AND MPI_C_FOUND)
  target_sources(staples PRIVATE sweep_mpi.cpp)
  target_link_libraries(staples PRIVATE MPI::MPI_C)
  target_compile_definitions(staples PRIVATE STAPLES_HAVE_MPI=1 OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  set(STAPLES_HAVE_MPI ON PARENT_SCOPE)
  message(STATUS "Staples MPI: ${MPI_C_VERSION}")
else()
  set(STAPLES_HAVE_MPI OFF PARENT_SCOPE)
  message(STATUS "Staples MPI: off (staples sweep --mpi not built)")
endif()
set_target_properties(staples PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS staples RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# What `staples --version` reports about this build (a generated header: the values hold
# characters a compile definition would not survive).
string(REPLACE ";" " " _staples_arch "${STAPLES_ARCH_FLAGS}")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.hpp CONTENT
"#pragma once
#define STAPLES_BUILD_SIMD \"${_simd} (flags: ${_staples_arch}, xsimd: ${STAPLES_USE_XSIMD})\"
#define STAPLES_BUILD_TYPE \"${CMAKE_BUILD_TYPE}\"
#define STAPLES_BUILD_COMPILER \"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\"
")
target_include_directories(staples PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
