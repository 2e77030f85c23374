find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per library folder (tests/<folder> mirrors src/<folder>); ctest runs each case alone.
# Labels let a pass pick its tests: `ctest -L threads` (the threaded ones, for ThreadSanitizer),
# `ctest -LE external` (all but those that run the slicer, the browser or the full pipeline).
function(finforge_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE FINFORGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             FINFORGE_BINARY="$<TARGET_FILE:finforge>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS "${T_LABELS}")
endfunction()

foreach(folder core sim optim evolve materials export trials pipeline cli fuzz)
  add_subdirectory(${folder})
endforeach()
if(TARGET finforge_cluster)
  add_subdirectory(cluster)
endif()
if(TARGET finforge_python)
  add_subdirectory(python)
endif()
