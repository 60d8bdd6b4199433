# apps: the only code that parses flags, prints or exits.
add_executable(dome
  dome/main.cpp
  dome/cli_common.cpp
  dome/cmd_project.cpp
)
target_include_directories(dome PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(dome PRIVATE projection calib optimise sim2d CLI11::CLI11 Threads::Threads)
dome_target_options(dome)
