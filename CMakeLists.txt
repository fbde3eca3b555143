cmake_minimum_required(VERSION 3.18)
project(bogie VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

if(DEFINED SKBUILD_PROJECT_NAME)
  set(BOGIE_BUILD_PYTHON_DEFAULT ON)
else()
  set(BOGIE_BUILD_PYTHON_DEFAULT OFF)
endif()
option(BOGIE_BUILD_PYTHON "Build the Python extension module bogie._core" ${BOGIE_BUILD_PYTHON_DEFAULT})
option(BOGIE_BUILD_TESTS "Build the C++ unit tests (ctest)" OFF)
option(BOGIE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Eigen comes from the cmeel-eigen wheel (PyPI); its prefix is asked of the Python that builds us.
if(BOGIE_BUILD_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
else()
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter)
endif()
execute_process(
  COMMAND "${Python_EXECUTABLE}" -m cmeel cmake
  OUTPUT_VARIABLE BOGIE_CMEEL_PREFIX
  OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET)
if(BOGIE_CMEEL_PREFIX)
  list(APPEND CMAKE_PREFIX_PATH "${BOGIE_CMEEL_PREFIX}")
endif()
find_package(Eigen3 3.4 CONFIG REQUIRED)

if(BOGIE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)

add_library(bogie_core STATIC
  cpp/src/parameters.cpp
  cpp/src/model.cpp
  cpp/src/stability.cpp
  cpp/src/case_batch.cpp
  cpp/src/batch.cpp
  cpp/src/critical_speed.cpp
  cpp/src/eigenvalues.cpp
  cpp/src/delay.cpp
  cpp/src/sensitivity.cpp
  cpp/src/sqp.cpp
  cpp/src/gain_design.cpp
  cpp/src/contact.cpp
  cpp/src/nonlinear.cpp
  cpp/src/simulation.cpp)
target_include_directories(bogie_core PUBLIC cpp/include)
target_link_libraries(bogie_core PUBLIC Eigen3::Eigen Threads::Threads)
target_compile_options(bogie_core PRIVATE -Wall -Wextra -Wpedantic)
# The four-lane eigenvalue solver gives each lane the one-matrix solver's bits only if neither is
# contracted into FMA (as -march=native could); the difference would be round-off, not an error.
set_source_files_properties(cpp/src/eigenvalues.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# Eigen's headers are most of every translation unit's compile time: parsed once.
target_precompile_headers(bogie_core PRIVATE <Eigen/Dense> <complex> <vector>)

if(BOGIE_BUILD_PYTHON)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_core
    cpp/bindings/module.cpp
    cpp/bindings/bind_parameters.cpp
    cpp/bindings/bind_model.cpp
    cpp/bindings/bind_stability.cpp
    cpp/bindings/bind_delay.cpp
    cpp/bindings/bind_sensitivity.cpp
    cpp/bindings/bind_design.cpp
    cpp/bindings/bind_nonlinear.cpp)
  target_link_libraries(_core PRIVATE bogie_core)
  target_compile_options(_core PRIVATE -Wall -Wextra)
  install(TARGETS _core DESTINATION bogie)
endif()

if(BOGIE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
