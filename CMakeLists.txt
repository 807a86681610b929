cmake_minimum_required(VERSION 3.25)
project(ExoBalance VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: training and the realtime loop need optimised code.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wpedantic)
# The networks' matrix products (Eigen, float) dominate a TRPO update; without -march the
# compiler may use SSE2 only. Turn off for a binary that must run on other CPUs.
option(EXO_NATIVE_ARCH "Optimise for this machine's CPU (-march=native)" ON)
# GCC 12 then reports false "may be used uninitialized" warnings inside Eigen's AVX-512 packet
# transposes (PacketMath.h ptranspose, inlined into every TU with a matrix product; the packet
# block is fully written before it is read): that one warning is off in native builds.
# AVX2 alone was measured 1.5x slower on the TRPO update (bench/learn/trpo_update_bench.cpp).
if(EXO_NATIVE_ARCH)
  add_compile_options(-march=native -Wno-maybe-uninitialized)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(mujoco 2.2 REQUIRED)
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Charts SerialBus Test PrintSupport)
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(benchmark QUIET)

# Each target declares its include directories (exo_add_library, exo_add_test): the source
# root, as includes name their folder (#include "core/sim/zmp.h"). Which folders a target may
# include is the dependency rule, checked by the CTest test layering_check (cmake/ExoLayering.cmake).
# The programs find resources/ and models/ at run time through core/install/data_dirs.h.
include(GNUInstallDirs)
include(cmake/ExoTest.cmake)
include(cmake/ExoLayering.cmake)
enable_testing()

# one target per folder (a few folders hold two); the order follows the dependency rule
# (CONTRIBUTING.md, docs/architecture.md). ui/ adds ui/records and ui/report itself.
set(EXO_FOLDERS
  core/install core/geometry core/render core/gait core/metrics core/nn core/control core/sim
  core/learn core/session core/hw database ui app)
foreach(folder IN LISTS EXO_FOLDERS)
  add_subdirectory(${folder})
endforeach()

# tests mirror EXO_FOLDERS
add_subdirectory(tests)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()

include(cmake/ExoInstall.cmake)
# last: every target exists
exo_add_layering_check()
