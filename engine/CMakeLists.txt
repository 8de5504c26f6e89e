# engine: GL (contexts, shaders, render targets, the renderer, the teaching scene, the desktop
# loop) on top of raycast. Dependencies point one way: vvrt_engine links raycast and nothing
# above it (xr/, ui/ and app/ link the engine).

# The generated GL loader (committed; see third_party/glad/README.md).
add_subdirectory("${PROJECT_SOURCE_DIR}/third_party/glad" "${PROJECT_BINARY_DIR}/third_party/glad")

# One folder per concept (gl, render, scene, session, input, desktop): every engine/<dir>/*.cpp.
file(GLOB VVRT_ENGINE_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp")
# The shared raycasting math and the engine's own shaders, carried inside the binary.
include(VvrtEmbed)
set(VVRT_RAYCAST_SHADERS "${PROJECT_SOURCE_DIR}/raycast/shaders")
vvrt_embed_text("${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp"
  "raycastPrelude=${VVRT_RAYCAST_SHADERS}/raycast_prelude.glsl"
  "raycastCore=${VVRT_RAYCAST_SHADERS}/raycast_core.glsl"
  "surfaceShading=${VVRT_RAYCAST_SHADERS}/surface_shading.glsl"
  "geometryShadingCore=${VVRT_RAYCAST_SHADERS}/geometry_shading_core.glsl"
  "meshSurfaceVertex=${CMAKE_CURRENT_SOURCE_DIR}/shaders/mesh_surface.vert"
  "meshSurfaceFragment=${CMAKE_CURRENT_SOURCE_DIR}/shaders/mesh_surface.frag"
  "volumePassFragment=${CMAKE_CURRENT_SOURCE_DIR}/shaders/volume_pass.frag"
  "fullscreenVertex=${CMAKE_CURRENT_SOURCE_DIR}/shaders/fullscreen.vert"
  "geometryShading=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_shading.glsl"
  "geometryMeshFragment=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_mesh.frag"
  "geometryCommonVertex=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_common.vert"
  "geometryMeshVertex=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_mesh.vert"
  "geometryLineVertex=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_line.vert"
  "geometrySphereMeshVertex=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_sphere_mesh.vert"
  "geometryCylinderMeshVertex=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_cylinder_mesh.vert"
  "geometrySphereImpostorVertex=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_sphere_impostor.vert"
  "geometrySphereImpostorFragment=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_sphere_impostor.frag"
  "geometryImpostorCommonVertex=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_impostor_common.vert"
  "geometryCylinderImpostorVertex=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_cylinder_impostor.vert"
  "geometryCylinderImpostorFragment=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_cylinder_impostor.frag"
  "geometryThinCylinderVertex=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_thin_cylinder.vert"
  "geometryThinCylinderFragment=${CMAKE_CURRENT_SOURCE_DIR}/shaders/geometry_thin_cylinder.frag")
list(APPEND VVRT_ENGINE_SOURCES "${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp")
add_library(vvrt_engine ${VVRT_LIBRARY_TYPE} ${VVRT_ENGINE_SOURCES})
add_library(vvrt::engine ALIAS vvrt_engine)
vvrt_module_include_root(vvrt_engine engine "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(vvrt_engine
  PUBLIC vvrt::raycast vvrt_glad
  PRIVATE vvrt_osmesa glfw)
vvrt_target_warnings(vvrt_engine)

