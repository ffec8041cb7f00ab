cmake_minimum_required(VERSION 3.18)
project(irvic VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)

option(IRVIC_BUILD_TESTS "Build the test suite" ON)
set(IRVIC_FIXTURES_DIR "${PROJECT_SOURCE_DIR}/../shared/fixtures/minigrid"
    CACHE PATH "MiniGrid conformance fixtures (shared/fixtures/minigrid)")
option(IRVIC_REQUIRE_FIXTURES "Fail configuration when the fixtures are missing (CI)" OFF)

find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Protobuf REQUIRED)
find_package(ZLIB REQUIRED)
find_package(cppzmq REQUIRED)
find_package(spdlog REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(BLAS REQUIRED)
find_package(Torch REQUIRED)
find_package(PkgConfig REQUIRED)
# The live view's HTTP server (learner/live/).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# irvic-dashboard reads the metrics.jsonl.xz of the runs archived in results/.
find_package(LibLZMA REQUIRED)
# Data-parallel learners use c10d's ProcessGroupGloo, which Debian's libtorch
# has built in; its headers need Gloo's (libgloo-dev, from deploy/setup.sh).
find_path(GLOO_INCLUDE_DIR gloo/algorithm.h)
find_library(GLOO_LIBRARY gloo)
if(NOT GLOO_INCLUDE_DIR OR NOT GLOO_LIBRARY)
  message(FATAL_ERROR "Gloo's headers or library are missing: apt-get install libgloo-dev (deploy/setup.sh does)")
endif()

add_subdirectory(proto)
add_subdirectory(common)
add_subdirectory(actor)
add_subdirectory(learner)
add_subdirectory(tools)

if(IRVIC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
