// Records the live 3D view while the scene runs — with every slider change the person makes —
// into a video file. Frames are taken at fixed steps of SIMULATED time (1/fps each), not of the
// wall clock, so the video plays smoothly at its frame rate however fast the machine rendered.
// The file is written under a temporary name and renamed by stop(); stop() also finalises the
// container, so the file plays even after an error mid-recording.
#pragma once

#include <QObject>
#include <QSize>
#include <QString>
#include <memory>

namespace cv {
class VideoWriter;
}

namespace synergy {

class SceneDriver;
class VtkView;

class LiveRecorder : public QObject {
  Q_OBJECT
 public:
  LiveRecorder(SceneDriver* driver, VtkView* view, QObject* parent = nullptr);
  ~LiveRecorder() override;

  // Starts recording the view at its current size (made even). Returns false and sets `error`
  // (naming the file) when the writer cannot be opened.
  bool start(const QString& path, double fps, const QString& codec, QString* error);
  // Finishes the file. Returns the frames written (0: nothing was kept, no file left). A file
  // that does not play back (a write failed) is removed: failed() says so and stop() returns 0.
  int stop();
  bool recording() const { return writer_ != nullptr; }
  int frames() const { return frames_; }
  QString path() const { return path_; }

 Q_SIGNALS:
  void failed(const QString& message);

 private:
  void onStepped();

  SceneDriver* driver_;
  VtkView* view_;
  std::unique_ptr<cv::VideoWriter> writer_;
  QString path_, temp_;
  QSize size_;
  double fps_ = 30;
  double next_s_ = 0;
  int frames_ = 0;
};

}  // namespace synergy
