// Uniform grid for neighbour search on the floor: cells at least the search radius wide, so the
// neighbours of a point are in its cell and the 8 around it. Built by a counting sort (O(N), no
// allocation once the arrays have grown to the crowd's size and extent); avatars within a cell
// keep index order, so every query visits its neighbours in a fixed order (deterministic sums).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace synergy {

class UniformGrid {
 public:
  // Sorts `positions` (metres) into cells at least `radius_m` wide. The cell grows when the
  // crowd's extent would need more than 4 cells per point (very sparse crowds), which keeps
  // memory O(N) and queries correct (a cell only has to be >= the radius).
  void build(const std::vector<Eigen::Vector2d>& positions, double radius_m);

  // Calls f(j) for every point j != i within `radius_m` (<= the build radius) of point i, in
  // cell order and index order within a cell.
  template <class F>
  void for_each_neighbour(int i, double radius_m, F&& f) const {
    for_each_neighbour_sorted(i, radius_m, [&](int j, int) { f(j); });
  }

  // The same, calling f(j, k) with k the neighbour's place in cell order (order()[k] == j), so
  // that data kept in that order (sorted_position(k), a caller's own copies) is read sequentially.
  template <class F>
  void for_each_neighbour_sorted(int i, double radius_m, F&& f) const {
    const Eigen::Vector2d p = (*positions_)[static_cast<size_t>(i)];
    const int cx = cell_x(p.x()), cy = cell_y(p.y());
    const double r2 = radius_m * radius_m;
    for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny_ - 1); ++y) {
      const int row = y * nx_;
      // The up-to-three cells of a row are contiguous in cell order: one scan.
      const int k0 = start_[static_cast<size_t>(row + std::max(cx - 1, 0))];
      const int k1 = start_[static_cast<size_t>(row + std::min(cx + 1, nx_ - 1)) + 1];
      for (int k = k0; k < k1; ++k) {
        const int j = order_[static_cast<size_t>(k)];
        if (j != i && (sorted_[static_cast<size_t>(k)] - p).squaredNorm() <= r2) f(j, k);
      }
    }
  }

  // Point indices in cell order, and their positions in that order.
  const std::vector<int>& order() const { return order_; }
  const Eigen::Vector2d& sorted_position(int k) const { return sorted_[static_cast<size_t>(k)]; }

  double cell_m() const { return cell_; }
  int cells() const { return nx_ * ny_; }

 private:
  int cell_x(double x) const { return std::clamp(static_cast<int>((x - x0_) / cell_), 0, nx_ - 1); }
  int cell_y(double y) const { return std::clamp(static_cast<int>((y - y0_) / cell_), 0, ny_ - 1); }

  const std::vector<Eigen::Vector2d>* positions_ = nullptr;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<int> start_;  // cells + 1 offsets into order_
  std::vector<int> order_;  // point indices sorted by cell
  std::vector<Eigen::Vector2d> sorted_;  // their positions in that order (a sequential scan)
  std::vector<int> cell_of_;
};

// Reference: every j != i within radius of i, in index order (for tests).
std::vector<int> brute_force_neighbours(const std::vector<Eigen::Vector2d>& positions, int i, double radius_m);

}  // namespace synergy
