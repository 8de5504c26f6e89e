# Every dependency comes from Debian's packages; nothing is downloaded at build time.
# A missing one stops configuration with the name of the package to install
# (scripts/setup.sh installs all of them).

function(vvrt_require_package name debian_package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR
      "VVRT needs ${name}, which was not found.\n"
      "Install it with:  sudo apt-get install ${debian_package}\n"
      "(or run scripts/setup.sh, which installs everything VVRT needs)")
  endif()
endfunction()

function(vvrt_require_header header debian_package out_dir)
  find_path(_dir NAMES ${header} PATH_SUFFIXES ${ARGN})
  if(NOT _dir)
    message(FATAL_ERROR
      "VVRT needs the header ${header}, which was not found.\n"
      "Install it with:  sudo apt-get install ${debian_package}\n"
      "(or run scripts/setup.sh)")
  endif()
  set(${out_dir} "${_dir}" PARENT_SCOPE)
  unset(_dir CACHE)
endfunction()

find_package(Threads REQUIRED)
vvrt_require_package(ZLIB zlib1g-dev)
vvrt_require_package(BZip2 libbz2-dev)  # NRRD "encoding: bzip2"
vvrt_require_package(glm libglm-dev)
vvrt_require_package(nlohmann_json nlohmann-json3-dev)
vvrt_require_package(CLI11 libcli11-dev)
# Debian's NIFTIConfig.cmake points at /usr/lib/libznz.so.3.0.0, which the package installs
# under the multiarch folder instead, so find the libraries directly.
# The NIfTI-2 library (libnifti2) reads NIfTI-1 and NIfTI-2 files with 64-bit fields; its
# header nifti2_io.h comes with libniftiio-dev, which libnifti2-dev pulls in.
vvrt_require_header(nifti2_io.h libnifti2-dev NIFTI_INCLUDE_DIR nifti)
find_library(NIFTI2_LIBRARY nifti2)  # its own cache name: older build trees hold libniftiio
find_library(NIFTI_ZNZ_LIBRARY znz)
if(NOT NIFTI2_LIBRARY OR NOT NIFTI_ZNZ_LIBRARY)
  message(FATAL_ERROR "VVRT needs niftilib (libnifti2, libznz), which was not found.\n"
                      "Install it with:  sudo apt-get install libnifti2-dev")
endif()
add_library(vvrt_nifti INTERFACE)
target_include_directories(vvrt_nifti SYSTEM INTERFACE "${NIFTI_INCLUDE_DIR}")
target_link_libraries(vvrt_nifti INTERFACE "${NIFTI2_LIBRARY}" "${NIFTI_ZNZ_LIBRARY}" ZLIB::ZLIB m)

# GDCM reads DICOM series (raycast/src/volume_io_dicom.cpp). Debian's GDCMConfig.cmake names
# executables and VTK modules the -dev package does not install (and warns about each), so the
# headers and libraries are found directly.
vvrt_require_header(gdcmImageReader.h libgdcm-dev GDCM_INCLUDE_DIR gdcm-3.0)
foreach(lib MSFF DSED Common)
  find_library(GDCM_${lib}_LIBRARY gdcm${lib})
  if(NOT GDCM_${lib}_LIBRARY)
    message(FATAL_ERROR "VVRT needs GDCM (libgdcm${lib}), which was not found.\n"
                        "Install it with:  sudo apt-get install libgdcm-dev")
  endif()
endforeach()
add_library(vvrt_gdcm INTERFACE)
target_include_directories(vvrt_gdcm SYSTEM INTERFACE "${GDCM_INCLUDE_DIR}")
target_link_libraries(vvrt_gdcm INTERFACE "${GDCM_MSFF_LIBRARY}" "${GDCM_DSED_LIBRARY}" "${GDCM_Common_LIBRARY}")
# CharLS decodes JPEG-LS DICOM pixel data (GDCM's own JPEG-LS codec wraps it, but leaks on a
# corrupt stream).
vvrt_require_package(charls libcharls-dev)
# libtiff reads TIFF stacks (raycast/src/volume_io_tiff.cpp).
vvrt_require_package(TIFF libtiff-dev)
# libjpeg-turbo decodes glTF's JPEG textures (raycast/src/jpeg_image.cpp; stb's JPEG decoder
# writes out of bounds on hostile files).
vvrt_require_package(JPEG libjpeg-dev)

vvrt_require_header(stb_image_write.h libstb-dev STB_INCLUDE_DIR stb)
add_library(vvrt_stb INTERFACE)
target_include_directories(vvrt_stb SYSTEM INTERFACE "${STB_INCLUDE_DIR}")

find_program(GLSLANG_VALIDATOR glslangValidator)
if(NOT GLSLANG_VALIDATOR)
  message(FATAL_ERROR "VVRT needs glslangValidator to check the shared GLSL source.\n"
                      "Install it with:  sudo apt-get install glslang-tools")
endif()

# GL for the engine. Entry points come from the committed glad loader, never from linking libGL:
# libOSMesa exports every gl* symbol too, and GLFW loads libGL itself (dlopen) for its windows.
# OSMesa: headless GL contexts (Mesa llvmpipe) for tests and headless renders.
vvrt_require_header(GL/osmesa.h libosmesa6-dev OSMESA_INCLUDE_DIR)
find_library(OSMESA_LIBRARY OSMesa)
if(NOT OSMESA_LIBRARY)
  message(FATAL_ERROR "VVRT needs OSMesa (libOSMesa), which was not found.\n"
                      "Install it with:  sudo apt-get install libosmesa6-dev")
endif()
add_library(vvrt_osmesa INTERFACE)
target_include_directories(vvrt_osmesa SYSTEM INTERFACE "${OSMESA_INCLUDE_DIR}")
target_link_libraries(vvrt_osmesa INTERFACE "${OSMESA_LIBRARY}")
# GLFW: desktop windows (X11; Xvfb in tests).
vvrt_require_package(glfw3 libglfw3-dev 3.3)

if(VVRT_BUILD_TESTS)
  vvrt_require_package(GTest libgtest-dev)
endif()
if(VVRT_BUILD_BENCHMARKS)
  vvrt_require_package(benchmark libbenchmark-dev)
endif()

# Used by the modules that come next (xr/: OpenXR; ui/: Dear ImGui; glTF props and export:
# tinygltf; meshes and picking in the tracer: Embree 3). Checked now so a machine that builds
# today builds those too, and a missing one is named at configure time.
vvrt_require_package(OpenXR libopenxr-dev)
vvrt_require_package(TinyGLTF libtinygltf-dev)
vvrt_require_package(embree libembree-dev 3)
vvrt_require_header(imgui.h libimgui-dev IMGUI_INCLUDE_DIR imgui)
