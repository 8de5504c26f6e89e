# libFuzzer targets, one per parser, OFF unless VVRT_FUZZ=ON (needs clang); scripts/fuzz_smoke.sh
# builds and runs them all for a short while. By hand:
#   cmake -S . -B build/fuzz -G Ninja -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
#         -DVVRT_FUZZ=ON -DVVRT_BUILD_BENCHMARKS=OFF
#   ninja -C build/fuzz vvrt_fuzzers
#   build/fuzz/tests/fuzz/fuzz_nrrd -dict=tests/fuzz/nrrd.dict -runs=1000000 /tmp/nrrd-new tests/data/corpus/nrrd
# (libFuzzer adds new inputs to the FIRST folder: keep that one outside the repository.)
#   target       parser                         corpus (tests/data/corpus/)  dictionary
#   fuzz_raw     raw sidecar JSON               raw/                         json.dict
#   fuzz_nrrd    NRRD, attached and detached    nrrd/                        nrrd.dict
#   fuzz_nifti   NIfTI-1, .nii and .nii.gz      nifti/                       -
#   fuzz_scene   sceneFromJson                  scene/                       json.dict
#   fuzz_tf      TransferFunction::fromJson     tf/                          json.dict
#   fuzz_gltf    meshAssetFromMemory (glTF)     gltf/                        json.dict
#   fuzz_dicom   DICOM (element walk, codecs)   dicom/                       -
#   fuzz_tiff    TIFF stacks (libtiff)          tiff/                        -
# A crash writes crash-<sha>; add it to the target's corpus folder once fixed (each fuzz_*.cpp
# says under which name), so the ctest replay (tests/raycast/test_volume_io_fuzz.cpp) keeps
# loading it.
# Long runs, 2026-12-21, -runs=1000000 each, one process at a time on a 2-core machine shared
# with other builds (load 11-13, so the rates are a floor), clang-14, ASan+UBSan
# (-fno-sanitize-recover), the loaders parsing from memory (loadVolumeFromMemory), over the
# committed corpus: no crash, no sanitizer report, no timeout.
#   fuzz_nrrd   1,000,000 executions in 432 s ( 2,314 exec/s; was 224 when each input was a file)
#   fuzz_nifti  1,000,000 executions in 432 s ( 2,314 exec/s; was 374)
#   fuzz_raw    1,000,000 executions in 126 s ( 7,936 exec/s; was 532)
#   fuzz_scene  1,000,000 executions in 186 s ( 5,434 exec/s)
#   fuzz_tf     1,000,000 executions in  89 s (11,363 exec/s)
# Their new inputs were merged into the corpus (-merge=1, tests/data/corpus/README.md).
# fuzz_dicom and fuzz_tiff (2026-12-23, 20 s each at load 15-18, ASan+UBSan): fuzz_dicom found
# within seconds that GDCM re-parses a file under other transfer syntaxes when its VR is not
# one DICOM defines (a 4 GiB length from four bytes: 8 s) and asserts (aborts) on a meta header
# cut inside an element; the loader's element walk refuses both now (corpus: dicom/timeout_*,
# dicom/crash_*). Then GDCM's ImageReader asserted on a
# rescale it derives by its own rules: uncompressed pixels are now read from the walked bytes and
# GDCM decodes compressed ones only (dicom/crash_gdcm_assert_rescale_slope.dcm). fuzz_tiff: 45,174
# executions in 20 s, clean. Next a SEGV inside GDCM's RLE decoder on a mutated RLE header: the
# walk checks the RLE header now (dicom/crash_gdcm_rle_segv.dcm). Then, after 3,637 executions,
# GDCM asserted in its meta header reader (ReadExplicitDataElement, "Should not happen") on a file
# that ends right after its meta header, and in its reader on one that ends after its preamble:
# the walk refuses both (dicom/crash_gdcm_assert_meta_header_only.dcm, ..._preamble_only.dcm).
# A 400 s run then asserted in ExplicitDataElement::ReadValue within 10,302 executions on an OB of
# undefined length under a mutated tag: the walk allows undefined lengths only where Part 5 does
# (dicom/crash_gdcm_assert_undefined_length_ob.dcm). Next (2,845 executions): a file that ends
# inside an item header of encapsulated pixel data (dicom/crash_gdcm_assert_item_header_cut_off.dcm);
# items hold only (FFFE,E000) and (FFFE,E0DD) now, and no (FFFE,xxxx) stands outside a sequence.
# Next (16,438 executions): GDCM's pixmap reader asserted on a Bits Stored whose VR was UI: the
# Image Pixel module's elements must have the dictionary's VR (crash_gdcm_assert_bits_stored_vr).
# GDCM (Debian's build keeps its asserts) has more asserts than a walk can pre-empt one by one;
# fuzz_dicom found them every few thousand executions. So the loader no longer lets GDCM parse
# anything: the walk (raycast/src/volume_io_dicom_walk.cpp) reads the header elements itself and
# GDCM's codecs get only the fragments of compressed pixel data, in an image built from the walked
# header, after each frame's RLE / JPEG / JPEG-LS / JPEG 2000 codestream header was checked
# against it. The corpus gained seeds for every compressed syntax and multi-frame files.
# Within 4,000 executions GDCM's libjpeg then asserted on a corrupt JPEG stream (entropy-coded data
# no header check can vouch for), and GDCM's JPEG-LS codec leaked its buffer on a corrupt stream:
# the codecs now run in a child process (a crash there is a message) and JPEG-LS goes through
# CharLS (dicom/crash_gdcm_assert_jpeg8_decode.dcm, dicom/leak_gdcm_jpegls_corrupt_stream.dcm).
# 2026-12-23, ASan+UBSan, load 19-25 on 2 cores: 182 s clean (7,018 executions, a fork per file),
# then 151 s clean with one fork per load (36,586 executions, 242 exec/s). fuzz_dicom is in CI's
# smoke run (scripts/fuzz_smoke.sh).
if(NOT VVRT_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VVRT_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++-14 "
                      "(found ${CMAKE_CXX_COMPILER_ID})")
endif()

# The raycast sources are compiled once more here, with coverage instrumentation and the
# sanitizers, so that only the parsers (not the test support or third-party code) steer the
# fuzzer, and the rest of the build stays as configured.
set(VVRT_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined)
file(GLOB VVRT_FUZZ_RAYCAST_SOURCES CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/raycast/src/*.cpp")
# The tracer's march (tracer.cpp) is compiled once per SIMD path in raycast/CMakeLists.txt; here
# once, as the baseline path alone (no VVRT_SIMD_X86_64_V3, so tracer_simd.cpp asks for no other):
# the parsers need tracer_api.cpp's names of the settings, which link the rest in.
# No fuzz target runs the march, so it is built at -O0: clang at -O1 with ASan spent 190 s of CPU
# on this one file (17 s at -O0), over half of the fuzz build CI waits for.
set_source_files_properties("${PROJECT_SOURCE_DIR}/raycast/src/tracer.cpp" PROPERTIES
                            COMPILE_DEFINITIONS "VVRT_SIMD_NS=simd_baseline;VVRT_SIMD_PATH=Baseline"
                            COMPILE_OPTIONS -O0)
# stb_image copies a zero-length PNG chunk with memcpy(NULL, src, 0), which reads and writes
# nothing but trips UBSan's nonnull-attribute check (fuzz_gltf found it within ~50,000 runs; it
# is stb's, Debian's header). That one check is off for stb's own file alone, so fuzz_gltf can
# run in CI's smoke run; our code, the mesh loader that calls stb included, keeps every check.
set_source_files_properties("${PROJECT_SOURCE_DIR}/raycast/src/stb_image_impl.cpp" PROPERTIES
                            COMPILE_OPTIONS -fno-sanitize=nonnull-attribute)
add_library(vvrt_fuzz_raycast STATIC ${VVRT_FUZZ_RAYCAST_SOURCES})
target_include_directories(vvrt_fuzz_raycast PUBLIC "${PROJECT_SOURCE_DIR}/raycast/include"
                           PRIVATE "${PROJECT_SOURCE_DIR}/raycast/shaders")
target_link_libraries(vvrt_fuzz_raycast PUBLIC glm::glm Threads::Threads
                      PRIVATE nlohmann_json::nlohmann_json vvrt_nifti vvrt_gdcm charls TIFF::TIFF JPEG::JPEG ZLIB::ZLIB BZip2::BZip2 vvrt_stb
                      TinyGLTF::TinyGLTF embree)
target_compile_definitions(vvrt_fuzz_raycast PUBLIC GLM_FORCE_XYZW_ONLY)
target_compile_options(vvrt_fuzz_raycast PRIVATE -fsanitize=fuzzer-no-link ${VVRT_FUZZ_SANITIZERS}
                       -fno-omit-frame-pointer -gline-tables-only)

add_custom_target(vvrt_fuzzers)
foreach(target fuzz_raw fuzz_nrrd fuzz_nifti fuzz_scene fuzz_tf fuzz_gltf fuzz_dicom fuzz_tiff)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE vvrt_fuzz_raycast vvrt_test_support ZLIB::ZLIB)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${VVRT_FUZZ_SANITIZERS} -fno-omit-frame-pointer -gline-tables-only)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer ${VVRT_FUZZ_SANITIZERS})
  add_dependencies(vvrt_fuzzers ${target})
endforeach()
