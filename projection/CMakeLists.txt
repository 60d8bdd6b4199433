# projection: dome geometry (frame, ideal lens, sweet-spot model, profile, the
# cube-face stitcher) and the input/output primitives every library reports
# through. Depends on no other library of this project.
dome_library(projection DEPS Eigen3::Eigen nlohmann_json::nlohmann_json ${OpenCV_LIBS} Threads::Threads)
target_include_directories(projection SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
