finforge_test(trials_tests SOURCES trials_test.cpp calibration_fit_test.cpp LIBS finforge_trials)
