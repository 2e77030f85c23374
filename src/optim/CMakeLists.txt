# Generic optimisers (hill climber, GA, CMA-ES, NSGA-II, Nelder-Mead), Pareto tools, greedy D-optimal
# experiment design, the lock-step generation loop and the parallel batch evaluator. Knows nothing of fins.
find_package(Boost 1.74 REQUIRED)
add_library(finforge_optim optimizer.cpp batch_evaluator.cpp lockstep.cpp nelder_mead.cpp experiment_design.cpp
            cmaes.cpp nsga2.cpp pareto.cpp)
target_link_libraries(finforge_optim PUBLIC finforge_core PRIVATE Eigen3::Eigen Boost::headers)
