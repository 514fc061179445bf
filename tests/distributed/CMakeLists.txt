# Distributed rendering (docs/distributed.md): the partitioning and compositing arithmetic, and `ugvr render`
# under mpirun compared with the single-process renderer. Needs MPI (UGVR_HAVE_MPI) and its launcher.
if(NOT UGVR_HAVE_MPI OR NOT MPIEXEC_EXECUTABLE)
  return()
endif()
ugvr_add_gtest(ugvr_distributed_tests distribution_test.cpp mpi_run_test.cpp)
target_compile_definitions(ugvr_distributed_tests PRIVATE UGVR_BINARY="$<TARGET_FILE:ugvr>" UGVR_MPIEXEC="${MPIEXEC_EXECUTABLE}")
add_dependencies(ugvr_distributed_tests ugvr)
