#include "crowd/grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include "util/error.h"

namespace synergy {

void UniformGrid::build(const std::vector<Eigen::Vector2d>& positions, double radius_m) {
  if (!(radius_m > 0)) throw std::invalid_argument("UniformGrid: expected a radius > 0 m, found " + number_text(radius_m));
  positions_ = &positions;
  const int n = static_cast<int>(positions.size());
  double x1 = 0, y1 = 0;
  x0_ = y0_ = 0;
  if (n > 0) {
    x0_ = x1 = positions[0].x();
    y0_ = y1 = positions[0].y();
    for (const auto& p : positions) {
      x0_ = std::min(x0_, p.x()), x1 = std::max(x1, p.x());
      y0_ = std::min(y0_, p.y()), y1 = std::max(y1, p.y());
    }
  }
  cell_ = radius_m;
  const double max_cells = 4.0 * std::max(n, 1) + 16;
  auto count = [&](double c) { return (std::floor((x1 - x0_) / c) + 1) * (std::floor((y1 - y0_) / c) + 1); };
  while (count(cell_) > max_cells) cell_ *= 1.5;
  nx_ = static_cast<int>(std::floor((x1 - x0_) / cell_)) + 1;
  ny_ = static_cast<int>(std::floor((y1 - y0_) / cell_)) + 1;
  const size_t cells = static_cast<size_t>(nx_) * static_cast<size_t>(ny_);
  start_.assign(cells + 1, 0);
  cell_of_.resize(static_cast<size_t>(n));
  order_.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int c = cell_y(positions[i].y()) * nx_ + cell_x(positions[i].x());
    cell_of_[static_cast<size_t>(i)] = c;
    ++start_[static_cast<size_t>(c) + 1];
  }
  for (size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
  // Stable placement: points fill their cell in index order (start_ is used as the cursor and
  // then restored by shifting).
  for (int i = 0; i < n; ++i) order_[static_cast<size_t>(start_[static_cast<size_t>(cell_of_[i])]++)] = i;
  for (size_t c = cells; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
  sorted_.resize(static_cast<size_t>(n));
  for (size_t k = 0; k < static_cast<size_t>(n); ++k) sorted_[k] = positions[static_cast<size_t>(order_[k])];
}

std::vector<int> brute_force_neighbours(const std::vector<Eigen::Vector2d>& positions, int i, double radius_m) {
  std::vector<int> out;
  for (int j = 0; j < static_cast<int>(positions.size()); ++j)
    if (j != i && (positions[j] - positions[i]).squaredNorm() <= radius_m * radius_m) out.push_back(j);
  return out;
}

}  // namespace synergy
