# Front ends: the `synergy` CLI (core only) and the `synergy-studio` GUI (widgets).
find_package(nlohmann_json 3.10 REQUIRED)
include(GNUInstallDirs)

# The CLI's commands, shared by `synergy` and its renderer helper (the renderer's files differ:
# synergy_cli_renderer_sources below).
add_library(synergy_cli_commands OBJECT
  cli/main.cpp
  cli/args.cpp
  cli/help.cpp
  cli/resources.cpp
  cli/cmd_info.cpp
  cli/cmd_learn.cpp
  cli/cmd_compare.cpp
  cli/cmd_export_csv.cpp
  cli/cmd_evaluate.cpp
  cli/cmd_simulate.cpp
  cli/cmd_synthesize.cpp
  cli/bench/bench.cpp
  cli/bench/common.cpp
  cli/bench/io.cpp
  cli/bench/learn.cpp
  cli/bench/starts.cpp
  cli/bench/stability.cpp
  cli/bench/maps.cpp
  cli/bench/runtime.cpp
  cli/bench/navigation.cpp
  cli/bench/soak.cpp
  cli/bench/avoidance.cpp
)
# Built into each program on its own: synergy-render renders, `synergy` runs it for these.
set(synergy_cli_renderer_sources cli/cmd_render.cpp cli/bench/video.cpp cli/renderer.cpp)
target_link_libraries(synergy_cli_commands PUBLIC synergy_core nlohmann_json::nlohmann_json PRIVATE synergy_warnings)
# Both programs find their resources with util/resources.h: $SYNERGY_RESOURCES_DIR, the install
# layout (<bindir>/../share/synergy-studio), else the source tree's resources/ compiled in here.
target_compile_definitions(synergy_cli_commands PRIVATE
  SYNERGY_BUILD_TREE_RESOURCES="${CMAKE_SOURCE_DIR}/resources")

add_executable(synergy ${synergy_cli_renderer_sources})
target_link_libraries(synergy PRIVATE synergy_cli_commands synergy_warnings)
install(TARGETS synergy RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)

if(SYNERGY_BUILD_GUI)
  # synergy render / bench video run in synergy-render, the CLI with the VTK + OpenCV renderer
  # (no Qt), which `synergy` executes for them: `synergy` itself then loads no rendering
  # libraries, which would cost every other command's start a few hundred shared libraries.
  add_executable(synergy-render ${synergy_cli_renderer_sources})
  find_package(X11 REQUIRED)  # to tell "no X display" before VTK aborts on it
  target_link_libraries(synergy-render PRIVATE synergy_cli_commands synergy_render X11::X11 synergy_warnings)
  target_compile_definitions(synergy-render PRIVATE SYNERGY_WITH_RENDER)
  set(helper_dir ${CMAKE_INSTALL_LIBEXECDIR}/synergy-studio)
  file(RELATIVE_PATH helper_from_bindir /${CMAKE_INSTALL_BINDIR} /${helper_dir})
  target_compile_definitions(synergy PRIVATE SYNERGY_RENDER_HELPER="synergy-render"
                                             SYNERGY_RENDER_HELPER_FROM_BINDIR="${helper_from_bindir}")
  add_dependencies(synergy synergy-render)
  install(TARGETS synergy-render RUNTIME DESTINATION ${helper_dir} COMPONENT Runtime)
  find_package(Qt6 REQUIRED COMPONENTS Widgets)
  add_executable(synergy-studio studio/main.cpp)
  target_link_libraries(synergy-studio PRIVATE synergy_widgets Qt6::Widgets synergy_warnings)
  target_compile_definitions(synergy-studio PRIVATE
    SYNERGY_BUILD_TREE_RESOURCES="${CMAKE_SOURCE_DIR}/resources")
  install(TARGETS synergy-studio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)
endif()
