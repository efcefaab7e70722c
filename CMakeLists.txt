cmake_minimum_required(VERSION 3.25)
project(suspension_hil VERSION 0.1.0 LANGUAGES CXX)

# One build for the whole rig: the plain-C++ libraries in common/, the DDS
# transport, the services, the user's tools and the tests.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(HIL_WERROR "Treat warnings as errors in project code" ON)
# -Wnull-dereference is left out: GCC 12 reports false positives inside libstdc++ at -O2.
set(HIL_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
                 -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
                 -Wdouble-promotion -Wformat=2)
if(HIL_WERROR)
  list(APPEND HIL_WARNINGS -Werror)
endif()

# Sanitizer build (development and the once-per-release check of issue 20):
# -DHIL_SANITIZE=address,undefined builds everything, generated code included,
# with those sanitizers; UBSan findings abort so that a test fails on them.
set(HIL_SANITIZE "" CACHE STRING "comma list of -fsanitize= values (empty: none)")
if(HIL_SANITIZE)
  add_compile_options(-fsanitize=${HIL_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${HIL_SANITIZE})
  # GCC 12's flow-based warnings misfire on sanitizer-instrumented code (inside
  # libstdc++'s regex, and on the tests' own operator new/delete pairs): kept
  # as warnings there, errors in every other build.
  list(APPEND HIL_WARNINGS -Wno-error=maybe-uninitialized -Wno-error=mismatched-new-delete)
endif()

# Every project target calls this; generated code (fastddsgen) does not, so its
# warnings are not ours to fix.
function(hil_target_defaults target)
  target_compile_options(${target} PRIVATE ${HIL_WARNINGS})
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# Where `hil` looks for its subcommand executables (hil-sim, hil-launch, ...)
# and services: all binaries land in one directory.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

enable_testing()
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HilTest)
include(HilChildren)

# Source directories in dependency order. Each owns its CMakeLists.txt.
set(HIL_SUBDIRS
  common/core common/daq common/road common/model common/ingest common/metrics common/control common/fuzzy
  common/config common/run common/sim common/app idl common/transport common/rig common/monitor common/recording
  services tools tests bench)
# Directories to leave out of this build tree (development only: e.g. while a
# sibling library is mid-edit), as a ;-list: -DHIL_EXCLUDE="common/metrics".
set(HIL_EXCLUDE "" CACHE STRING "source directories to skip")

# The distributed rig (services, hil launch, recording, monitoring) is part of
# the default build. -DHIL_WITH_RIG=OFF leaves it out (the plain-C++ core,
# hil sim and its tools only: a machine without Fast DDS's runtime needs).
option(HIL_WITH_RIG "build the distributed DDS rig, hil launch, recording and monitoring" ON)
set(HIL_RIG_DIRS
  common/rig common/monitor common/recording
  services/plant services/ingest services/force_controller services/valve_controller services/tuner
  services/bridge services/daq
  tools/launch tools/record tools/replay tools/bag tools/monitor tools/bench tools/web tools/js tools/fuzz
  tests/integration tests/launch tests/recording tests/monitor tests/fuzz
  bench/dds bench/monitor bench/recording)
if(NOT HIL_WITH_RIG)
  list(APPEND HIL_EXCLUDE ${HIL_RIG_DIRS})
endif()
foreach(dir IN LISTS HIL_SUBDIRS)
  if(dir IN_LIST HIL_EXCLUDE)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
