find_package(benchmark REQUIRED)

# One benchmark executable per *_bench.cpp: bench_<file>, linked with every
# library (benchmarks are few and link once).
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(bench_source ${benches})
  get_filename_component(stem ${bench_source} NAME_WE)
  string(REGEX REPLACE "_bench$" "" short ${stem})
  add_executable(bench_${short} ${bench_source})
  target_include_directories(bench_${short} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(bench_${short} PRIVATE projection calib optimise sim2d dome_testdata benchmark::benchmark
                                                 benchmark::benchmark_main)
  target_compile_definitions(bench_${short} PRIVATE DOME_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  dome_target_options(bench_${short})
endforeach()
