# ui: the teaching interface. Two libraries, dependencies pointing one way:
#   vvrt_ui_model  the GL-free, ImGui-free models (ray calculation, TF editor, tutorial),
#                  tested on the CPU alone;
#   vvrt_ui        the Dear ImGui panels that draw and edit them, on the desktop and in VR.

# ---- vvrt_ui_model: the GL-free, ImGui-free models behind the panels ---------------------------
# Ray calculation table, transfer-function editor, tutorial and scenarios (ui/model/). Links only
# raycast and nlohmann_json, so it builds and tests without GL, ImGui or a display. Include as
# "vvrt/ui/model/ray_calculation.h" (the ui module's include root, shared with vvrt_ui).
file(GLOB VVRT_UI_MODEL_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp")
add_library(vvrt_ui_model ${VVRT_LIBRARY_TYPE} ${VVRT_UI_MODEL_SOURCES})
add_library(vvrt::ui_model ALIAS vvrt_ui_model)
vvrt_module_include_root(vvrt_ui_model ui "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(vvrt_ui_model PUBLIC vvrt::raycast nlohmann_json::nlohmann_json)
vvrt_target_warnings(vvrt_ui_model)
# ---- end vvrt_ui_model ----------------------------------------------------------------------------

# ---- vvrt_ui: the Dear ImGui panels (desktop window, headless tests, the headset's quad) ----------
# Debian's libimgui.a carries an OpenGL3 backend built with its own GL loader, which finds no GL
# under OSMesa; the backends are compiled here instead, the OpenGL3 one with
# IMGUI_IMPL_OPENGL_LOADER_CUSTOM and the project's glad as its GL header (our objects come first
# on the link line, so the archive's copies are never pulled in).
find_file(VVRT_IMGUI_OPENGL3_BACKEND imgui_impl_opengl3.cpp
  PATHS /usr/share/doc/libimgui-dev/examples/backends /usr/share/imgui/backends /usr/include/imgui/backends
  NO_DEFAULT_PATH)
find_file(VVRT_IMGUI_GLFW_BACKEND imgui_impl_glfw.cpp
  PATHS /usr/share/doc/libimgui-dev/examples/backends /usr/share/imgui/backends /usr/include/imgui/backends
  NO_DEFAULT_PATH)
find_library(VVRT_IMGUI_LIBRARY imgui)
find_library(VVRT_STB_LIBRARY stb)  # libimgui.a's font packing and rasterising (imgui.pc: Requires stb)
if(NOT VVRT_IMGUI_OPENGL3_BACKEND OR NOT VVRT_IMGUI_GLFW_BACKEND OR NOT VVRT_IMGUI_LIBRARY OR NOT VVRT_STB_LIBRARY)
  message(FATAL_ERROR "VVRT's UI needs Dear ImGui with its backend sources (imgui_impl_opengl3.cpp, "
                      "imgui_impl_glfw.cpp).\nInstall it with:  sudo apt-get install libimgui-dev")
endif()
add_library(vvrt_imgui_backends ${VVRT_LIBRARY_TYPE} "${VVRT_IMGUI_OPENGL3_BACKEND}" "${VVRT_IMGUI_GLFW_BACKEND}")
target_include_directories(vvrt_imgui_backends SYSTEM PUBLIC "${IMGUI_INCLUDE_DIR}" "${IMGUI_INCLUDE_DIR}/backends")
target_compile_definitions(vvrt_imgui_backends PUBLIC IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
set_source_files_properties("${VVRT_IMGUI_OPENGL3_BACKEND}" PROPERTIES COMPILE_OPTIONS "-include;glad/gl.h")
set_source_files_properties("${VVRT_IMGUI_GLFW_BACKEND}" PROPERTIES COMPILE_DEFINITIONS "GLFW_INCLUDE_NONE")
if(VVRT_SHARED_LIBS)
  # ImGui's context (GImGui) and functions must exist once in the process: here, ImGui's own
  # objects taken out of libimgui.a and linked into this one library. Linked as an archive into
  # each shared library that calls ImGui, each would hold its own. Not the archive whole: it also
  # holds Debian's builds of the GLFW and OpenGL 3 backends (ours above, on glad) and backends for
  # Allegro, SDL, GLUT and Vulkan, which this program does not link.
  set(vvrt_imgui_objects imgui.o imgui_demo.o imgui_draw.o imgui_tables.o imgui_widgets.o imgui_stdlib.o)
  set(vvrt_imgui_object_dir "${CMAKE_CURRENT_BINARY_DIR}/imgui_objects")
  file(MAKE_DIRECTORY "${vvrt_imgui_object_dir}")
  execute_process(COMMAND "${CMAKE_AR}" x "${VVRT_IMGUI_LIBRARY}" ${vvrt_imgui_objects}
                  WORKING_DIRECTORY "${vvrt_imgui_object_dir}" RESULT_VARIABLE vvrt_imgui_ar)
  if(NOT vvrt_imgui_ar EQUAL 0)
    message(FATAL_ERROR "Could not take ImGui's objects (${vvrt_imgui_objects}) out of ${VVRT_IMGUI_LIBRARY}")
  endif()
  list(TRANSFORM vvrt_imgui_objects PREPEND "${vvrt_imgui_object_dir}/")
  target_sources(vvrt_imgui_backends PRIVATE ${vvrt_imgui_objects})
  target_link_libraries(vvrt_imgui_backends PUBLIC vvrt_glad glfw "${VVRT_STB_LIBRARY}")
else()
  target_link_libraries(vvrt_imgui_backends PUBLIC vvrt_glad glfw "${VVRT_IMGUI_LIBRARY}" "${VVRT_STB_LIBRARY}")
endif()

file(GLOB VVRT_UI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/panels/*.cpp")
add_library(vvrt_ui ${VVRT_LIBRARY_TYPE} ${VVRT_UI_SOURCES})
add_library(vvrt::ui ALIAS vvrt_ui)
target_link_libraries(vvrt_ui PUBLIC vvrt_ui_model vvrt::engine vvrt_imgui_backends glfw)
vvrt_target_warnings(vvrt_ui)
# ---- end vvrt_ui ----------------------------------------------------------------------------------
