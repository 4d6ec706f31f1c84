#include "live_recorder.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "render/video_export.h"
#include "scene_driver.h"
#include "vtk_view.h"

namespace synergy {

LiveRecorder::LiveRecorder(SceneDriver* driver, VtkView* view, QObject* parent)
    : QObject(parent), driver_(driver), view_(view) {
  connect(driver_, &SceneDriver::stepped, this, &LiveRecorder::onStepped);
}

LiveRecorder::~LiveRecorder() { stop(); }

bool LiveRecorder::start(const QString& path, double fps, const QString& codec, QString* error) {
  stop();
  auto fail = [&](const QString& why) {
    if (error) *error = QStringLiteral("%1: %2").arg(path, why);
    return false;
  };
  if (!driver_->simulation()) return fail(QStringLiteral("no scene is running"));
  if (!(fps >= 1 && fps <= 240)) return fail(QStringLiteral("frame rate must be within 1..240"));
  if (codec.size() != 4) return fail(QStringLiteral("codec must be a FourCC of 4 characters"));
  const QImage probe = view_->grabFramebuffer();
  size_ = QSize(probe.width() & ~1, probe.height() & ~1);
  if (size_.width() < 16 || size_.height() < 16) return fail(QStringLiteral("the 3D view is too small to record"));
  const QFileInfo info(path);
  temp_ = info.dir().filePath(QStringLiteral(".") + info.completeBaseName() + QStringLiteral(".partial.") + info.suffix());
  const QByteArray c = codec.toLatin1();
  auto writer = std::make_unique<cv::VideoWriter>();
  if (!writer->open(temp_.toStdString(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc(c[0], c[1], c[2], c[3]), fps,
                    cv::Size(size_.width(), size_.height()))) {
    QFile::remove(temp_);
    return fail(QStringLiteral("cannot open a video writer for codec \"%1\"").arg(codec));
  }
  writer_ = std::move(writer);
  path_ = path;
  fps_ = fps;
  frames_ = 0;
  next_s_ = driver_->simulation()->time_s();
  return true;
}

int LiveRecorder::stop() {
  if (!writer_) return 0;
  writer_->release();
  writer_.reset();
  const int written = frames_;
  if (written == 0) {
    QFile::remove(temp_);
    return 0;
  }
  // A write that failed (full disk) leaves a file that does not play back: removed, never kept.
  const std::string broken = check_video_file(temp_.toStdString(), written);
  if (!broken.empty()) {
    QFile::remove(temp_);
    Q_EMIT failed(QStringLiteral("%1: the recording could not be written (%2; disk full?); no file was kept")
                      .arg(path_, QString::fromStdString(broken)));
    return 0;
  }
  // rename(2) replaces an older file at once: there is always the old or the new one.
  std::error_code ec;
  std::filesystem::rename(temp_.toStdString(), path_.toStdString(), ec);
  if (ec)
    Q_EMIT failed(QStringLiteral("%1: cannot move the recording into place (kept as %2): %3")
                      .arg(path_, temp_, QString::fromStdString(ec.message())));
  return written;
}

void LiveRecorder::onStepped() {
  const Simulation* sim = driver_->simulation();
  if (!writer_ || !sim || sim->time_s() < next_s_) return;
  QImage image = view_->grabFramebuffer().convertToFormat(QImage::Format_RGB888);
  if (image.size() != size_) image = image.scaled(size_, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
  const cv::Mat rgb(image.height(), image.width(), CV_8UC3, image.bits(), static_cast<size_t>(image.bytesPerLine()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  // One frame per 1/fps of simulated time; if a tick covered several, the frame repeats so the
  // video's clock stays the simulation's.
  while (sim->time_s() >= next_s_) {
    writer_->write(bgr);
    ++frames_;
    next_s_ += 1.0 / fps_;
  }
}

}  // namespace synergy
