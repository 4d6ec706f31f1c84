#include "about_panel.h"

#include <vtkVersion.h>

#include <Eigen/Core>
#include <QLabel>
#include <QVBoxLayout>
#include <opencv2/core/version.hpp>

#include "synergy_version.h"

namespace synergy {

QStringList library_versions() {
  return {QStringLiteral("Synergy Studio %1").arg(SYNERGY_VERSION),
          QStringLiteral("Qt %1").arg(qVersion()),
          QStringLiteral("VTK %1").arg(vtkVersion::GetVTKVersion()),
          QStringLiteral("OpenCV %1").arg(CV_VERSION),
          QStringLiteral("Eigen %1.%2.%3")
              .arg(EIGEN_WORLD_VERSION)
              .arg(EIGEN_MAJOR_VERSION)
              .arg(EIGEN_MINOR_VERSION)};
}

QString licence_text() {
  return QStringLiteral(
      "<p>Copyright \u00a9 2026 The Synergy Studio developers. The code is licensed under the "
      "<a href=\"https://spdx.org/licenses/BSD-3-Clause.html\">BSD 3-Clause License</a> (BSD-3-Clause).</p>"
      "<p>The bundled model is computed from motion capture and carries its licence, "
      "<a href=\"https://creativecommons.org/licenses/by-nc/4.0/\">CC BY-NC 4.0</a> "
      "(non-commercial use, with attribution): Motion data: Bandai Namco Research Motion Dataset, "
      "Bandai Namco Research Inc., CC BY-NC 4.0.</p>");
}

AboutPanel::AboutPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* title = new QLabel(QStringLiteral("<h2>Synergy Studio</h2>"
                                          "<p>Self-organized character animation from synergies "
                                          "learned from motion capture.</p>"),
                           this);
  title->setWordWrap(true);
  layout->addWidget(title);
  auto* versions = new QLabel(library_versions().join(QStringLiteral("<br>")), this);
  versions->setObjectName(QStringLiteral("versions"));
  layout->addWidget(versions);
  auto* licence = new QLabel(licence_text(), this);
  licence->setObjectName(QStringLiteral("licence"));
  licence->setWordWrap(true);
  licence->setOpenExternalLinks(true);
  licence->setTextInteractionFlags(Qt::TextBrowserInteraction);
  layout->addWidget(licence);
  layout->addStretch(1);
}

}  // namespace synergy
