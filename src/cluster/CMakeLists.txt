# Evolution over MPI (Open MPI, found with CMake's FindMPI): rank 0 runs the command, every rank
# simulates. Built only where MPI is found; the binary then runs with or without mpirun.
add_library(finforge_cluster mpi_cluster.cpp)
target_link_libraries(finforge_cluster PUBLIC finforge_evolve PRIVATE MPI::MPI_CXX)
