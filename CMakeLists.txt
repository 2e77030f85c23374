cmake_minimum_required(VERSION 3.25)
project(finforge VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)
# Same bytes on every machine that runs the same binary, and across builds: no fused multiply-add
# contraction (GCC contracts by default in C++ wherever the target has FMA, -march=native say).
add_compile_options(-ffp-contract=off)

# CI's habit passes (README, "Checks"): warnings as errors, and the sanitizers.
option(FINFORGE_WERROR "Treat compiler warnings as errors" OFF)
set(FINFORGE_SANITIZE "" CACHE STRING "Sanitizers to build with: '', 'address;undefined' or 'thread'")
if(FINFORGE_WERROR)
  add_compile_options(-Werror)
endif()
if(FINFORGE_SANITIZE)
  # -O1 after the build type's flags: fast enough to run the suite on 2 cores, still precise stacks.
  # -g1 (line tables and function names, no variables) is all a sanitizer's report uses, and compiles
  # a quarter faster than -g (pipeline.cpp under ASan: 21.4 s against 27.9 s).
  list(JOIN FINFORGE_SANITIZE "," sanitizers)
  add_compile_options(-O1 -g1 -fsanitize=${sanitizers} -fno-omit-frame-pointer)
  # GCC 12 reports false "maybe uninitialized" inside libstdc++'s <regex> and <functional> once the
  # sanitizers instrument them (GCC's manual warns of this); the release build keeps the warning.
  add_compile_options(-Wno-maybe-uninitialized)
  if("undefined" IN_LIST FINFORGE_SANITIZE)
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  add_link_options(-fsanitize=${sanitizers})
endif()

# Before find_package(CGAL): its config declares BUILD_TESTING with a default of OFF.
include(CTest)

find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Open MPI (README, "On a cluster"): optional at build time; without it finforge runs on one machine.
find_package(MPI COMPONENTS CXX)
# Python (README, "From Python"): Debian's own interpreter, whose python3-* packages (numpy, pytest,
# nbconvert) the module and its tests use; not a python3 that happens to come first on PATH. Left out of
# the sanitizer builds: an instrumented module cannot load into an uninstrumented interpreter.
option(FINFORGE_PYTHON "Build the Python module (needs pybind11-dev, python3-dev)" ON)
if(FINFORGE_PYTHON AND NOT FINFORGE_SANITIZE)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 CONFIG)
  endif()
endif()
if(pybind11_FOUND)
  # The static libraries go into the module too.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# One folder per library, dependencies pointing down only: each folder's target_link_libraries is the one
# statement of the layers (scripts/check_habits.py derives them from it and checks the README's chain).
add_subdirectory(src/core)
add_subdirectory(src/sim)
add_subdirectory(src/optim)
add_subdirectory(materials)
add_subdirectory(src/evolve)
if(MPI_CXX_FOUND)
  add_subdirectory(src/cluster)
endif()
add_subdirectory(export)
add_subdirectory(src/trials)
add_subdirectory(src/pipeline)
add_subdirectory(src/cli)
if(pybind11_FOUND)
  add_subdirectory(src/python)
endif()

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
