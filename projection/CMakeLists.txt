# projection: dome geometry (frame, ideal lens, sweet-spot model, profile, the
# cube-face stitcher, image files). Depends on the core (projection/core) and
# OpenCV; on no other library of this project.
add_subdirectory(core)
dome_library(projection DEPS dome_core ${OpenCV_LIBS} Threads::Threads)
target_include_directories(projection SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
