# VVRT — Virtual Volume Raycaster.
# Top level: options, dependencies, and the modules. Dependencies point one way:
#   raycast (no GL, no windowing, no XR) <- engine (GL, scene, views) <- xr, ui <- app (main).
cmake_minimum_required(VERSION 3.25)
project(vvrt VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VVRT_BUILD_TESTS "Build the tests" ON)
option(VVRT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(VVRT_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(VVRT_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# The project's own libraries are static (one self-contained `vvrt`, the .deb's) unless this is
# on. The sanitizer preset turns it on: there every test program linked its own copy of the
# libraries under ASan and UBSan, 130-230 MB a program and 7 GB for the build, more than CI's disk
# held; shared, each library is on disk once.
option(VVRT_SHARED_LIBS "Build the project's libraries as shared libraries" OFF)
if(VVRT_SHARED_LIBS)
  set(VVRT_LIBRARY_TYPE SHARED)  # position-independent by CMake's default (object libraries: their own)
else()
  set(VVRT_LIBRARY_TYPE STATIC)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # The tests' precompiled header (tests/CMakeLists.txt) is cacheable only with these
  # sloppinesses (ccache's manual, "Precompiled headers"); without them ccache compiles each test
  # file uncached.
  set(vvrt_ccache env "CCACHE_SLOPPINESS=pch_defines,time_macros" "${CCACHE_PROGRAM}")
  set(CMAKE_CXX_COMPILER_LAUNCHER ${vvrt_ccache})
  set(CMAKE_C_COMPILER_LAUNCHER ${vvrt_ccache})
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(VvrtDependencies)
include(VvrtWarnings)
include(VvrtModules)

if(VVRT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(raycast)
add_subdirectory(engine)
add_subdirectory(xr)
add_subdirectory(ui)
add_subdirectory(app)  # the composition root: the command line and main, on top of all of them
# Install rules and the .deb (scripts/package.sh). `install` and cpack take what is built rather
# than building the tests and benchmarks first.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
add_subdirectory(packaging)

if(VVRT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
