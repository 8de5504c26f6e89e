# engine: GL (contexts, shaders, render targets, the renderer, the teaching scene, the desktop
# loop) on top of raycast. The app (engine/app: the command line and the thin main) is added
# by the top level after xr/ and ui/, which it links.
# Dependencies point one way: vvrt_engine links raycast; raycast never links GL.

# The generated GL loader (committed; see third_party/glad/README.md).
add_subdirectory("${PROJECT_SOURCE_DIR}/third_party/glad" "${PROJECT_BINARY_DIR}/third_party/glad")

# One folder per concept (gl/ now; scene/, views/ later): every engine/<dir>/*.cpp but app's.
file(GLOB VVRT_ENGINE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp")
list(FILTER VVRT_ENGINE_SOURCES EXCLUDE REGEX "/app/[^/]+\\.cpp$")
# The shared raycasting math and the engine's own shaders, carried inside the binary.
include(VvrtEmbed)
set(VVRT_RAYCAST_SHADERS "${PROJECT_SOURCE_DIR}/raycast/shaders")
vvrt_embed_text("${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp"
  "raycastPrelude=${VVRT_RAYCAST_SHADERS}/raycast_prelude.glsl"
  "raycastCore=${VVRT_RAYCAST_SHADERS}/raycast_core.glsl"
  "volumePassFragment=${CMAKE_CURRENT_SOURCE_DIR}/shaders/volume_pass.frag"
  "fullscreenVertex=${CMAKE_CURRENT_SOURCE_DIR}/shaders/fullscreen.vert")
list(APPEND VVRT_ENGINE_SOURCES "${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp")
add_library(vvrt_engine STATIC ${VVRT_ENGINE_SOURCES})
add_library(vvrt::engine ALIAS vvrt_engine)
target_include_directories(vvrt_engine PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(vvrt_engine
  PUBLIC vvrt::raycast vvrt_glad
  PRIVATE vvrt_osmesa glfw)
vvrt_target_warnings(vvrt_engine)

