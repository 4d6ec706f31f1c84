# synergy_widgets: everything a person looks at (Qt6 + VTK + OpenCV over synergy_core).
find_package(Qt6 REQUIRED COMPONENTS Widgets OpenGLWidgets Charts Concurrent Svg)
# Debian's VTK config resolves InteractionStyle's optional dependencies through its MPI module,
# whose imported target needs MPI::MPI_C: find MPI (pulled in by libvtk9-dev) first.
enable_language(C)
find_package(MPI COMPONENTS C)
# List VTK modules explicitly: without COMPONENTS, Debian's VTK looks for its Qt5 module.
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel RenderingCore RenderingOpenGL2
             RenderingFreeType InteractionStyle)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

# The renderer (VTK + OpenCV, no Qt), shared with the CLI: render/CMakeLists.txt.
add_subdirectory(render)

add_library(synergy_widgets STATIC
  about_panel.cpp
  vtk_view.cpp
  plot_panel.cpp
  matrix_view.cpp
  synergy_panels.cpp
  phase_portrait.cpp
  scene_driver.cpp
  data_panel.cpp
  clip_preview.cpp
  live_recorder.cpp
  control_panel.cpp
  studio_window.cpp
)
target_include_directories(synergy_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# VTK PUBLIC: vtk_view.h hosts a VTK render window and hands out its vtkRenderer.
target_link_libraries(synergy_widgets
  PUBLIC synergy_core synergy_render Qt6::Widgets Qt6::OpenGLWidgets Qt6::Charts Qt6::Concurrent Qt6::Svg
         ${VTK_LIBRARIES}
  PRIVATE ${OpenCV_LIBS} synergy_warnings)
target_include_directories(synergy_widgets SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
set_target_properties(synergy_widgets PROPERTIES AUTOMOC ON)
vtk_module_autoinit(TARGETS synergy_widgets MODULES ${VTK_LIBRARIES})
