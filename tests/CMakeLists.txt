# One GoogleTest executable per test source; its ctest labels come from a line
#   // ctest-labels: unit golden slow
# near the top of the file, so adding a test file needs no edit here.
include(GoogleTest)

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
  add_executable(${target} "${src}")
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
    GLSLANG_VALIDATOR="${GLSLANG_VALIDATOR}")
  gtest_discover_tests(${target} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
  # gtest_discover_tests flattens a list in PROPERTIES ("LABELS unit gl": gl becomes a property
  # name), so all labels are set again by a file ctest reads after the discovered tests.
  list(LENGTH labels label_count)
  if(label_count GREATER 1)
    set(label_file "${CMAKE_CURRENT_BINARY_DIR}/${target}_labels.cmake")
    file(WRITE "${label_file}"
      "if(${target}_TESTS)\n"
      "  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${labels}\")\n"
      "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${label_file}")
  endif()
endfunction()

# Test support (tests/support, the fixtures and Xvfb helpers beside the tests), included as
# "vvrt/tests/...".
add_library(vvrt_test_support INTERFACE)
vvrt_module_include_root(vvrt_test_support tests "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(xr_runtime)
file(GLOB VVRT_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp")
foreach(src ${VVRT_TEST_SOURCES})
  vvrt_add_test_file("${src}")
endforeach()
# It runs the vvrt program itself (under qemu-x86_64, as a CPU without AVX2).
add_dependencies(app_test_vvrt_without_avx2 vvrt)

add_subdirectory(fuzz)  # libFuzzer targets, only with -DVVRT_FUZZ=ON and clang

if(VVRT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
