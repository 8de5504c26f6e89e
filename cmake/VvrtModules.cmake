# One include form everywhere: "vvrt/<module>/<path>". raycast keeps its headers under
# raycast/include/vvrt/raycast; the other modules keep each header beside its source, and the build
# tree holds one include root per module with a single link, vvrt/<module> -> the module's folder.
# A target sees a module's headers only by linking that module, so the include path follows the
# dependency direction (raycast <- engine <- xr, ui <- app).
function(vvrt_module_include_root target module dir)
  set(root "${PROJECT_BINARY_DIR}/include/${module}")
  if(NOT IS_SYMLINK "${root}/vvrt/${module}")
    file(MAKE_DIRECTORY "${root}/vvrt")
    file(CREATE_LINK "${dir}" "${root}/vvrt/${module}" SYMBOLIC)
  endif()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(${target} INTERFACE "${root}")
  else()
    target_include_directories(${target} PUBLIC "${root}")
  endif()
endfunction()
