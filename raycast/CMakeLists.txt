# raycast: volumes, loaders, transfer functions, scenes and the CPU reference tracer.
# No GL, no windowing, no XR. The shared math (shaders/raycast_core.glsl) is compiled here as
# C++ and by the engine as GLSL.
file(GLOB VVRT_RAYCAST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
list(REMOVE_ITEM VVRT_RAYCAST_SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/src/tracer.cpp")  # built per SIMD path below
add_library(vvrt_raycast ${VVRT_LIBRARY_TYPE} ${VVRT_RAYCAST_SOURCES})
add_library(vvrt::raycast ALIAS vvrt_raycast)
target_include_directories(vvrt_raycast PUBLIC
  "${CMAKE_CURRENT_SOURCE_DIR}/include"
  "${CMAKE_CURRENT_SOURCE_DIR}/shaders")
target_link_libraries(vvrt_raycast
  PUBLIC glm::glm Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json vvrt_nifti vvrt_gdcm charls TIFF::TIFF JPEG::JPEG ZLIB::ZLIB BZip2::BZip2 vvrt_stb
          TinyGLTF::TinyGLTF embree)  # meshes (mesh_asset.cpp: glTF; mesh_scene.cpp: the BVH)
target_compile_definitions(vvrt_raycast PUBLIC GLM_FORCE_XYZW_ONLY)
vvrt_target_warnings(vvrt_raycast)

# The core's math compiled outside the march (the pixel ray of camera_frame.cpp, the
# reconstruction the ray-calculation panel explains a sample with) gives the march's bits only
# without FMA contraction, as the march is built.
set_source_files_properties(src/camera_frame.cpp src/reconstruction.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# The tracer's march (src/tracer.cpp) is compiled once per SIMD path, each copy an object
# library with its own namespace (VVRT_SIMD_NS) and SimdPath, and linked into vvrt_raycast;
# tracer_simd.cpp picks one at run time. "baseline" has the flags the rest of the build uses
# (GCC's default -march, plain x86-64: SSE2); "x86_64_v3" adds -march=x86-64-v3 (AVX2 gathers)
# and runs only on CPUs that have that level. Both give the same bits (-ffp-contract=off: no
# FMA contraction; the one FMA the AVX2 gather uses is exact, see u8DivideByFmaIsExact).
#
# The other flags of the inner loop: glm's small functions must inline (GLM_FORCE_INLINE),
# errno-free math lets sqrt inline. None of these changes a result: no fast-math, no
# reassociation. max-completely-peel-times=4 keeps GCC from unrolling the march's 8-sample
# batch loops before the vectorizer sees them: unrolled, the TF lookup's clamp became
# per-sample branches and the lookup ran scalar (~20 instructions a sample more). (floor() is
# one instruction only with SSE4.1, so in the baseline copy it is a few; its value is the same.)
set(VVRT_SIMD_PATHS baseline)
set(VVRT_SIMD_DEFINES "")
# The sanitizer build holds the baseline copy alone, as the fuzz build does: ASan cannot check
# the AVX2 gathers' loads anyway, and the second copy of the march costs that Debug build about
# two minutes of CPU on CI's two cores (SimdPaths tests skip there, as on a CPU without AVX2).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$" AND NOT VVRT_SANITIZE)
  list(APPEND VVRT_SIMD_PATHS x86_64_v3)
  set(VVRT_SIMD_DEFINES VVRT_SIMD_X86_64_V3)  # this build holds the x86-64-v3 copy
endif()
target_compile_definitions(vvrt_raycast PRIVATE ${VVRT_SIMD_DEFINES})
foreach(path IN LISTS VVRT_SIMD_PATHS)
  set(march vvrt_raycast_march_${path})
  add_library(${march} OBJECT src/tracer.cpp)
  if(VVRT_SHARED_LIBS)
    set_target_properties(${march} PROPERTIES POSITION_INDEPENDENT_CODE ON)  # it goes into libvvrt_raycast.so
  endif()
  target_include_directories(${march} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/include" "${CMAKE_CURRENT_SOURCE_DIR}/shaders")
  target_link_libraries(${march} PRIVATE glm::glm Threads::Threads)
  if(path STREQUAL "baseline")
    set(path_enum Baseline)
    set(path_flags "")
  else()
    set(path_enum X86_64_V3)
    set(path_flags -march=x86-64-v3)
  endif()
  # GLM_FORCE_INLINE only where the optimiser runs: at -O0 (the sanitizer build's Debug) GCC
  # honours always_inline by pasting every glm call into the march under ASan's checks, and this
  # one file took 150 s of CPU to compile instead of 33 s, a sixth of that build (CI's 30 minutes).
  target_compile_definitions(${march} PRIVATE GLM_FORCE_XYZW_ONLY $<$<NOT:$<CONFIG:Debug>>:GLM_FORCE_INLINE>
                             VVRT_SIMD_NS=simd_${path}
                             VVRT_SIMD_PATH=${path_enum} ${VVRT_SIMD_DEFINES})
  target_compile_options(${march} PRIVATE "$<$<CXX_COMPILER_ID:GNU>:--param=max-completely-peel-times=4>"
                         -fno-math-errno -fno-trapping-math ${path_flags} -ffp-contract=off)
  vvrt_target_warnings(${march})
  # The baseline copy first: where both copies hold an out-of-line copy of the same library
  # function (a std:: template, say), the linker keeps the first, which every CPU runs.
  target_sources(vvrt_raycast PRIVATE $<TARGET_OBJECTS:${march}>)
endforeach()
