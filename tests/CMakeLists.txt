find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per library; ctest runs each test case on its own.
function(finforge_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${FINFORGE_TEST_LIBS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

set(FINFORGE_TEST_LIBS finforge_sim)
finforge_test(sim_tests
  units_test.cpp
  fin_design_test.cpp
  hydrodynamics_test.cpp
  simulation_test.cpp
  simulation_stability_test.cpp
  simulation_accuracy_test.cpp
  analytic_model_test.cpp
)
# Counts heap allocations through a replaced global operator new: a binary of its own.
finforge_test(step_allocation_test step_allocation_test.cpp)


set(FINFORGE_TEST_LIBS finforge_optim)
finforge_test(optim_tests optimizer_test.cpp)

set(FINFORGE_TEST_LIBS finforge_evolve)
finforge_test(evolve_tests evolution_test.cpp)
target_compile_definitions(evolve_tests PRIVATE FINFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

set(FINFORGE_TEST_LIBS finforge_evolve finforge_materials)
finforge_test(materials_tests materials_test.cpp)
target_compile_definitions(materials_tests PRIVATE FINFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

set(FINFORGE_TEST_LIBS finforge_export)
finforge_test(export_tests export_test.cpp slicer_test.cpp)

set(FINFORGE_TEST_LIBS finforge_trials)
finforge_test(trials_tests trials_test.cpp)
target_compile_definitions(trials_tests PRIVATE FINFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

set(FINFORGE_TEST_LIBS finforge_sim)
finforge_test(cli_tests cli_test.cpp cli_materials_test.cpp cli_export_test.cpp
               cli_trials_test.cpp cli_run_test.cpp)
target_compile_definitions(cli_tests PRIVATE FINFORGE_BINARY="$<TARGET_FILE:finforge>"
                           FINFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_tests finforge)

set(FINFORGE_TEST_LIBS "")
finforge_test(readme_tests readme_test.cpp)
target_compile_definitions(readme_tests PRIVATE FINFORGE_BINARY="$<TARGET_FILE:finforge>"
                           FINFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(readme_tests finforge)
