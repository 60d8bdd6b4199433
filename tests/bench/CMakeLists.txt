find_package(benchmark REQUIRED)

# dome_add_benchmark(<name> SOURCES <files...> LIBS <targets...>)
function(dome_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main)
  dome_target_options(${name})
endfunction()

dome_add_benchmark(bench_projection SOURCES sweet_spot_bench.cpp LIBS projection)
