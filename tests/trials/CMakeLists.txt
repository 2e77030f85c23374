finforge_test(trials_tests SOURCES trials_test.cpp trial_analysis_test.cpp next_fins_test.cpp calibration_fit_test.cpp block_model_test.cpp track_test.cpp tank_resolution_test.cpp LIBS finforge_trials)
# The simulated lab: about a minute of simulation, so out of the sanitizer passes.
finforge_test(trials_lab_tests SOURCES simulated_lab_test.cpp LIBS finforge_trials LABELS "external")
# Calibrations of the fin's damping and modulus: several hundred simulations, out of the sanitizer passes.
finforge_test(trials_calibration_tests SOURCES calibration_fin_test.cpp LIBS finforge_trials LABELS "external")
