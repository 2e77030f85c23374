# Test-tank trials: statistics, randomised plans and sheets, analysis and calibration, choosing the next
# fins, and the simulated lab.
find_package(Boost 1.74 REQUIRED)
add_library(finforge_trials trial_statistics.cpp trial_plan.cpp trial_sheets.cpp trial_analysis.cpp trial_sessions.cpp block_model.cpp track.cpp trial_part.cpp tank_resolution.cpp
            calibration_fit.cpp next_fins.cpp simulated_lab.cpp)
target_link_libraries(finforge_trials PUBLIC finforge_materials PRIVATE Eigen3::Eigen Boost::headers)
