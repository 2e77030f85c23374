finforge_test(sim_tests
  SOURCES fin_design_test.cpp hydrodynamics_test.cpp simulation_test.cpp simulation_stability_test.cpp
          simulation_accuracy_test.cpp analytic_model_test.cpp fin_shape_test.cpp root_strain_test.cpp
          design_fields_test.cpp chain_constraints_test.cpp
  LIBS finforge_sim)
# The batch API and the sweep: threaded, so also run under ThreadSanitizer.
finforge_test(sim_batch_tests SOURCES batch_test.cpp LIBS finforge_sim LABELS "threads")
# Counts heap allocations through a replaced global operator new: a binary of its own (and not under
# the sanitizers, which replace operator new themselves).
finforge_test(step_allocation_test SOURCES step_allocation_test.cpp LIBS finforge_sim LABELS "no_sanitizer")
# The replaced operator new/delete pair malloc and free on purpose; GCC cannot see that they match.
target_compile_options(step_allocation_test PRIVATE -Wno-mismatched-new-delete)
