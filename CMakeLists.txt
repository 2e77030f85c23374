cmake_minimum_required(VERSION 3.25)
project(finforge VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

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
)
target_include_directories(finforge_sim PUBLIC src)
target_link_libraries(finforge_sim PUBLIC PkgConfig::ODE Eigen3::Eigen nlohmann_json::nlohmann_json
                      Threads::Threads)
target_compile_definitions(finforge_sim PUBLIC FINFORGE_VERSION="${PROJECT_VERSION}")

add_executable(finforge
  src/cli/main.cpp
  src/cli/cli_common.cpp
  src/cli/cmd_simulate.cpp
  src/cli/cmd_bench.cpp
)
target_link_libraries(finforge PRIVATE finforge_sim CLI11::CLI11)
set_target_properties(finforge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
