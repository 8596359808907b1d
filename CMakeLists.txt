cmake_minimum_required(VERSION 3.20)
project(forcelink VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FORCELINK_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)
option(FORCELINK_BENCH "Build the benchmarks (the sanitizer trees leave them out: no test of theirs runs there)" ON)
set(FORCELINK_SANITIZE "" CACHE STRING "Sanitizers: empty, 'address' (ASan + UBSan) or 'thread' (TSan)")
# Unity build: each target's sources compiled in batches, one translation unit per batch. Each unit parses
# and instantiates the same Boost, Eigen, gtest and yaml-cpp headers; a batch does it once (seven test files:
# 7 s of CPU against 28 s apart; docs/TESTING.md). The fuzz tree, and -DFORCELINK_UNITY=OFF, compile each
# file alone.
option(FORCELINK_UNITY "Compile each target's sources in batches (unity build)" ON)
if(FORCELINK_UNITY AND NOT FORCELINK_FUZZ)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
  # GCC warns of a type from a file's anonymous namespace in a class "defined in a header": in a batch,
  # every file but the first is such a header, though each is still compiled exactly once.
  add_compile_options(-Wno-subobject-linkage)
endif()

# Warnings are errors on the project's own code only (never on third-party headers, included as SYSTEM).
add_library(forcelink_warnings INTERFACE)
target_compile_options(forcelink_warnings INTERFACE -Wall -Wextra -Werror -Wno-missing-field-initializers)
if(FORCELINK_SANITIZE)
  # GCC 12's flow analysis under the sanitizers' instrumentation reports impossible sizes in std::vector
  # (bogus -Wstringop-overflow / -Warray-bounds); the plain build keeps these warnings as errors.
  target_compile_options(forcelink_warnings INTERFACE -Wno-stringop-overflow -Wno-array-bounds -Wno-maybe-uninitialized)
endif()
if(FORCELINK_SANITIZE OR FORCELINK_FUZZ)
  # -O1 with line tables only: half the compile time of RelWithDebInfo's -O2 -g under the sanitizers
  # (tests/slave/server_test.cpp: 22 s against 46 s of CPU) for reports that still name file and line.
  # The fuzz targets too: they are built under ASan + UBSan, and a smoke run's speed is not their point.
  add_compile_options(-O1 -g1)
endif()
if(FORCELINK_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
elseif(FORCELINK_SANITIZE STREQUAL "thread")
  # Boost.Asio uses std::atomic_thread_fence, which TSan does not model; GCC says so in a warning (-Wtsan).
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -Wno-tsan)
  add_link_options(-fsanitize=thread)
elseif(FORCELINK_SANITIZE)
  message(FATAL_ERROR "FORCELINK_SANITIZE must be empty, 'address' or 'thread', not '${FORCELINK_SANITIZE}'")
endif()

configure_file(common/version_info.hpp.in ${PROJECT_BINARY_DIR}/generated/common/version_info.hpp @ONLY)
configure_file(common/app/source_dir.cpp.in ${PROJECT_BINARY_DIR}/generated/common/app/source_dir.cpp @ONLY)

add_subdirectory(protocol)
if(FORCELINK_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL 3 REQUIRED)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)  # the Falcon's driver
pkg_check_modules(COMEDI REQUIRED IMPORTED_TARGET comedilib)  # the ±10 V boards
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)  # sd_notify: the daemons' readiness to their units

add_subdirectory(common)
add_subdirectory(daq)
add_subdirectory(slave)
add_subdirectory(master)
add_subdirectory(analysis)
add_subdirectory(view)
add_subdirectory(link)
include(packaging/install.cmake)  # cmake --install and the Debian package (docs/INSTALL.md)
if(FORCELINK_BENCH)
  add_subdirectory(bench)
endif()

enable_testing()
add_subdirectory(tests)
