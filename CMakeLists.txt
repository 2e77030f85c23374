cmake_minimum_required(VERSION 3.25)
project(finforge VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)
# Before find_package(CGAL): its config declares BUILD_TESTING with a default of OFF.
include(CTest)

find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# The simulator: fin model, hydrodynamics, ODE glue, analytic model. Knows nothing above it.
add_library(finforge_sim
  src/units.cpp
  src/fin_design.cpp
  src/json_reader.cpp
  src/design_io.cpp
  src/hydrodynamics.cpp
  src/simulation.cpp
  src/trajectory.cpp
  src/simulation_report.cpp
  src/analytic_model.cpp
)
target_include_directories(finforge_sim PUBLIC src)
target_link_libraries(finforge_sim PUBLIC PkgConfig::ODE Eigen3::Eigen nlohmann_json::nlohmann_json
                      Threads::Threads)
target_compile_definitions(finforge_sim PUBLIC FINFORGE_VERSION="${PROJECT_VERSION}")

# Generic plotting (SVG), used by every stage that draws a figure.
add_library(finforge_plot src/svg_plot.cpp)
target_include_directories(finforge_plot PUBLIC src)

# Generic optimisers and the parallel batch evaluator: know nothing of fins.
add_library(finforge_optim src/optimizer.cpp src/thread_pool.cpp src/batch_evaluator.cpp)
target_include_directories(finforge_optim PUBLIC src)
target_link_libraries(finforge_optim PUBLIC Threads::Threads)

# The materials database (embedded from materials/*.json) and matching. Builds on the simulator.
file(READ ${PROJECT_SOURCE_DIR}/materials/polyjet_materials.json FINFORGE_MATERIALS_JSON)
file(READ ${PROJECT_SOURCE_DIR}/materials/connex350_printer.json FINFORGE_PRINTER_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             materials/polyjet_materials.json materials/connex350_printer.json)
configure_file(materials/embedded_materials.cpp.in ${CMAKE_BINARY_DIR}/embedded_materials.cpp @ONLY)
add_library(finforge_materials materials/material_database.cpp materials/material_match.cpp
            ${CMAKE_BINARY_DIR}/embedded_materials.cpp)
target_include_directories(finforge_materials PUBLIC materials)
target_link_libraries(finforge_materials PUBLIC finforge_sim finforge_optim)

# Evolution of fins: experiments (free or printable genomes), the runner with checkpoints, its figures.
add_library(finforge_evolve src/experiment.cpp src/evolution_runner.cpp src/evolution_figures.cpp)
target_link_libraries(finforge_evolve PUBLIC finforge_sim finforge_optim finforge_materials finforge_plot)

# Printable meshes: CGAL solids (in export/fin_mesh.cpp only: it compiles slowly), STL through assimp,
# 3MF through lib3mf (no CMake config: found by hand; its pkg-config adds a -lzip that is not needed).
find_package(CGAL REQUIRED)
find_package(assimp REQUIRED)
find_library(LIB3MF_LIBRARY NAMES 3MF REQUIRED)
find_path(LIB3MF_INCLUDE_DIR Model/COM/NMR_DLLInterfaces.h PATH_SUFFIXES lib3mf REQUIRED)
add_library(finforge_export export/fin_mesh.cpp export/mesh_files.cpp export/fin_export.cpp)
target_include_directories(finforge_export PUBLIC export PRIVATE ${LIB3MF_INCLUDE_DIR})
target_link_libraries(finforge_export PUBLIC finforge_materials PRIVATE CGAL::CGAL assimp::assimp ${LIB3MF_LIBRARY})

# Test-tank trials: plans, sheets, statistics, analysis and calibration. Builds on materials.
add_library(finforge_trials export/trial_statistics.cpp export/trial_plan.cpp export/trial_analysis.cpp)
target_include_directories(finforge_trials PUBLIC export)
target_link_libraries(finforge_trials PUBLIC finforge_materials finforge_plot)

# The whole job (`finforge run`) and its report: sits on every stage above.
file(READ ${PROJECT_SOURCE_DIR}/examples/pipeline_default.json FINFORGE_DEFAULT_PIPELINE_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS examples/pipeline_default.json)
configure_file(src/embedded_pipeline.cpp.in ${CMAKE_BINARY_DIR}/embedded_pipeline.cpp @ONLY)
add_library(finforge_pipeline src/pipeline.cpp src/pipeline_report.cpp src/fin_figures.cpp
            ${CMAKE_BINARY_DIR}/embedded_pipeline.cpp)
target_link_libraries(finforge_pipeline PUBLIC finforge_evolve finforge_materials finforge_export finforge_trials)

add_executable(finforge
  src/cli/main.cpp
  src/cli/cli_common.cpp
  src/cli/cmd_simulate.cpp
  src/cli/cmd_bench.cpp
  src/cli/cmd_evolve.cpp
  src/cli/cmd_sweep.cpp
  src/cli/cmd_materials.cpp
  src/cli/cmd_export.cpp
  src/cli/cmd_trials.cpp
  src/cli/cmd_run.cpp
)
target_link_libraries(finforge PRIVATE finforge_sim finforge_evolve finforge_pipeline CLI11::CLI11)
set_target_properties(finforge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
