#include "phase_portrait.h"

#include <QPainter>
#include <QPainterPath>
#include <QTextStream>
#include <cmath>

namespace synergy {

namespace {
constexpr size_t kHistory = 240;  // states kept per oscillator (two seconds at 120 Hz)
}

class PortraitCanvas : public QWidget {
 public:
  explicit PortraitCanvas(PhasePortraitPanel* panel) : QWidget(panel), panel_(panel) {
    setMinimumSize(300, 110);
  }

 protected:
  void paintEvent(QPaintEvent*) override {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    p.fillRect(rect(), palette().base());
    const int w = width() / 3;
    for (int j = 0; j < 3; ++j) drawOne(p, QRect(j * w, 0, w, height()).adjusted(6, 18, -6, -6), j);
    p.setPen(palette().text().color());
    if (!panel_->avatar_.isEmpty()) p.drawText(QRect(0, 0, width(), 16), Qt::AlignRight, panel_->avatar_);
  }

 private:
  void drawOne(QPainter& p, const QRect& box, int j) {
    const double half = 1.45;  // normalised units shown either side of 0
    const double scale = std::min(box.width(), box.height()) / (2 * half);
    const QPointF c = box.center();
    auto map = [&](const Eigen::Vector2d& v) { return QPointF(c.x() + v.x() * scale, c.y() - v.y() * scale); };
    p.setPen(QPen(QColor(200, 200, 200), 1));
    p.drawLine(QPointF(c.x() - half * scale, c.y()), QPointF(c.x() + half * scale, c.y()));
    p.drawLine(QPointF(c.x(), c.y() - half * scale), QPointF(c.x(), c.y() + half * scale));
    p.setPen(palette().text().color());
    p.drawText(QRect(box.left(), box.top() - 16, box.width(), 16), Qt::AlignLeft,
               QStringLiteral("Oc%1  (y, y'/ω0)").arg(j + 1));
    const auto& maps = panel_->data_.maps;
    if (maps && j < static_cast<int>(maps->size())) {
      const PhaseMaps& m = (*maps)[static_cast<size_t>(j)];
      QPainterPath cycle;
      for (int l = 0; l <= m.cycle_samples(); ++l) {
        const QPointF q = map(m.cycle_input(l % m.cycle_samples()));
        if (l == 0) cycle.moveTo(q); else cycle.lineTo(q);
      }
      p.setPen(QPen(QColor(120, 120, 120), 1.5, Qt::DashLine));
      p.drawPath(cycle);
    }
    const auto& h = panel_->history_[static_cast<size_t>(j)];
    if (h.empty()) return;
    const QColor colour = j == 0 ? QColor(31, 119, 180) : j == 1 ? QColor(214, 39, 40) : QColor(44, 160, 44);
    QPainterPath trail;
    for (size_t k = 0; k < h.size(); ++k) {
      const QPointF q = map(h[k]);
      if (k == 0) trail.moveTo(q); else trail.lineTo(q);
    }
    p.setPen(QPen(colour, 1.5));
    p.drawPath(trail);
    p.setBrush(colour);
    p.drawEllipse(map(h.back()), 4, 4);
    p.setBrush(Qt::NoBrush);
  }

  PhasePortraitPanel* panel_;
};

PhasePortraitPanel::PhasePortraitPanel(QWidget* parent) : PlotPanel(tr("Oscillators"), parent) {
  canvas_ = new PortraitCanvas(this);
  setCanvas(canvas_);
}

void PhasePortraitPanel::setModel(const ModelData& data) {
  data_ = data;
  clearHistory();
}

void PhasePortraitPanel::setAvatarLabel(const QString& label) {
  avatar_ = label;
  canvas_->update();
}

void PhasePortraitPanel::clearHistory() {
  for (auto& h : history_) h.clear();
  canvas_->update();
}

void PhasePortraitPanel::pushStates(const Triple& states, const std::array<double, 3>& omega0) {
  for (size_t j = 0; j < 3; ++j) {
    Eigen::Vector2d v(states[j].y, omega0[j] > 0 ? states[j].v / omega0[j] : 0.0);
    if (data_.maps && j < data_.maps->size()) v = (*data_.maps)[j].normalise(states[j], omega0[j]);
    if (!std::isfinite(v.x()) || !std::isfinite(v.y())) continue;
    history_[j].push_back(v);
    while (history_[j].size() > kHistory) history_[j].pop_front();
  }
  if (isVisible()) canvas_->update();
}

QString PhasePortraitPanel::csv() const {
  if (history_[0].empty()) return {};
  QString text;
  QTextStream out(&text);
  out << "sample,y1,v1,y2,v2,y3,v3\n";
  const size_t n = std::min({history_[0].size(), history_[1].size(), history_[2].size()});
  for (size_t k = 0; k < n; ++k) {
    out << k;
    for (size_t j = 0; j < 3; ++j) {
      const Eigen::Vector2d& v = history_[j][history_[j].size() - n + k];
      out << ',' << QString::number(v.x(), 'g', 8) << ',' << QString::number(v.y(), 'g', 8);
    }
    out << '\n';
  }
  return text;
}

}  // namespace synergy
