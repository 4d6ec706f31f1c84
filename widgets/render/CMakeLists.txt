# synergy_render: the crowd scene in VTK and the video export with OpenCV, without Qt, so the CLI
# (synergy render, through the synergy-render helper) uses the same drawing as the studio.
# Its headers name no VTK or OpenCV type (the caller's vtkRenderer only by pointer), so both are
# linked PRIVATE: a consumer that draws with VTK itself (the widgets) links VTK on its own.
# Consumers include "render/crowd_scene.h"; its include root shows this folder only, not the
# widgets above it.
add_library(synergy_render STATIC
  body_bench.cpp
  comparison.cpp
  crowd_scene.cpp
  figures.cpp
  video_export.cpp
)
synergy_include_root(synergy_render ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(synergy_render
  PUBLIC synergy_body synergy_drive synergy_model synergy_crowd
  PRIVATE synergy_mocap ${VTK_LIBRARIES} ${OpenCV_LIBS} synergy_warnings)
target_include_directories(synergy_render SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
vtk_module_autoinit(TARGETS synergy_render MODULES ${VTK_LIBRARIES})
