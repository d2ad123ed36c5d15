# Every benchmarks/<name>.cpp is one Google Benchmark binary <name>.
find_package(benchmark REQUIRED)
file(GLOB _benches CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(src IN LISTS _benches)
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} "${src}")
  target_link_libraries(${name} PRIVATE kintraj::kintraj benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE KINTRAJ_DEFAULT_DATA_DIR="${KINTRAJ_DATA_DIR}")
endforeach()
