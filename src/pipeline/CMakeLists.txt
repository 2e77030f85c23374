# The whole job (`finforge run`) and its report: sits on every stage below.
file(READ ${PROJECT_SOURCE_DIR}/examples/pipeline_default.json FINFORGE_DEFAULT_PIPELINE_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/pipeline_default.json)
configure_file(embedded_pipeline.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_pipeline.cpp @ONLY)
add_library(finforge_pipeline pipeline.cpp pipeline_file.cpp pipeline_report.cpp fin_figures.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/embedded_pipeline.cpp)
target_link_libraries(finforge_pipeline PUBLIC finforge_evolve finforge_materials finforge_export finforge_trials)
