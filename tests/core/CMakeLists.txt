finforge_test(core_tests SOURCES units_test.cpp json_reader_test.cpp files_test.cpp thread_pool_test.cpp uuid_test.cpp progress_test.cpp
              svg_plot_test.cpp
              LIBS finforge_core LABELS "threads")
