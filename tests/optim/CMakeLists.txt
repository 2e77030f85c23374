finforge_test(optim_tests SOURCES optimizer_test.cpp nelder_mead_test.cpp cmaes_test.cpp nsga2_test.cpp experiment_design_test.cpp
              LIBS finforge_optim LABELS "threads")

# The reference implementation the CMA-ES is compared with (Debian libpagmo-dev, installed by the setup
# script); the comparison is skipped, with a message, on a machine without it.
find_package(Pagmo QUIET)
if(Pagmo_FOUND)
  finforge_test(cmaes_pagmo_test SOURCES cmaes_pagmo_test.cpp LIBS finforge_optim Pagmo::pagmo)
else()
  message(STATUS "pagmo2 not found: cmaes_pagmo_test is not built")
endif()
