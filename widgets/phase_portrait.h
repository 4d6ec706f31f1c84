// Live phase portraits (y against y'/omega0, normalised by the cycle amplitude) of the three
// oscillators of one avatar, with their limit cycle drawn: the state should circle on it, and
// return to it after a perturbation (paper section 3.1, Figure 3).
#pragma once

#include <array>
#include <deque>

#include "drive/oscillator.h"
#include "plot_panel.h"
#include "render/model_data.h"

namespace synergy {

class PortraitCanvas;

class PhasePortraitPanel : public PlotPanel {
  Q_OBJECT
 public:
  explicit PhasePortraitPanel(QWidget* parent = nullptr);
  void setModel(const ModelData& data);
  // One new state of the selected avatar's oscillators, each with the omega0 it runs at.
  void pushStates(const Triple& states, const std::array<double, 3>& omega0);
  void clearHistory();
  // Recent normalised states of oscillator j, oldest first.
  const std::deque<Eigen::Vector2d>& history(int j) const { return history_[static_cast<size_t>(j)]; }
  QString csv() const override;
  void setAvatarLabel(const QString& label);
  QString avatarLabel() const { return avatar_; }  // whose oscillators are shown

 private:
  friend class PortraitCanvas;
  ModelData data_;
  std::array<std::deque<Eigen::Vector2d>, 3> history_;
  PortraitCanvas* canvas_;
  QString avatar_;
};

}  // namespace synergy
