# One GoogleTest executable per test source; its ctest labels come from a line
#   // ctest-labels: unit golden slow
# near the top of the file, so adding a test file needs no edit here. A test that only prints
# figures (frame times, a benchmark that needs the file's fixtures) is named on a line
#   // ctest-slow: Suite.Name Suite.Other
# and gets the label slow instead of unit, so `-L unit` stays fast.
include(GoogleTest)

# Hang guards in tests (tests/support/time_limit.h) are written for the release build; a Debug
# build under ASan and UBSan runs the same code several times slower.
if(VVRT_SANITIZE)
  set(VVRT_TEST_TIME_SCALE 10)
else()
  set(VVRT_TEST_TIME_SCALE 1)
endif()

# The test programs' own code (the test files, their precompiled header, the OpenXR test runtime)
# at -O1 in the optimised builds, not the release build's -O3: a test file then compiles in about
# a third less CPU time (GCC's -O3 passes over gtest's expanded test bodies; 6 files interleaved:
# 58.1 -> 37.8 s), ~2.7 minutes of CPU a cold release build, while the code under test (the
# libraries, vvrt) stays at -O3 and the warnings stay as they are. The PCH must be built at the
# same level as its users (GCC 12 crashes compiling at -O3 with an -O1 PCH). No result changes with the level (no -ffast-math, no FMA
# in the baseline ISA, -ffp-contract=off in ISO C++). tests/bench keeps -O3: it measures speed.
set(VVRT_TEST_OPTIMIZE "$<$<NOT:$<CONFIG:Debug>>:-O1>")

set(VVRT_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "The shared data folder (Bucky, MNI); tests that need it skip without it")

function(vvrt_add_test_file src)
  get_filename_component(name "${src}" NAME_WE)
  get_filename_component(dir "${src}" DIRECTORY)
  get_filename_component(module "${dir}" NAME)
  set(target "${module}_${name}")
  file(STRINGS "${src}" label_line REGEX "^// ctest-labels:" LIMIT_COUNT 1)
  string(REGEX REPLACE "^// ctest-labels:[ ]*" "" labels "${label_line}")
  string(REPLACE " " ";" labels "${labels}")
  if(NOT labels)
    set(labels unit)
  endif()
  file(STRINGS "${src}" slow_line REGEX "^// ctest-slow:" LIMIT_COUNT 1)
  string(REGEX REPLACE "^// ctest-slow:[ ]*" "" slow_tests "${slow_line}")
  string(REPLACE " " ";" slow_tests "${slow_tests}")
  # The sanitizer run leaves out the golden and slow labels (its test preset's filter, timed in
  # scripts/test_sanitized), so that build does not compile those programs either.
  if(VVRT_SANITIZE AND ("golden" IN_LIST labels OR "slow" IN_LIST labels))
    return()
  endif()
  add_executable(${target} "${src}")
  vvrt_target_warnings(${target})
  target_compile_options(${target} PRIVATE ${VVRT_TEST_OPTIMIZE})
  target_precompile_headers(${target} REUSE_FROM vvrt_test_pch)
  # Each executable links the module it tests (its folder) and the test support, nothing above.
  set(module_target "vvrt::${module}")
  if(module STREQUAL "glsl")
    set(module_target vvrt::engine)  # the shared core compiled as GLSL, through the engine's GL
  elseif(module STREQUAL "ui" AND name MATCHES "^test_ui_models_")
    set(module_target vvrt::ui_model)
  endif()
  target_link_libraries(${target} PRIVATE ${module_target} vvrt_test_support GTest::gtest GTest::gtest_main
                        nlohmann_json::nlohmann_json vvrt_stb)
  target_compile_definitions(${target} PRIVATE
    VVRT_SHARED_DATA="${VVRT_SHARED_DATA_DIR}"
    VVRT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    VVRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VVRT_BINARY_DIR="${PROJECT_BINARY_DIR}"
    GLSLANG_VALIDATOR="${GLSLANG_VALIDATOR}"
    VVRT_TEST_TIME_SCALE=${VVRT_TEST_TIME_SCALE})
  # VVRT_LAYOUT=none: a window run keeps no panel layout in the user's config folder, so no test
  # starts from what another left there (the layout tests name their file with --layout).
  gtest_discover_tests(${target} PROPERTIES ENVIRONMENT "VVRT_LAYOUT=none" LABELS "${labels}" DISCOVERY_TIMEOUT 60)
  # gtest_discover_tests flattens a list in PROPERTIES ("LABELS unit gl": gl becomes a property
  # name), so all labels are set again by a file ctest reads after the discovered tests, and the
  # printing-only tests' labels after them.
  list(LENGTH labels label_count)
  if(label_count GREATER 1 OR slow_tests)
    set(slow_labels ${labels})
    list(REMOVE_ITEM slow_labels unit slow)
    list(APPEND slow_labels slow)
    set(label_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake")
    file(WRITE "${label_file}"
      "if(${target}_TESTS)\n"
      "  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${labels}\")\n"
      "  foreach(slow_test ${slow_tests})\n"
      "    list(FIND ${target}_TESTS \${slow_test} index)\n"  # ctest sets no policies: no IN_LIST
      "    if(index GREATER -1)\n"
      "      set_tests_properties(\${slow_test} PROPERTIES LABELS \"${slow_labels}\")\n"
      "    else()\n"
      "      message(WARNING \"${src}: ctest-slow names \${slow_test}, which is no test of ${target}\")\n"
      "    endif()\n"
      "  endforeach()\n"
      "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${label_file}")
  endif()
endfunction()

# Test support (tests/support, the fixtures and Xvfb helpers beside the tests), included as
# "vvrt/tests/...".
add_library(vvrt_test_support INTERFACE)
vvrt_module_include_root(vvrt_test_support tests "${CMAKE_CURRENT_SOURCE_DIR}")

# One precompiled header for every test program: GoogleTest, nlohmann::json and the standard
# headers the tests share took ~5 s of the ~12 s a test file costs the sanitizer build (~40% of
# the release build's), in two builds of ~75 test programs each: about 10 minutes of CI's CPU.
# Only headers no project macro changes (no glm: its GLM_FORCE_* come per module), so one PCH
# fits every test; GCC falls back to the plain headers where it would not (-Winvalid-pch says so).
add_library(vvrt_test_pch OBJECT pch/pch_owner.cpp)
target_link_libraries(vvrt_test_pch PRIVATE GTest::gtest nlohmann_json::nlohmann_json)
vvrt_target_warnings(vvrt_test_pch)
target_compile_options(vvrt_test_pch PRIVATE ${VVRT_TEST_OPTIMIZE})
target_precompile_headers(vvrt_test_pch PRIVATE
  <gtest/gtest.h> <nlohmann/json.hpp>
  <algorithm> <array> <cmath> <cstdint> <cstdio> <cstdlib> <cstring> <filesystem> <fstream>
  <functional> <map> <memory> <optional> <sstream> <string> <string_view> <thread> <vector>)

add_subdirectory(xr_runtime)
file(GLOB VVRT_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp")
foreach(src ${VVRT_TEST_SOURCES})
  vvrt_add_test_file("${src}")
endforeach()
# The loader tests that write DICOM series and TIFF stacks with GDCM's and libtiff's own writers
# (tests/support/dicom_writer.h).
foreach(target raycast_test_volume_io_dicom raycast_test_volume_io_tiff app_test_hostile_input ui_test_ui_panels
               ui_test_ui_models_volume_facts)
  if(TARGET ${target})
    target_link_libraries(${target} PRIVATE vvrt_gdcm TIFF::TIFF)
  endif()
endforeach()
# Tests that call a library of their own: zlib and bzip2 (compressed fixtures) and GLFW (the window's X11 and GLX
# handles). With static libraries it came with the module's private dependencies; with the
# sanitizer build's shared ones (VVRT_SHARED_LIBS) a program links what it calls.
foreach(target raycast_test_volume_io raycast_test_volume_io_formats raycast_test_volume_io_fuzz
               raycast_test_volume_io_memory)
  target_link_libraries(${target} PRIVATE ZLIB::ZLIB)
endforeach()
target_link_libraries(raycast_test_volume_io_formats PRIVATE BZip2::BZip2)
foreach(target engine_test_glfw_window xr_test_xr_runtime)
  target_link_libraries(${target} PRIVATE glfw)
endforeach()
# It runs the vvrt program itself (under qemu-x86_64, as a CPU without AVX2).
add_dependencies(app_test_vvrt_without_avx2 vvrt)
# The exhibit's crash-restart test runs the unit's ExecStart, the vvrt program.
add_dependencies(app_test_exhibit vvrt)

# The .deb (scripts/package.sh): built, its file list checked, unpacked into a temporary root
# and run from there (label package; not in -L unit). Not in the sanitizer build: a package is
# made from a release build.
if(NOT VVRT_SANITIZE)
  add_test(NAME package.deb COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/package/test_package.sh" "${PROJECT_SOURCE_DIR}"
                                    "${PROJECT_BINARY_DIR}")
  # Serial: it runs the build tool on this build folder (a no-op when everything is built).
  set_tests_properties(package.deb PROPERTIES LABELS package TIMEOUT 600 RUN_SERIAL TRUE)
endif()

add_subdirectory(fuzz)  # libFuzzer targets, only with -DVVRT_FUZZ=ON and clang

if(VVRT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
