#include "synergy/baselines.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <stdexcept>

#include "synergy/vaf.h"

namespace synergy {

namespace {

// Rows: one mean-free series per (trial, signal); columns: samples.
Eigen::MatrixXd series_matrix(const std::vector<Eigen::MatrixXd>& trials) {
  if (trials.empty()) throw std::invalid_argument("baselines: expected one trial or more, found none");
  const std::vector<Eigen::MatrixXd> x = remove_means(trials);
  const Eigen::Index n = x[0].rows(), I = x[0].cols();
  Eigen::MatrixXd m(static_cast<Eigen::Index>(x.size()) * I, n);
  for (size_t s = 0; s < x.size(); ++s) {
    if (x[s].rows() != n || x[s].cols() != I)
      throw std::invalid_argument("baselines: expected every trial " + std::to_string(n) + " x " + std::to_string(I) +
                                  " (the first one's shape), found trial " + std::to_string(s) + " " +
                                  std::to_string(x[s].rows()) + " x " + std::to_string(x[s].cols()));
    m.middleRows(static_cast<Eigen::Index>(s) * I, I) = x[s].transpose();
  }
  return m;
}

double vaf_of(const Eigen::MatrixXd& m, const Eigen::MatrixXd& model) {
  const double total = m.squaredNorm();
  return total > 0 ? 1.0 - (m - model).squaredNorm() / total : 1.0;
}

}  // namespace

std::vector<double> pca_vaf(const std::vector<Eigen::MatrixXd>& trials, int max_components) {
  const Eigen::MatrixXd m = series_matrix(trials);
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(m);
  const Eigen::VectorXd sv2 = svd.singularValues().array().square();
  const double total = sv2.sum();
  std::vector<double> out;
  double kept = 0;
  for (int k = 0; k < max_components; ++k) {
    if (k < sv2.size()) kept += sv2(k);
    out.push_back(total > 0 ? kept / total : 1.0);
  }
  return out;
}

std::vector<double> ica_vaf(const std::vector<Eigen::MatrixXd>& trials, int max_components,
                            unsigned seed) {
  const Eigen::MatrixXd m = series_matrix(trials);
  const Eigen::Index n = m.cols();
  // Whitening over samples: the components are time courses (rows of Z, n samples each).
  const Eigen::MatrixXd cov = m.transpose() * m / static_cast<double>(m.rows());  // n x n
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
  // At least 8 components are estimated, so that the k-component result does not depend on
  // how many were asked for.
  const int d = static_cast<int>(std::min<Eigen::Index>(std::max(max_components, 8), n));
  // Largest eigenvalues are last.
  const Eigen::MatrixXd E = es.eigenvectors().rightCols(d);  // n x d
  // Principal time courses, scaled to unit variance over samples: Zw = sqrt(n) E^T (d x n).
  const Eigen::MatrixXd Zw = std::sqrt(static_cast<double>(n)) * E.transpose();
  // Symmetric FastICA over the n samples of the d whitened signals.
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  Eigen::MatrixXd W(d, d);
  for (int i = 0; i < d; ++i)
    for (int j = 0; j < d; ++j) W(i, j) = g(rng);
  auto orthonormalise = [](Eigen::MatrixXd& w) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(w, Eigen::ComputeFullU | Eigen::ComputeFullV);
    w = svd.matrixU() * svd.matrixV().transpose();
  };
  orthonormalise(W);
  for (int it = 0; it < 500; ++it) {
    const Eigen::MatrixXd Y = W * Zw;  // d x n
    const Eigen::MatrixXd G = Y.array().tanh().matrix();
    const Eigen::VectorXd Gp = (1.0 - Y.array().tanh().square()).matrix().rowwise().mean();
    Eigen::MatrixXd Wn = G * Zw.transpose() / static_cast<double>(n) - Gp.asDiagonal() * W;
    orthonormalise(Wn);
    const double change = ((Wn * W.transpose()).diagonal().cwiseAbs().array() - 1.0).abs().maxCoeff();
    W = Wn;
    if (change < 1e-10) break;
  }
  const Eigen::MatrixXd Z = W * Zw;  // independent time courses, d x n
  // Each component's share of the data's energy: its least-squares mixing column's norm.
  const Eigen::MatrixXd A = m * Z.transpose() / static_cast<double>(n);  // Z has unit variance
  std::vector<int> order(static_cast<size_t>(d));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return A.col(a).squaredNorm() > A.col(b).squaredNorm(); });
  std::vector<double> out;
  for (int k = 1; k <= max_components; ++k) {
    if (k > d) {
      out.push_back(out.empty() ? 0.0 : out.back());
      continue;
    }
    Eigen::MatrixXd Zk(k, n);
    for (int c = 0; c < k; ++c) Zk.row(c) = Z.row(order[c]);
    const Eigen::MatrixXd coef =
        (Zk * Zk.transpose()).ldlt().solve(Zk * m.transpose()).transpose();  // rows x k
    out.push_back(vaf_of(m, coef * Zk));
  }
  return out;
}

std::vector<double> fourier_vaf(const std::vector<Eigen::MatrixXd>& trials, int max_components) {
  const Eigen::MatrixXd m = series_matrix(trials);
  const Eigen::Index n = m.cols();
  std::vector<double> out;
  Eigen::MatrixXd model = Eigen::MatrixXd::Zero(m.rows(), n);
  for (int h = 1; h <= max_components; ++h) {
    if (2 * h <= n) {
      Eigen::VectorXd c(n), s(n);
      for (Eigen::Index t = 0; t < n; ++t) {
        const double a = 2 * std::numbers::pi * h * static_cast<double>(t) / static_cast<double>(n);
        c(t) = std::cos(a);
        s(t) = std::sin(a);
      }
      // Harmonics are orthogonal over a full period; the Nyquist term has no sine.
      const double cn = c.squaredNorm(), sn = s.squaredNorm();
      model += (m * c / cn) * c.transpose();
      if (sn > 1e-9) model += (m * s / sn) * s.transpose();
    }
    out.push_back(vaf_of(m, model));
  }
  return out;
}

}  // namespace synergy
