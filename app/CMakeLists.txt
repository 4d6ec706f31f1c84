# Front ends: the `synergy` CLI (core only) and the `synergy-studio` GUI (widgets).
find_package(nlohmann_json 3.10 REQUIRED)

add_executable(synergy
  cli/main.cpp
  cli/cmd_info.cpp
  cli/cmd_bench.cpp
  cli/cmd_learn.cpp
  cli/cmd_compare.cpp
  cli/cmd_export_csv.cpp
  cli/cmd_evaluate.cpp
  cli/cmd_simulate.cpp
  cli/cmd_render.cpp
  cli/args.cpp
  cli/resources.cpp
)
target_link_libraries(synergy PRIVATE synergy_core nlohmann_json::nlohmann_json synergy_warnings)
install(TARGETS synergy RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)
# Both programs find their resources with util/resources.h: $SYNERGY_RESOURCES_DIR, the install
# layout (<bindir>/../share/synergy-studio), else the source tree's resources/ compiled in here.
target_compile_definitions(synergy PRIVATE
  SYNERGY_BUILD_TREE_RESOURCES="${CMAKE_SOURCE_DIR}/resources")

if(SYNERGY_BUILD_GUI)
  # synergy render / bench video: the VTK + OpenCV renderer (no Qt).
  target_link_libraries(synergy PRIVATE synergy_render)
  target_compile_definitions(synergy PRIVATE SYNERGY_WITH_RENDER)
  find_package(Qt6 REQUIRED COMPONENTS Widgets)
  add_executable(synergy-studio studio/main.cpp)
  target_link_libraries(synergy-studio PRIVATE synergy_widgets Qt6::Widgets synergy_warnings)
  target_compile_definitions(synergy-studio PRIVATE
    SYNERGY_BUILD_TREE_RESOURCES="${CMAKE_SOURCE_DIR}/resources")
  install(TARGETS synergy-studio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)
endif()
