# sim2d: the planar wheelchair simulation (Box2D). Stands alone: it depends on
# no other library of this project.
add_library(sim2d INTERFACE)
