#include "vtk_view.h"

#include <QMouseEvent>
#include <QOpenGLContext>
#include <QWheelEvent>
#include <vtkCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkOpenGLState.h>
#include <vtkRenderer.h>

namespace synergy {

VtkView::VtkView(QWidget* parent) : QOpenGLWidget(parent) {
  setFormat(defaultFormat());

  window_->AddRenderer(renderer_);
  window_->SetReadyForRendering(false);  // no GL context yet: rendering now crashes in GLEW
  window_->SetFrameBlitModeToNoBlit();   // paintGL blits into Qt's framebuffer itself
  window_->SetMultiSamples(multi_samples_);
  window_->AddObserver(vtkCommand::WindowMakeCurrentEvent, this, &VtkView::onMakeCurrent);
  window_->AddObserver(vtkCommand::WindowIsCurrentEvent, this, &VtkView::onIsCurrent);
  window_->AddObserver(vtkCommand::WindowFrameEvent, this, &VtkView::onFrame);

  interactor_->SetRenderWindow(window_);
  interactor_->SetInteractorStyle(style_);
  interactor_->EnableRenderOff();  // the interactor asks for frames through its render event
  interactor_->AddObserver(vtkCommand::RenderEvent, this, &VtkView::onInteractorRender);

  setFocusPolicy(Qt::StrongFocus);
  setMouseTracking(false);
  fps_clock_.start();
}

QSurfaceFormat VtkView::defaultFormat() {
  // Without the forward-compatible flag (DeprecatedFunctions), glLineWidth accepts widths above
  // 1, so VTK draws wide lines in hardware rather than with slower shader-drawn lines.
  QSurfaceFormat format;
  format.setRenderableType(QSurfaceFormat::OpenGL);
  format.setVersion(3, 2);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setOption(QSurfaceFormat::DeprecatedFunctions);
  format.setDepthBufferSize(24);
  format.setStencilBufferSize(8);
  format.setSamples(0);
  return format;
}

VtkView::~VtkView() {
  disconnect(context_destroyed_);
  makeCurrent();
  releaseGL();
  doneCurrent();
}

vtkRenderer* VtkView::renderer() const { return renderer_; }
vtkGenericOpenGLRenderWindow* VtkView::renderWindow() const { return window_; }

void VtkView::setMultiSamples(int samples) {
  multi_samples_ = std::max(0, samples);
  window_->SetMultiSamples(multi_samples_);
  update();
}

void VtkView::onMakeCurrent(vtkObject*, unsigned long, void*) {
  // Only switch when Qt's context is not current: makeCurrent() rebinds Qt's framebuffer, which
  // in the middle of VTK's render breaks the final blit (a black widget).
  if (context() != nullptr && QOpenGLContext::currentContext() != context()) makeCurrent();
}

void VtkView::onIsCurrent(vtkObject*, unsigned long, void* call_data) {
  *static_cast<bool*>(call_data) =
      context() != nullptr && QOpenGLContext::currentContext() == context();
}

void VtkView::onFrame(vtkObject*, unsigned long, void*) {
  if (!painting_) update();
}

void VtkView::onInteractorRender(vtkObject*, unsigned long, void*) { update(); }

void VtkView::initializeGL() {
  interactor_->Initialize();
  window_->SetOwnContext(false);
  window_->SetReadyForRendering(true);
  window_->OpenGLInitContext();
  window_->SetMapped(true);
  gl_ready_ = true;
  if (qEnvironmentVariableIsSet("SYNERGY_GL_DEBUG")) {
    const QSurfaceFormat f = context()->format();
    qInfo("VtkView: OpenGL %d.%d profile %d, max hardware line width %.1f", f.majorVersion(), f.minorVersion(),
          static_cast<int>(f.profile()), static_cast<double>(window_->GetMaximumHardwareLineWidth()));
  }
  disconnect(context_destroyed_);  // initializeGL runs again when the widget gets a new context
  context_destroyed_ = connect(context(), &QOpenGLContext::aboutToBeDestroyed, this,
          [this] {
            makeCurrent();
            releaseGL();
            doneCurrent();
          },
          Qt::DirectConnection);
}

void VtkView::releaseGL() {
  if (!gl_ready_) return;
  window_->Finalize();
  window_->SetReadyForRendering(false);
  gl_ready_ = false;
}

void VtkView::resizeGL(int w, int h) {
  const double ratio = devicePixelRatioF();
  const int pw = static_cast<int>(w * ratio), ph = static_cast<int>(h * ratio);
  window_->SetSize(pw, ph);
  interactor_->UpdateSize(pw, ph);
  interactor_->InvokeEvent(vtkCommand::ConfigureEvent);
}

void VtkView::paintGL() {
  if (!gl_ready_) return;
  QElapsedTimer clock;
  clock.start();
  painting_ = true;
  window_->Render();  // into VTK's own framebuffers

  const int* size = window_->GetSize();
  vtkOpenGLState* state = window_->GetState();
  state->PushFramebufferBindings();
  state->vtkglBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
  state->vtkglViewport(0, 0, size[0], size[1]);
  state->vtkglScissor(0, 0, size[0], size[1]);
  window_->BlitDisplayFramebuffer(0, 0, 0, size[0], size[1], 0, 0, size[0], size[1],
                                  GL_COLOR_BUFFER_BIT, GL_NEAREST);
  state->PopFramebufferBindings();
  painting_ = false;

  last_frame_ms_ = static_cast<double>(clock.nsecsElapsed()) * 1e-6;
  ++fps_frames_;
  const qint64 elapsed = fps_clock_.elapsed();
  if (elapsed >= 1000) {
    fps_ = fps_frames_ * 1000.0 / static_cast<double>(elapsed);
    fps_frames_ = 0;
    fps_clock_.restart();
  }
  Q_EMIT framePainted();
}

void VtkView::forwardMouse(QMouseEvent* event, unsigned long vtk_event) {
  const double ratio = devicePixelRatioF();
  const QPointF p = event->position();
  const int x = static_cast<int>(p.x() * ratio);
  const int y = static_cast<int>((height() - p.y() - 1) * ratio);
  interactor_->SetEventInformation(x, y, (event->modifiers() & Qt::ControlModifier) ? 1 : 0,
                                   (event->modifiers() & Qt::ShiftModifier) ? 1 : 0);
  interactor_->InvokeEvent(vtk_event, event);
}

void VtkView::mousePressEvent(QMouseEvent* event) {
  press_position_ = event->position().toPoint();
  dragged_ = false;
  switch (event->button()) {
    case Qt::LeftButton: forwardMouse(event, vtkCommand::LeftButtonPressEvent); break;
    case Qt::MiddleButton: forwardMouse(event, vtkCommand::MiddleButtonPressEvent); break;
    case Qt::RightButton: forwardMouse(event, vtkCommand::RightButtonPressEvent); break;
    default: break;
  }
}

void VtkView::mouseReleaseEvent(QMouseEvent* event) {
  switch (event->button()) {
    case Qt::LeftButton:
      forwardMouse(event, vtkCommand::LeftButtonReleaseEvent);
      if (!dragged_) Q_EMIT clicked(event->position().toPoint());
      break;
    case Qt::MiddleButton: forwardMouse(event, vtkCommand::MiddleButtonReleaseEvent); break;
    case Qt::RightButton: forwardMouse(event, vtkCommand::RightButtonReleaseEvent); break;
    default: break;
  }
}

void VtkView::mouseMoveEvent(QMouseEvent* event) {
  if (event->buttons() != Qt::NoButton && !dragged_ &&
      (event->position().toPoint() - press_position_).manhattanLength() > 3) {
    dragged_ = true;
    Q_EMIT cameraMoved();
  }
  forwardMouse(event, vtkCommand::MouseMoveEvent);
}

void VtkView::wheelEvent(QWheelEvent* event) {
  const double ratio = devicePixelRatioF();
  const QPointF p = event->position();
  interactor_->SetEventInformation(static_cast<int>(p.x() * ratio),
                                   static_cast<int>((height() - p.y() - 1) * ratio));
  const int delta = event->angleDelta().y();
  if (delta != 0) Q_EMIT cameraMoved();
  if (delta > 0) interactor_->InvokeEvent(vtkCommand::MouseWheelForwardEvent, event);
  if (delta < 0) interactor_->InvokeEvent(vtkCommand::MouseWheelBackwardEvent, event);
  event->accept();
}

}  // namespace synergy
