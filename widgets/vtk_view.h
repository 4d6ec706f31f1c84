// A VTK render window hosted in a Qt6 QOpenGLWidget.
//
// Debian 12's VTK 9.1 ships its Qt module for Qt5 only, so Synergy Studio hosts VTK itself:
// this widget owns a vtkGenericOpenGLRenderWindow that renders with Qt's context into VTK's own
// framebuffer; paintGL() blits the colour buffer into the widget's framebuffer. Mouse and wheel
// events go to a trackball-camera interactor. Render only happens in paintGL(); call
// requestRender() (or update()) to ask for a frame.
#pragma once

#include <QElapsedTimer>
#include <QOpenGLWidget>
#include <QSurfaceFormat>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkRenderer.h>

namespace synergy {

class VtkView : public QOpenGLWidget {
  Q_OBJECT
 public:
  explicit VtkView(QWidget* parent = nullptr);
  ~VtkView() override;

  // The OpenGL format the view needs; set it as the application default before QApplication is
  // created (QSurfaceFormat::setDefaultFormat) so every context shares it.
  static QSurfaceFormat defaultFormat();

  vtkRenderer* renderer() const;
  vtkGenericOpenGLRenderWindow* renderWindow() const;

  // Multisample anti-aliasing (0 = off, the default: on Mesa's llvmpipe it costs about 3x).
  void setMultiSamples(int samples);
  int multiSamples() const { return multi_samples_; }

  // Frames painted per second, averaged over the last second of painting.
  double framesPerSecond() const { return fps_; }
  // Milliseconds the last paintGL() took (VTK render + blit).
  double lastFrameMs() const { return last_frame_ms_; }

  void requestRender() { update(); }

 Q_SIGNALS:
  // A left click without dragging, in widget coordinates (for picking).
  void clicked(QPoint position);
  // Emitted after every painted frame.
  void framePainted();
  // The user moved the camera (a drag with any button, or the wheel).
  void cameraMoved();

 protected:
  void initializeGL() override;
  void resizeGL(int w, int h) override;
  void paintGL() override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;

 private:
  void onMakeCurrent(vtkObject*, unsigned long, void*);
  void onIsCurrent(vtkObject*, unsigned long, void* call_data);
  void onFrame(vtkObject*, unsigned long, void*);
  void onInteractorRender(vtkObject*, unsigned long, void*);
  void releaseGL();
  void forwardMouse(QMouseEvent* event, unsigned long vtk_event);

  // The context's aboutToBeDestroyed -> releaseGL connection, cut in the destructor: the base
  // class destroys the context after ~VtkView has run (UBSan: a member call on a QOpenGLWidget).
  QMetaObject::Connection context_destroyed_;
  vtkNew<vtkGenericOpenGLRenderWindow> window_;
  vtkNew<vtkRenderer> renderer_;
  vtkNew<vtkGenericRenderWindowInteractor> interactor_;
  vtkNew<vtkInteractorStyleTrackballCamera> style_;
  bool painting_ = false;
  bool gl_ready_ = false;
  int multi_samples_ = 0;
  QPoint press_position_;
  bool dragged_ = false;
  QElapsedTimer fps_clock_;
  int fps_frames_ = 0;
  double fps_ = 0;
  double last_frame_ms_ = 0;
};

}  // namespace synergy
