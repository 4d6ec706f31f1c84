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
)
target_link_libraries(synergy PRIVATE synergy_core nlohmann_json::nlohmann_json synergy_warnings)
# Until the install layout lands (release issue), the CLI finds the bundled model in the source tree.
target_compile_definitions(synergy PRIVATE
  SYNERGY_DEFAULT_MODEL="${CMAKE_SOURCE_DIR}/resources/models/default.synergy.json")

if(SYNERGY_BUILD_GUI)
  # synergy render / bench video: the VTK + OpenCV renderer (no Qt).
  target_link_libraries(synergy PRIVATE synergy_render)
  target_compile_definitions(synergy PRIVATE SYNERGY_WITH_RENDER)
  find_package(Qt6 REQUIRED COMPONENTS Widgets)
  add_executable(synergy-studio studio/main.cpp)
  target_link_libraries(synergy-studio PRIVATE synergy_widgets Qt6::Widgets synergy_warnings)
  target_compile_definitions(synergy-studio PRIVATE
    SYNERGY_BUILD_TREE_RESOURCES="${CMAKE_SOURCE_DIR}/resources")
endif()
