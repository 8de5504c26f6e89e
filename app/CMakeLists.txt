# app: the composition root. The `vvrt` command line (render, trace, bench, the window) and the
# plugin wiring that joins xr/ and ui/ to the desktop window; main.cpp only hands over to it.
# The commands live in a library so the app's tests can run them in-process.
file(GLOB VVRT_APP_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp")
add_library(vvrt_app ${VVRT_LIBRARY_TYPE} ${VVRT_APP_SOURCES})
add_library(vvrt::app ALIAS vvrt_app)
vvrt_module_include_root(vvrt_app app "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(vvrt_app
  PUBLIC vvrt::raycast vvrt::engine vvrt::xr vvrt::ui
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json vvrt_stb)
target_compile_definitions(vvrt_app PRIVATE VVRT_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets" VVRT_VERSION="${PROJECT_VERSION}")
vvrt_target_warnings(vvrt_app)
# A precompiled header for the commands: CLI11 and nlohmann::json, header-only and included by
# nearly every command, were about a third of each command's compile time, in both CI builds.
# No glm or project header here, so a change in them never rebuilds the PCH.
target_precompile_headers(vvrt_app PRIVATE
  <CLI/CLI.hpp> <nlohmann/json.hpp>
  <algorithm> <cmath> <cstdint> <cstdio> <cstdlib> <filesystem> <functional> <iostream> <memory>
  <optional> <sstream> <string> <vector>)

add_executable(vvrt main.cpp)
target_link_libraries(vvrt PRIVATE vvrt_app)
vvrt_target_warnings(vvrt)
set_target_properties(vvrt PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
