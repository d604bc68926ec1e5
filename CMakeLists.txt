# plinth: object placement planning as a batch evaluation engine.
# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.22)
project(plinth VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# where the shared real models live; tests and benchmarks read them through this one path
set(PLINTH_DATASETS_DEFAULT "${CMAKE_SOURCE_DIR}/../shared/datasets" CACHE PATH
    "Default folder of the shared real datasets (PLINTH_DATASETS overrides it at run time)")

# ---- dependencies: every package the design names, found once here ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(embree 3 REQUIRED)
find_package(CGAL REQUIRED)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
find_package(TBB REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
# Bullet (the physics referee) through its pkg-config file
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
# HACD (libbullet-extras-dev) ships a library and headers under bullet/HACD, no pkg-config file
find_path(HACD_INCLUDE_DIR HACD/hacdHACD.h PATH_SUFFIXES bullet REQUIRED)
find_library(HACD_LIBRARY HACD REQUIRED)
add_library(HACD::HACD UNKNOWN IMPORTED)
set_target_properties(HACD::HACD PROPERTIES IMPORTED_LOCATION "${HACD_LIBRARY}"
                      INTERFACE_INCLUDE_DIRECTORIES "${HACD_INCLUDE_DIR}")

# the reach test: orocos KDL (kinematics) and urdfdom (robot files)
find_package(orocos_kdl REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

# MPI (Open MPI) for sweeps across ranks; without it plinth builds and shards with --shard only
find_package(MPI COMPONENTS CXX)
if(NOT MPI_CXX_FOUND)
  message(STATUS "MPI not found: plinth sweep runs without mpirun (install libopenmpi-dev)")
endif()

# SuiteSparse 5 ships no CMake config: find CXSparse and Mongoose by hand
find_path(CXSPARSE_INCLUDE_DIR cs.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CXSPARSE_LIBRARY cxsparse REQUIRED)
find_path(MONGOOSE_INCLUDE_DIR Mongoose.hpp PATH_SUFFIXES suitesparse REQUIRED)
find_library(MONGOOSE_LIBRARY mongoose REQUIRED)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(SuiteSparse::CXSparse UNKNOWN IMPORTED)
set_target_properties(SuiteSparse::CXSparse PROPERTIES IMPORTED_LOCATION ${CXSPARSE_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${CXSPARSE_INCLUDE_DIR})
add_library(SuiteSparse::Mongoose UNKNOWN IMPORTED)
set_target_properties(SuiteSparse::Mongoose PROPERTIES IMPORTED_LOCATION ${MONGOOSE_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${MONGOOSE_INCLUDE_DIR}
                      INTERFACE_LINK_LIBRARIES ${SUITESPARSE_CONFIG_LIBRARY})

# OpenCV: Debian's CMake config comes only with the 150-package libopencv-dev; plinth needs three
# modules, so find those directly when the config is absent
find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs)
if(NOT OpenCV_FOUND)
  find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  foreach(module core imgproc imgcodecs)
    find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
    add_library(opencv_${module} UNKNOWN IMPORTED)
    set_target_properties(opencv_${module} PROPERTIES IMPORTED_LOCATION ${OPENCV_${module}_LIBRARY}
                          INTERFACE_INCLUDE_DIRECTORIES ${OPENCV_INCLUDE_DIR})
  endforeach()
  set(OpenCV_LIBS opencv_core opencv_imgproc opencv_imgcodecs)
endif()

# warnings for the project's own code
add_library(plinth_warnings INTERFACE)
target_compile_options(plinth_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wno-unused-parameter)

# sanitizer and fuzzing builds (make sanitize, make tsan, make fuzz; each in its own build folder):
# every target of the project is instrumented, the system libraries are not
set(PLINTH_SANITIZE "" CACHE STRING
    "Sanitizers to instrument with, as -fsanitize= takes them (address,undefined or thread)")
option(PLINTH_FUZZ "Build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
if(PLINTH_SANITIZE)
  add_compile_options(-fsanitize=${PLINTH_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${PLINTH_SANITIZE})
endif()
# under TSan the parallel loops run on std::threads, whose hand-offs it sees (kernels/parallel_for.h)
if(PLINTH_SANITIZE MATCHES "thread")
  add_compile_definitions(PLINTH_STD_THREADS)
endif()
if(PLINTH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PLINTH_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

enable_testing()
add_subdirectory(kernels)
add_subdirectory(engine)
add_subdirectory(datasets)
add_subdirectory(tests)
add_subdirectory(bench)
