# dome_core: what every library reports and reads through — the InputError,
# JSON and CSV readers, atomic output files, text and number helpers,
# statistics, a 2-D k-d tree, angle units. Depends on Eigen, nlohmann-json and
# nanoflann only: no geometry, no images, so sim2d can use it too.
dome_library(dome_core DEPS Eigen3::Eigen nlohmann_json::nlohmann_json nanoflann::nanoflann)
