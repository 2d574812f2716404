cmake_minimum_required(VERSION 3.25)
project(asvnav VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ASVNAV_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ASVNAV_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ASVNAV_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(ASVNAV_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
# The sanitizer build (make test-asan) checks the library through its unit tests: the program
# and its CLI tests are left out (the release suite runs them), for CI time.
option(ASVNAV_SANITIZER_SUITE "No program or CLI tests (sanitizer preset)" OFF)
# The Python module `asvnav` (pybind11, bindings/, docs/library.md "Python"). Off in the asan and
# fuzz presets: the release suite tests it. Its static module libraries are then compiled as
# position-independent code, to link into the extension.
option(ASVNAV_BUILD_PYTHON "Build the Python module asvnav (pybind11)" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# The ROS 1 node (ros/, docs/ros.md): Debian's roscpp, found by pkg-config. Built by default when
# found; off in the asan and fuzz presets (the release suite tests it).
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(ROS IMPORTED_TARGET roscpp tf2_ros)
endif()
option(ASVNAV_BUILD_ROS "Build the ROS 1 node asvnav_ros (needs Debian's roscpp)" ${ROS_FOUND})
if(ASVNAV_BUILD_ROS AND NOT ROS_FOUND)
  message(FATAL_ERROR "ASVNAV_BUILD_ROS is on but roscpp and tf2_ros were not found by "
                      "pkg-config (scripts/install-deps installs them)")
endif()
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost REQUIRED)  # header-only Boost.Math: chi-square, normal quantiles

include(GNUInstallDirs)

set(ASVNAV_WARNINGS -Wall -Wextra -Wpedantic -Werror)
# AddressSanitizer and UBSan. Five of UBSan's checks are left out: ASan reports a null
# dereference and an access outside an object itself (null, object-size), and alignment, vptr
# and pointer-overflow instrument every pointer use of Eigen's expression templates, the bulk
# of the build's compile time (docs/performance.md, "CI time").
if(ASVNAV_SANITIZE)
  set(ASVNAV_SANITIZER_FLAGS -fsanitize=address,undefined
    -fno-sanitize=null,object-size,alignment,vptr,pointer-overflow)
  add_compile_options(${ASVNAV_SANITIZER_FLAGS} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(${ASVNAV_SANITIZER_FLAGS})
endif()

add_subdirectory(src)
add_subdirectory(apps)
if(ASVNAV_BUILD_PYTHON)
  add_subdirectory(bindings)
endif()
if(ASVNAV_BUILD_ROS)
  add_subdirectory(ros)
endif()
if(ASVNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ASVNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ASVNAV_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
# cmake --install, find_package(asvnav), pkg-config and the Debian package (docs/library.md).
include(cmake/packaging.cmake)
