# The OpenXR test runtime (README.md here): a shared library that Debian's loader loads through
# XR_RUNTIME_JSON=<build>/tests/xr_runtime/vvrt_test_runtime.json, and that manifest.
#
# For tests: VVRT_XR_TEST_RUNTIME_JSON (the manifest's path) is a cache variable, a variable in the
# tests/ scope, and a compile definition on every target under tests/ created after this file;
# those targets also depend on the runtime, so building any test builds it first.

find_package(OpenGL REQUIRED COMPONENTS OpenGL GLX)
find_package(X11 REQUIRED)

add_library(vvrt_xr_test_runtime SHARED
  runtime.cpp
  session.cpp
  swapchain_gl.cpp
  input.cpp
  script.cpp
  frame_dump.cpp)
target_link_libraries(vvrt_xr_test_runtime PRIVATE
  OpenXR::headers OpenGL::GLX OpenGL::OpenGL X11::X11 nlohmann_json::nlohmann_json vvrt_stb vvrt_test_support)
vvrt_target_warnings(vvrt_xr_test_runtime)
target_compile_options(vvrt_xr_test_runtime PRIVATE ${VVRT_TEST_OPTIMIZE})  # -O1: tests/CMakeLists.txt
# Only xrNegotiateLoaderRuntimeInterface is exported: every other entry point reaches the client
# through xrGetInstanceProcAddr, and none can collide with the loader's own xr* symbols.
set_target_properties(vvrt_xr_test_runtime PROPERTIES
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
target_link_options(vvrt_xr_test_runtime PRIVATE -Wl,--no-undefined)
# A runtime is loaded into other programs (hello_xr) that have no sanitizer runtime, so it is
# never built with one, even in the sanitizer build (it still runs inside our sanitized tests).
if(VVRT_SANITIZE)
  foreach(property COMPILE_OPTIONS LINK_OPTIONS)
    get_target_property(_options vvrt_xr_test_runtime ${property})
    if(_options)
      list(FILTER _options EXCLUDE REGEX "^-fsanitize|^-fno-omit-frame-pointer$")
      set_target_properties(vvrt_xr_test_runtime PROPERTIES ${property} "${_options}")
    endif()
  endforeach()
endif()

# The manifest names the library by absolute path; written at generate time per configuration.
set(VVRT_XR_TEST_RUNTIME_LIBRARY "$<TARGET_FILE:vvrt_xr_test_runtime>")
set(_manifest "${CMAKE_CURRENT_BINARY_DIR}/vvrt_test_runtime.json")
configure_file(vvrt_test_runtime.json.in "${CMAKE_CURRENT_BINARY_DIR}/vvrt_test_runtime.json.gen" @ONLY)
file(GENERATE OUTPUT "${_manifest}" INPUT "${CMAKE_CURRENT_BINARY_DIR}/vvrt_test_runtime.json.gen")

set(VVRT_XR_TEST_RUNTIME_JSON "${_manifest}" CACHE INTERNAL "Manifest of the VVRT OpenXR test runtime")
set(VVRT_XR_TEST_RUNTIME_JSON "${_manifest}" PARENT_SCOPE)
set_property(DIRECTORY "${PROJECT_SOURCE_DIR}/tests" APPEND PROPERTY
  COMPILE_DEFINITIONS "VVRT_XR_TEST_RUNTIME_JSON=\"${_manifest}\"")

# Test executables created later in tests/ depend on the runtime (the library is loaded at run
# time, never linked, so CMake would not know otherwise).
function(_vvrt_xr_runtime_add_dependencies)
  get_property(_targets DIRECTORY "${PROJECT_SOURCE_DIR}/tests" PROPERTY BUILDSYSTEM_TARGETS)
  foreach(_target IN LISTS _targets)
    get_target_property(_type ${_target} TYPE)
    if(_type STREQUAL "EXECUTABLE")
      add_dependencies(${_target} vvrt_xr_test_runtime)
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY "${PROJECT_SOURCE_DIR}/tests" CALL _vvrt_xr_runtime_add_dependencies)
