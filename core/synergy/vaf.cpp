#include "synergy/vaf.h"

#include <stdexcept>

namespace synergy {

double weighted_vaf(const std::vector<Eigen::MatrixXd>& data,
                    const std::vector<Eigen::MatrixXd>& model, const Eigen::VectorXd& weights) {
  if (data.size() != model.size())
    throw std::invalid_argument("vaf: expected as many model trials as data trials (" + std::to_string(data.size()) +
                                "), found " + std::to_string(model.size()));
  double err = 0, var = 0;
  for (size_t s = 0; s < data.size(); ++s) {
    const Eigen::MatrixXd& x = data[s];
    if (x.rows() != model[s].rows() || x.cols() != model[s].cols() || x.cols() != weights.size())
      throw std::invalid_argument("vaf: expected trial " + std::to_string(s) + "'s model of " + std::to_string(x.rows()) +
                                  " x " + std::to_string(x.cols()) + " (the data's) and " + std::to_string(x.cols()) +
                                  " weights, found " + std::to_string(model[s].rows()) + " x " +
                                  std::to_string(model[s].cols()) + " and " + std::to_string(weights.size()) + " weights");
    const Eigen::RowVectorXd mean = x.colwise().mean();
    const Eigen::RowVectorXd w2 = weights.array().square().matrix().transpose();
    err += ((x - model[s]).array().square().rowwise() * w2.array()).sum();
    var += ((x.rowwise() - mean).array().square().rowwise() * w2.array()).sum();
  }
  return var > 0 ? 1.0 - err / var : (err == 0 ? 1.0 : 0.0);
}

double vaf(const std::vector<Eigen::MatrixXd>& data, const std::vector<Eigen::MatrixXd>& model) {
  if (data.empty()) return 1.0;
  return weighted_vaf(data, model, Eigen::VectorXd::Ones(data[0].cols()));
}

std::vector<Eigen::MatrixXd> remove_means(const std::vector<Eigen::MatrixXd>& trials) {
  std::vector<Eigen::MatrixXd> out;
  out.reserve(trials.size());
  for (const auto& t : trials) out.push_back(t.rowwise() - t.colwise().mean());
  return out;
}

}  // namespace synergy
