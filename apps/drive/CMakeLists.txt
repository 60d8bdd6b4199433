# dome_drive: the front end's loop (DriveSession), headless mode, the SDL2
# windows (dome output, HUD, collision sound) and the Dear ImGui operator
# window. Every .cpp here is part of it.
#
# Dear ImGui (Debian's libimgui-dev 1.86): libimgui.a holds the core and the
# SDL2 platform backend (imgui_impl_sdl.o) but not the SDL_Renderer backend,
# whose source ships as an example: compile it from there.
file(GLOB DOME_DRIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
set(DOME_IMGUI_SDLRENDERER /usr/share/doc/libimgui-dev/examples/backends/imgui_impl_sdlrenderer.cpp)
if(NOT EXISTS ${DOME_IMGUI_SDLRENDERER})
  message(FATAL_ERROR "dome_drive: ${DOME_IMGUI_SDLRENDERER} not found (Debian package libimgui-dev)")
endif()
add_library(dome_imgui_sdlrenderer STATIC ${DOME_IMGUI_SDLRENDERER})
target_link_libraries(dome_imgui_sdlrenderer PUBLIC PkgConfig::IMGUI SDL2::SDL2)
target_include_directories(dome_imgui_sdlrenderer PUBLIC /usr/include/imgui/backends)

add_library(dome_drive STATIC ${DOME_DRIVE_SOURCES})
target_include_directories(dome_drive PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dome_drive PUBLIC dome_render optimise projection sim2d SDL2::SDL2 dome_imgui_sdlrenderer ${OpenCV_LIBS}
                                        Threads::Threads)
dome_target_options(dome_drive)
