# calib: lens calibration from theodolite surveys, mark extraction and label
# matching. Depends on projection.
add_library(calib INTERFACE)
target_link_libraries(calib INTERFACE projection)
