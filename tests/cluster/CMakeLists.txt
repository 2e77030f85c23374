# mpirun on the finforge binary: runs whole evolutions, so left out of the sanitizer passes.
finforge_test(mpi_tests SOURCES mpi_test.cpp LIBS finforge_core LABELS "external")
