# Benchmarks print their figures; none of them asserts a time.
file(GLOB VVRT_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(src ${VVRT_BENCH_SOURCES})
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} "${src}")
  target_link_libraries(${name} PRIVATE vvrt::raycast benchmark::benchmark)
  vvrt_target_warnings(${name})
endforeach()
