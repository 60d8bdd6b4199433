# calib: lens calibration from theodolite surveys; mark extraction and label
# matching. Depends on projection.
dome_library(calib DEPS projection Ceres::ceres nanoflann::nanoflann)
