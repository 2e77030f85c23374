# Run the binary as a user would.
finforge_test(cli_tests SOURCES cli_simulate_test.cpp cli_materials_test.cpp cli_export_test.cpp cli_trials_test.cpp
              cli_battery_test.cpp
              LIBS finforge_core)
add_dependencies(cli_tests finforge)
# The full pipeline, headless Chromium and every README command.
finforge_test(cli_run_tests SOURCES cli_run_test.cpp readme_test.cpp cli_database_test.cpp LIBS finforge_core LABELS "external")
add_dependencies(cli_run_tests finforge)
# SIGKILL at several moments of `evolve` and `run`, then --resume; two writers into one folder.
finforge_test(cli_kill_tests SOURCES cli_kill_test.cpp LIBS finforge_core LABELS "external")
add_dependencies(cli_kill_tests finforge)
