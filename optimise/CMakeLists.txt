# optimise: per-subject sweet-spot settings, exact-warp evaluation, size and
# distance. Depends on calib (and so on projection).
dome_library(optimise DEPS calib NLopt::nlopt)
