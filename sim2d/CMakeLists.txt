# sim2d: the planar wheelchair simulation (Box2D), worlds, controllers, logs,
# metrics. Stands alone: it depends on no other library of this project.
dome_library(sim2d DEPS box2d::box2d Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
