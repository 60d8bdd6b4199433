# optimise: per-subject sweet-spot settings, exact warp evaluation, size and
# distance. Depends on calib (and so on projection).
add_library(optimise INTERFACE)
target_link_libraries(optimise INTERFACE calib)
