// A panel naming the program, its version, the libraries it was built with and the licences.
#pragma once

#include <QWidget>

namespace synergy {

// Text lines "Synergy Studio 0.1.0", "Qt 6.4.2", "VTK 9.1.0", "OpenCV 4.6.0", "Eigen 3.4.0".
QStringList library_versions();

// The licences, as LICENSE, .reuse/dep5 and the package's copyright file give them: the code's
// (BSD-3-Clause, with its copyright holder) and the bundled model's (CC BY-NC 4.0, with the
// motion data's attribution). Rich text.
QString licence_text();

class AboutPanel : public QWidget {
  Q_OBJECT
 public:
  explicit AboutPanel(QWidget* parent = nullptr);
};

}  // namespace synergy
