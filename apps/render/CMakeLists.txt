# dome_render: a library of the programs (apps/render/README.md): the CPU
# world renderer of the front end (2.5-D world -> cube faces from the chair's
# eye) and the worlds known by name, the corridor among them from calib.
# Depends on projection, calib and sim2d. Every .cpp here is part of it.
file(GLOB DOME_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(dome_render STATIC ${DOME_RENDER_SOURCES})
target_include_directories(dome_render PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(dome_render SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(dome_render PUBLIC projection calib sim2d Eigen3::Eigen ${OpenCV_LIBS} Threads::Threads)
dome_target_options(dome_render)

# The benchmark tests/bench/drive_bench.cpp needs the front end's libraries,
# which tests/bench/CMakeLists.txt (a shared file) does not link yet; link
# them once the whole project is configured. Harmless when bench_drive does
# not exist (benchmarks off) or already links them.
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL dome_render_link_bench)
function(dome_render_link_bench)
  if(TARGET bench_drive)
    target_link_libraries(bench_drive PRIVATE dome_render)
    if(TARGET dome_drive)
      target_link_libraries(bench_drive PRIVATE dome_drive)
    endif()
  endif()
endfunction()
