# raycast: volumes, loaders, transfer functions, scenes and the CPU reference tracer.
# No GL, no windowing, no XR. The shared math (shaders/raycast_core.glsl) is compiled here as
# C++ and by the engine as GLSL.
file(GLOB VVRT_RAYCAST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
add_library(vvrt_raycast STATIC ${VVRT_RAYCAST_SOURCES})
add_library(vvrt::raycast ALIAS vvrt_raycast)
target_include_directories(vvrt_raycast PUBLIC
  "${CMAKE_CURRENT_SOURCE_DIR}/include"
  "${CMAKE_CURRENT_SOURCE_DIR}/shaders")
target_link_libraries(vvrt_raycast
  PUBLIC glm::glm Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json vvrt_nifti ZLIB::ZLIB vvrt_stb)
target_compile_definitions(vvrt_raycast PUBLIC GLM_FORCE_XYZW_ONLY
  VVRT_SHADER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/shaders")
vvrt_target_warnings(vvrt_raycast)
