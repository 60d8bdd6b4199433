# projection: dome geometry (frame, ideal lens, sweet-spot model, profile),
# and the shared input/output primitives every other library reports through.
add_library(projection
  atomic_file.cpp
  csv.cpp
  dome_profile.cpp
  error.cpp
  frame_geometry.cpp
  json_fields.cpp
  sweet_spot.cpp
)
target_include_directories(projection PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(projection PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json ${OpenCV_LIBS})
target_include_directories(projection SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
dome_target_options(projection)
