# The whole job (`finforge run`) and its report: sits on every stage below.
file(READ ${PROJECT_SOURCE_DIR}/examples/pipeline_default.json FINFORGE_DEFAULT_PIPELINE_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/pipeline_default.json)
configure_file(embedded_pipeline.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_pipeline.cpp @ONLY)
# three.js and its orbit controls from Debian's libjs-three (scripts/setup.sh), embedded in report.html's
# 3D view so that the report works offline; never downloaded.
set(FINFORGE_THREE_DIR /usr/share/javascript/three CACHE PATH "libjs-three's folder (three.min.js)")
foreach(js three.min.js examples/js/controls/OrbitControls.js)
  if(NOT EXISTS ${FINFORGE_THREE_DIR}/${js})
    message(FATAL_ERROR "${FINFORGE_THREE_DIR}/${js} not found: install libjs-three (scripts/setup.sh)")
  endif()
endforeach()
file(READ ${FINFORGE_THREE_DIR}/three.min.js FINFORGE_THREE_JS)
file(READ ${FINFORGE_THREE_DIR}/examples/js/controls/OrbitControls.js FINFORGE_ORBIT_CONTROLS_JS)
configure_file(embedded_three.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_three.cpp @ONLY)
add_library(finforge_pipeline pipeline.cpp pipeline_file.cpp pipeline_report.cpp pipeline_voxel.cpp fin_figures.cpp
            part_viewer.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/embedded_pipeline.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_three.cpp)
target_link_libraries(finforge_pipeline PUBLIC finforge_evolve finforge_materials finforge_export finforge_trials)
