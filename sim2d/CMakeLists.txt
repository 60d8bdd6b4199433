# sim2d: the planar wheelchair simulation (Box2D), worlds, controllers, logs,
# metrics. Depends on the core (projection/core) only, never on the geometry
# of projection/, calib/ or optimise/.
dome_library(sim2d DEPS dome_core box2d::box2d Threads::Threads)
