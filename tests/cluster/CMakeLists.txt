# Sweeps on a real Slurm and under mpirun (issue 13): label `cluster`. The scripts skip
# (exit 77) where slurm-wlm, munge, root or OpenMPI are missing; CI has them all.
set(_here ${CMAKE_CURRENT_LIST_DIR})
set(_tmp ${CMAKE_CURRENT_BINARY_DIR}/tmp)
add_test(NAME cluster_slurm_array
         COMMAND bash ${_here}/slurm.sh $<TARGET_FILE:staples> ${PROJECT_SOURCE_DIR}/tools/slurm-local.sh ${_tmp}/slurm)
set_tests_properties(cluster_slurm_array PROPERTIES LABELS cluster TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
if(STAPLES_HAVE_MPI)
  add_test(NAME cluster_mpi_sweep COMMAND bash ${_here}/mpi.sh $<TARGET_FILE:staples> ${_tmp}/mpi)
  set_tests_properties(cluster_mpi_sweep PROPERTIES LABELS cluster TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()
