# Units, the one error type, progress lines, the seeded random engine, files (bounded reads, the one atomic write), strict JSON reading, the thread pool, SVG charts.
# Knows nothing of fins.
add_library(finforge_core units.cpp files.cpp csv.cpp random.cpp json_reader.cpp output_lock.cpp progress.cpp thread_pool.cpp svg_plot.cpp uuid.cpp)
target_include_directories(finforge_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(finforge_core PUBLIC nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(finforge_core PUBLIC FINFORGE_VERSION="${PROJECT_VERSION}")
