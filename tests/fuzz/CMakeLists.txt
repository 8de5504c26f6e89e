# libFuzzer target for the volume loaders, OFF unless VVRT_FUZZ=ON (needs clang):
#   cmake -S . -B build/fuzz -G Ninja -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
#         -DVVRT_FUZZ=ON -DVVRT_BUILD_BENCHMARKS=OFF
#   ninja -C build/fuzz fuzz_volume_io
#   build/fuzz/tests/fuzz/fuzz_volume_io -max_total_time=300 /tmp/fuzz-corpus tests/data/corpus/*/
# (libFuzzer adds new inputs to the FIRST folder: keep that one outside the repository.)
# A crash writes crash-<sha>; add it to tests/data/corpus/<format>/ once fixed, so the ctest
# fuzz test (tests/raycast/test_volume_io_fuzz.cpp) keeps loading it.
if(NOT VVRT_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VVRT_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++-14 "
                      "(found ${CMAKE_CXX_COMPILER_ID})")
endif()

# The loader sources are compiled into the fuzzer itself, so that only they carry the coverage
# instrumentation and the rest of the build stays as configured.
file(GLOB VVRT_FUZZ_LOADER_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/raycast/src/volume_io*.cpp")
add_executable(fuzz_volume_io fuzz_volume_io.cpp ${VVRT_FUZZ_LOADER_SOURCES}
               "${PROJECT_SOURCE_DIR}/raycast/src/volume.cpp")
target_include_directories(fuzz_volume_io PRIVATE "${PROJECT_SOURCE_DIR}/raycast/include")
target_link_libraries(fuzz_volume_io PRIVATE vvrt_test_support)
target_link_libraries(fuzz_volume_io PRIVATE glm::glm nlohmann_json::nlohmann_json vvrt_nifti ZLIB::ZLIB)
target_compile_definitions(fuzz_volume_io PRIVATE GLM_FORCE_XYZW_ONLY)
target_compile_options(fuzz_volume_io PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer -g)
target_link_options(fuzz_volume_io PRIVATE -fsanitize=fuzzer,address,undefined)
