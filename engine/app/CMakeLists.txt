# The command line: `vvrt render | trace | bench`. Commands live in a library so tests can run
# them in-process; main.cpp only wires them together.
file(GLOB VVRT_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp")
add_library(vvrt_cli STATIC ${VVRT_CLI_SOURCES})
target_include_directories(vvrt_cli PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(vvrt_cli PUBLIC vvrt::raycast vvrt::engine PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json vvrt_stb)
target_compile_definitions(vvrt_cli PRIVATE VVRT_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
vvrt_target_warnings(vvrt_cli)
# The headset mode and the panels join the desktop window through commands/desktop_xr.cpp and
# commands/desktop_ui.cpp.
foreach(module vvrt_xr vvrt_ui)
  if(TARGET ${module})
    target_link_libraries(vvrt_cli PUBLIC ${module})
  endif()
endforeach()

add_executable(vvrt main.cpp)
target_link_libraries(vvrt PRIVATE vvrt_cli)
vvrt_target_warnings(vvrt)
set_target_properties(vvrt PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
