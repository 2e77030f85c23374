# The PolyJet database (embedded from the JSON files beside this one), its loader and matching.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/polyjet_materials.json FINFORGE_MATERIALS_JSON)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/connex350_printer.json FINFORGE_PRINTER_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS polyjet_materials.json connex350_printer.json)
configure_file(embedded_materials.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_materials.cpp @ONLY)
add_library(finforge_materials material_database.cpp derived_modulus.cpp printer_state.cpp fin_material_lookup.cpp material_match.cpp
            speed_interval.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/embedded_materials.cpp)
target_include_directories(finforge_materials PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(finforge_materials PUBLIC finforge_sim finforge_optim)
