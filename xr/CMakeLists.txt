# xr: the headset mode through OpenXR (Debian's loader). Every xr* call of the project lives
# here; the GL it needs comes from engine/ (engine/gl: external targets, blits, GLX handles).
add_library(vvrt_xr ${VVRT_LIBRARY_TYPE}
  xr_check.cpp
  xr_math.cpp
  room_placement.cpp
  clip_tools.cpp
  interaction.cpp
  controller_models.cpp
  room_meshes.cpp
  xr_input.cpp
  headset.cpp
  xr_extension.cpp)
add_library(vvrt::xr ALIAS vvrt_xr)
vvrt_module_include_root(vvrt_xr xr "${CMAKE_CURRENT_SOURCE_DIR}")
# The loader only: no GLX link (the GLX handles come from engine/gl/glfw_context, which finds
# GLX in the library GLFW loaded). X11/GLX headers are needed for the platform binding's types.
target_link_libraries(vvrt_xr PUBLIC vvrt::engine OpenXR::headers OpenXR::openxr_loader PRIVATE glfw)
vvrt_target_warnings(vvrt_xr)
# The room's glTF props (room_meshes.h) when no folder is given: the source tree's.
target_compile_definitions(vvrt_xr PRIVATE VVRT_MESH_DIR="${PROJECT_SOURCE_DIR}/assets/meshes")
# OpenXR structs are initialised as `XrFoo foo{XR_TYPE_FOO};` (the spec's and hello_xr's idiom:
# the type tag set, every other member zero), which -Wextra reports member by member.
target_compile_options(vvrt_xr PRIVATE -Wno-missing-field-initializers)
