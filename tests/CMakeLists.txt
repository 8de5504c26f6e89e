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
  target_link_libraries(${target} PRIVATE vvrt_cli vvrt::raycast GTest::gtest GTest::gtest_main
                        nlohmann_json::nlohmann_json vvrt_stb)
  # raycast's tests stay GL-free (dependencies point one way; and libOSMesa loads LLVM at start).
  if(TARGET vvrt_engine AND NOT module STREQUAL "raycast")
    target_link_libraries(${target} PRIVATE vvrt_engine)
  endif()
  # ui's tests link the UI libraries this build has (the models always, the ImGui panels when built).
  if(module STREQUAL "ui")
    foreach(ui_lib vvrt_ui_model vvrt_ui)
      if(TARGET ${ui_lib})
        target_link_libraries(${target} PRIVATE ${ui_lib})
      endif()
    endforeach()
  endif()
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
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

add_subdirectory(xr_runtime)
file(GLOB VVRT_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp")
foreach(src ${VVRT_TEST_SOURCES})
  vvrt_add_test_file("${src}")
endforeach()

add_subdirectory(fuzz)  # libFuzzer targets, only with -DVVRT_FUZZ=ON and clang

if(VVRT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
