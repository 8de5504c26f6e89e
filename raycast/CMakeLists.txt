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

# The tracer's inner loop: glm's small functions must inline (GLM_FORCE_INLINE), floor() must be
# an instruction (SSE4.1 is in x86-64-v2), and errno-free math lets sqrt inline. None of these
# changes a result: no fast-math, no reassociation. max-completely-peel-times=4 keeps GCC from
# unrolling the march's 8-sample batch loops before the vectorizer sees them: unrolled, the TF
# lookup's clamp became per-sample branches and the lookup ran scalar (~20 instructions a
# sample more).
set_source_files_properties(src/tracer.cpp PROPERTIES COMPILE_DEFINITIONS "GLM_FORCE_INLINE"
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:--param=max-completely-peel-times=4>;-fno-math-errno;-fno-trapping-math;$<$<STREQUAL:${CMAKE_SYSTEM_PROCESSOR},x86_64>:-march=x86-64-v3>;-ffp-contract=off")
