#include "drive/phase_map.h"

#include <libsvm/svm.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "util/fast_math.h"
#include "util/worker_pool.h"

namespace synergy {

namespace {

constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr int kRadiusTable = 256;
// Storage of the tabulated evaluator: 16-bit integers, times a scale per signal (quantisation
// below 1e-4 of the source's SD; docs/drive.md). A crowd's lookups read 12 KB of float table
// per avatar step at random phases; this halves it.
using TableValue = std::int16_t;
constexpr double kTableSteps = 32767;

void quiet(const char*) {}

// What predict_table reads: the first radius row of both direction nodes, how many radius rows,
// and the rows' weights (values and derivatives of both nodes).
struct TableLookup {
  const TableValue* a0 = nullptr;
  const TableValue* b0 = nullptr;
  int np = 0;
  float wa[4] = {}, wb[4] = {}, wda[4] = {}, wdb[4] = {};
};

// Value of the periodic signal `x` (N samples over one cycle) at phase u (cycles), through its
// Fourier series (exact for the band-limited signal).
class Fourier {
 public:
  explicit Fourier(const Eigen::VectorXd& x) : n_(static_cast<int>(x.size())) {
    const int k = n_ / 2;
    a_.resize(k + 1);
    b_.resize(k + 1);
    for (int h = 0; h <= k; ++h) {
      double a = 0, b = 0;
      for (int t = 0; t < n_; ++t) {
        a += x(t) * std::cos(kTwoPi * h * t / n_);
        b += x(t) * std::sin(kTwoPi * h * t / n_);
      }
      const double w = (h == 0 || 2 * h == n_) ? 1.0 / n_ : 2.0 / n_;
      a_(h) = a * w;
      b_(h) = b * w;
    }
  }
  double at(double u) const {
    double v = a_(0);
    for (Eigen::Index h = 1; h < a_.size(); ++h)
      v += a_(h) * std::cos(kTwoPi * h * u) + b_(h) * std::sin(kTwoPi * h * u);
    return v;
  }

 private:
  int n_;
  Eigen::VectorXd a_, b_;
};

}  // namespace

struct PhaseMaps::Impl {
  VdpParams osc;
  double amplitude = 0, gamma = 0, source_sd = 1;
  double r_min = 1, r_max = 1;  // trained annulus, relative to the cycle's radius
  std::vector<double> radius_table;  // the cycle's radius at kRadiusTable directions
  int m = 0, signals = 0;
  std::vector<Eigen::Vector2d> cycle;   // the M normalised states of the stationary cycle
  std::vector<Eigen::Vector2d> between;  // the states halfway (in time) between them
  Eigen::MatrixXd between_targets;       // M x I, their targets
  std::vector<Eigen::Vector2d> inputs;  // all training inputs (radii x M)
  Eigen::MatrixXd targets;              // M x I (unit-radius cycle)
  std::vector<svm_node> nodes;          // 3 per input; libsvm keeps pointers into these
  std::vector<svm_node*> rows;
  std::vector<svm_model*> models;
  Eigen::MatrixXd coef;                 // inputs x I: dual coefficients of every map
  Eigen::MatrixXd coef_rows;            // I x inputs: the same, one contiguous column per input
  Eigen::VectorXd rho;                  // I
  // Tabulated evaluator: for direction node k (of tp) and radius node l (of tr), the I values
  // and then the I derivatives along the direction (times the node spacing) at
  // table[(k * tr + l) * 2 I].
  int tp = 0, tr = 0;
  std::vector<TableValue> table;
  std::vector<float> table_scale;  // I: a stored value times its signal's scale
  TableLookup lookup(const Eigen::Vector2d& input) const;
  void sum(const TableLookup& q, double* out) const;

  // Direction of x as a fraction of the turn from -pi, and the cycle's radius there. The
  // polynomial arctangent (util/fast_math.h, 2e-8 rad: 2e-6 of a direction interval of a
  // 512-direction table) is three oscillators' worth of std::atan2 cheaper per avatar step.
  double turn_fraction(const Eigen::Vector2d& x) const {
    return (fast_atan2(x.y(), x.x()) + std::numbers::pi) / kTwoPi;
  }
  double cycle_radius(double fraction) const {
    const double a = (fraction - std::floor(fraction)) * kRadiusTable;  // any fraction, wrapped
    const int k = static_cast<int>(a) % kRadiusTable;
    const double u = a - std::floor(a);
    return (1 - u) * radius_table[static_cast<size_t>(k)] + u * radius_table[static_cast<size_t>((k + 1) % kRadiusTable)];
  }
  // The input at direction `fraction` and relative radius c.
  Eigen::Vector2d at(double fraction, double c) const {
    const double a = -std::numbers::pi + kTwoPi * fraction;
    return c * cycle_radius(fraction) * Eigen::Vector2d(std::cos(a), std::sin(a));
  }

  ~Impl() {
    for (svm_model* m : models) svm_free_and_destroy_model(&m);
  }
};

PhaseMaps::PhaseMaps(const Eigen::VectorXd& source, const Eigen::VectorXd& delays,
                     const VdpParams& osc, const PhaseMapOptions& o)
    : impl_(std::make_unique<Impl>()) {
  if (source.size() < 8 || !source.allFinite())
    throw std::invalid_argument("PhaseMaps: expected a finite source of 8 samples or more, found " +
                                std::to_string(source.size()) + " samples" + (source.allFinite() ? "" : ", not all finite"));
  if (delays.size() < 1 || !delays.allFinite())
    throw std::invalid_argument("PhaseMaps: expected one finite delay or more, found " + std::to_string(delays.size()) +
                                " delays" + (delays.allFinite() ? "" : ", not all finite"));
  if (o.samples < 8 || o.radii.empty())
    throw std::invalid_argument("PhaseMaps: expected 8 training samples per cycle or more and one radius or more, found " +
                                std::to_string(o.samples) + " samples and " + std::to_string(o.radii.size()) + " radii");
  Impl& d = *impl_;
  d.osc = osc;
  d.m = o.samples;
  d.signals = static_cast<int>(delays.size());

  // One stationary cycle, sampled equidistantly in time from the upward zero crossing.
  const LimitCycle cyc = limit_cycle(osc);
  d.amplitude = cyc.amplitude;
  const int sub = 20;
  const double h = cyc.period_s / (d.m * sub);
  OscState s{cyc.amplitude, 0};
  for (int n = 0; n < 5 * d.m * sub; ++n) s = step_vdp(s, osc, h);  // settle further
  for (int n = 0; n < 4 * d.m * sub; ++n) {
    const OscState next = step_vdp(s, osc, h);
    if (s.y < 0 && next.y >= 0) {
      s = step_vdp(s, osc, h * (-s.y) / (next.y - s.y));
      break;
    }
    s = next;
  }
  // Training states at t_l = l T / M; validation states halfway between them.
  std::vector<Eigen::Vector2d>& cycle = d.cycle;
  for (int l = 0; l < d.m; ++l) {
    cycle.emplace_back(s.y / d.amplitude, s.v / (d.amplitude * osc.omega0));
    for (int n = 0; n < sub / 2; ++n) s = step_vdp(s, osc, h);
    d.between.emplace_back(s.y / d.amplitude, s.v / (d.amplitude * osc.omega0));
    for (int n = sub / 2; n < sub; ++n) s = step_vdp(s, osc, h);
  }

  // Targets: the delayed source at the cycle's phases (and halfway between them).
  const Fourier f(source);
  d.source_sd = std::sqrt((source.array() - source.mean()).square().mean());
  d.targets.resize(d.m, d.signals);
  d.between_targets.resize(d.m, d.signals);
  for (int i = 0; i < d.signals; ++i)
    for (int l = 0; l < d.m; ++l) {
      d.targets(l, i) = f.at(static_cast<double>(l) / d.m - delays(i));
      d.between_targets(l, i) = f.at((l + 0.5) / d.m - delays(i));
    }

  for (double r : o.radii)
    for (const auto& x : cycle) d.inputs.push_back(r * x);
  d.r_min = *std::min_element(o.radii.begin(), o.radii.end());
  d.r_max = *std::max_element(o.radii.begin(), o.radii.end());
  // The cycle's radius as a function of direction, by linear interpolation around the polygon.
  std::vector<std::pair<double, double>> polar;  // (angle, radius)
  for (const auto& x : cycle) polar.emplace_back(std::atan2(x.y(), x.x()), x.norm());
  std::sort(polar.begin(), polar.end());
  d.radius_table.resize(kRadiusTable);
  for (int t = 0; t < kRadiusTable; ++t) {
    const double a = -std::numbers::pi + kTwoPi * t / kRadiusTable;
    auto hi = std::lower_bound(polar.begin(), polar.end(), std::make_pair(a, -1.0));
    const auto& p1 = hi == polar.end() ? polar.front() : *hi;
    const auto& p0 = hi == polar.begin() ? polar.back() : *(hi - 1);
    double a0 = p0.first, a1 = p1.first;
    if (a1 < a0) a1 += kTwoPi;
    double aa = a;
    if (aa < a0) aa += kTwoPi;
    const double u = a1 > a0 ? (aa - a0) / (a1 - a0) : 0;
    d.radius_table[t] = (1 - u) * p0.second + u * p1.second;
  }
  const int p = static_cast<int>(d.inputs.size());
  d.nodes.resize(static_cast<size_t>(3 * p));
  d.rows.resize(static_cast<size_t>(p));
  for (int k = 0; k < p; ++k) {
    svm_node* n = &d.nodes[static_cast<size_t>(3 * k)];
    n[0] = {1, d.inputs[k].x()};
    n[1] = {2, d.inputs[k].y()};
    n[2] = {-1, 0};
    d.rows[k] = n;
  }
  const double sigma = o.sigma_spacings * kTwoPi / d.m;
  d.gamma = 1.0 / (2 * sigma * sigma);
  static std::once_flag silenced;  // libsvm's print function is one global for the process
  std::call_once(silenced, [] { svm_set_print_string_function(quiet); });
  d.coef = Eigen::MatrixXd::Zero(p, d.signals);
  d.rho.resize(d.signals);
  std::vector<svm_parameter> pars(static_cast<size_t>(d.signals));
  for (int i = 0; i < d.signals; ++i) {
    const double range = d.targets.col(i).maxCoeff() - d.targets.col(i).minCoeff();
    svm_parameter& par = pars[static_cast<size_t>(i)];
    par = svm_parameter{};
    par.svm_type = EPSILON_SVR;
    par.kernel_type = RBF;
    par.gamma = d.gamma;
    par.C = o.c_factor * std::max(range, 1e-9);
    par.p = o.epsilon_fraction * std::max(range, 1e-9);
    par.eps = o.tolerance;
    par.cache_size = 50;
    par.shrinking = 1;
    par.probability = 0;
    svm_problem prob{p, nullptr, d.rows.data()};
    if (const char* err = svm_check_parameter(&prob, &par)) throw std::runtime_error(std::string("libsvm: ") + err);
  }
  // The signals' SVRs are independent problems on the same inputs: several threads take the
  // next untrained signal until none is left (each model is the same whichever thread trains
  // it, so the maps do not depend on the thread count). libsvm's svm_train keeps no state of its
  // own between calls; the inputs are shared read-only, each thread has its own targets.
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int threads =
      std::clamp(o.threads > 0 ? o.threads : static_cast<int>(hw), 1, std::min(d.signals, 64));
  d.models.assign(static_cast<size_t>(d.signals), nullptr);
  std::vector<std::vector<double>> ys(static_cast<size_t>(threads),
                                      std::vector<double>(static_cast<size_t>(p)));
  std::atomic<int> next{0};
  const auto train = [&](std::vector<double>& y) noexcept {
    for (int i; (i = next.fetch_add(1)) < d.signals;) {
      for (int k = 0; k < p; ++k) y[static_cast<size_t>(k)] = d.targets(k % d.m, i);
      svm_problem prob{p, y.data(), d.rows.data()};
      d.models[static_cast<size_t>(i)] = svm_train(&prob, &pars[static_cast<size_t>(i)]);
    }
  };
  WorkerPool pool;
  try {
    pool.run(threads, [&](int t) { train(ys[static_cast<size_t>(t)]); });
  } catch (const std::system_error&) {  // no threads to be had (train itself cannot throw)
    train(ys[0]);                       // this one trains what is left
  }
  for (int i = 0; i < d.signals; ++i) {
    const svm_model* model = d.models[static_cast<size_t>(i)];
    if (!model)
      throw std::runtime_error("libsvm: expected a trained model for signal " + std::to_string(i) + " of " +
                               std::to_string(d.signals) + ", found none (svm_train failed)");
    // Dual coefficients by training index, for the shared-kernel evaluator.
    const int nsv = svm_get_nr_sv(model);
    std::vector<int> idx(static_cast<size_t>(nsv));
    svm_get_sv_indices(model, idx.data());
    for (int k = 0; k < nsv; ++k) d.coef(idx[k] - 1, i) += model->sv_coef[0][k];
    d.rho(i) = model->rho[0];
  }
  d.coef_rows = d.coef.transpose();

  // The table: predict at the nodes, and its derivative along the direction by a central
  // difference (step 1e-7 turns: truncation ~1e-14, rounding ~1e-9 of a unit source).
  if (o.table_phases < kRadiusTable || o.table_phases % kRadiusTable != 0 || o.table_radii < 2 || o.table_radii > 16)
    throw std::invalid_argument("PhaseMaps: expected table_phases a multiple of 256 and table_radii 2 .. 16, found " +
                                std::to_string(o.table_phases) + " and " + std::to_string(o.table_radii));
  d.tp = o.table_phases;
  d.tr = o.table_radii;
  const size_t I = static_cast<size_t>(d.signals);
  std::vector<double> exact(static_cast<size_t>(d.tp) * static_cast<size_t>(d.tr) * 2 * I, 0.0);
  Eigen::VectorXd v(d.signals), lo(d.signals), hi(d.signals);
  const double delta = 1e-7;
  for (int k = 0; k < d.tp; ++k)
    for (int l = 0; l < d.tr; ++l) {
      const double f = static_cast<double>(k) / d.tp;
      const double c = d.r_min + (d.r_max - d.r_min) * l / (d.tr - 1);
      predict(d.at(f, c), v);
      predict(d.at(f - delta, c), lo);
      predict(d.at(f + delta, c), hi);
      double* row =
          &exact[(static_cast<size_t>(k) * static_cast<size_t>(d.tr) + static_cast<size_t>(l)) * 2 *
                 I];
      const double scale = 1.0 / d.tp / (2 * delta);  // d/d(node index)
      for (size_t i = 0; i < I; ++i) {
        row[i] = v(static_cast<Eigen::Index>(i));
        row[I + i] = (hi(static_cast<Eigen::Index>(i)) - lo(static_cast<Eigen::Index>(i))) * scale;
      }
    }
  // Quantised: each signal's values and derivatives on one scale, the largest magnitude of
  // either at full range (a derivative is per node spacing, a few hundredths of the values,
  // and weighted by the small Hermite h10, h11).
  std::vector<double> largest(I, 0.0);
  for (size_t e = 0; e < exact.size(); ++e)
    largest[e % I] = std::max(largest[e % I], std::abs(exact[e]));
  d.table_scale.resize(I);
  for (size_t i = 0; i < I; ++i)
    d.table_scale[i] = static_cast<float>(largest[i] > 0 ? largest[i] / kTableSteps : 1.0);
  d.table.resize(exact.size());
  for (size_t e = 0; e < exact.size(); ++e) {
    const double q = std::round(exact[e] / static_cast<double>(d.table_scale[e % I]));
    d.table[e] = static_cast<TableValue>(std::clamp(q, -kTableSteps, kTableSteps));
  }
}

PhaseMaps::~PhaseMaps() = default;
PhaseMaps::PhaseMaps(PhaseMaps&&) noexcept = default;
PhaseMaps& PhaseMaps::operator=(PhaseMaps&&) noexcept = default;

int PhaseMaps::signal_count() const { return impl_->signals; }
double PhaseMaps::amplitude() const { return impl_->amplitude; }

Eigen::Vector2d PhaseMaps::normalise(const OscState& s, double omega0) const {
  return {s.y / impl_->amplitude, s.v / (impl_->amplitude * omega0)};
}

Eigen::Vector2d PhaseMaps::clamp(const Eigen::Vector2d& x) const {
  const Impl& d = *impl_;
  const double r = x.norm();
  if (!(r > 1e-12)) return d.cycle[0] * d.r_min;  // the origin has no phase; any will do
  // The cycle's radius in this direction (the normalised cycle is only nearly a circle).
  const double a = (std::atan2(x.y(), x.x()) + std::numbers::pi) / kTwoPi * kRadiusTable;
  const int k = static_cast<int>(a) % kRadiusTable;
  const double u = a - std::floor(a);
  const double rho = (1 - u) * d.radius_table[k] + u * d.radius_table[(k + 1) % kRadiusTable];
  const double c = std::clamp(r / rho, d.r_min, d.r_max);
  return c * rho == r ? x : Eigen::Vector2d(x * (c * rho / r));
}

double PhaseMaps::predict_libsvm(int signal, const Eigen::Vector2d& input) const {
  const Eigen::Vector2d x = clamp(input);
  const svm_node n[3] = {{1, x.x()}, {2, x.y()}, {-1, 0}};
  return svm_predict(impl_->models.at(static_cast<size_t>(signal)), n);
}

void PhaseMaps::predict(const Eigen::Vector2d& input, Eigen::Ref<Eigen::VectorXd> out) const {
  const Impl& d = *impl_;
  const Eigen::Vector2d x = clamp(input);
  out = -d.rho;
  // Kernel terms below exp(-25) (training points more than ~7 kernel widths away) are skipped:
  // with dual coefficients bounded by C, they change the result by less than 1e-9.
  constexpr double kCutoff = 25.0;
  for (size_t k = 0; k < d.inputs.size(); ++k) {
    const double q = d.gamma * (x - d.inputs[k]).squaredNorm();
    if (q > kCutoff) continue;
    out.noalias() += std::exp(-q) * d.coef_rows.col(static_cast<Eigen::Index>(k));
  }
}

namespace {

// Signals i0 .. i0 + W - 1 of predict_table: the weighted sum over the radius nodes of both
// direction nodes' values (a, b) and derivatives (a + I, b + I). W is fixed so that the
// compiler keeps the sums in vector registers.
template <int W>
[[gnu::always_inline]] inline void table_block(const TableValue* a0, const TableValue* b0,
                                               size_t stride, int I, int np, const float* wa,
                                               const float* wb, const float* wda, const float* wdb,
                                               const float* scale, int i0, double* out) {
  float acc[W] = {};
  for (int l = 0; l < np; ++l) {
    const TableValue* a = a0 + static_cast<size_t>(l) * stride + static_cast<size_t>(i0);
    const TableValue* b = b0 + static_cast<size_t>(l) * stride + static_cast<size_t>(i0);
    const float ka = wa[l], kb = wb[l], kda = wda[l], kdb = wdb[l];
    for (int v = 0; v < W; ++v)
      acc[v] += ka * static_cast<float>(a[v]) + kb * static_cast<float>(b[v]) +
                kda * static_cast<float>(a[I + v]) + kdb * static_cast<float>(b[I + v]);
  }
  for (int v = 0; v < W; ++v) acc[v] *= scale[i0 + v];
  // Eigen's fixed-size packets: the compiler's -O2 vectoriser leaves this conversion scalar.
  Eigen::Map<Eigen::Matrix<double, W, 1>>(out + i0) =
      Eigen::Map<const Eigen::Matrix<float, W, 1>>(acc).template cast<double>();
}

}  // namespace

// predict_table in two parts: the scalar set-up (direction and radius of the input, the table
// rows and their weights) and the sums over the rows.
[[gnu::always_inline]] inline TableLookup PhaseMaps::Impl::lookup(
    const Eigen::Vector2d& input) const {
  const Impl& d = *this;
  const int I = d.signals;
  Eigen::Vector2d x = input;
  double r = x.norm();
  if (!(r > 1e-12)) {  // as clamp: the origin goes to the first cycle sample's direction
    x = d.cycle[0] * d.r_min;
    r = x.norm();
  }
  const double f = d.turn_fraction(x);
  const double c = std::clamp(r / d.cycle_radius(f), d.r_min, d.r_max);
  // Direction: interval k .. k+1 of the table, at t in [0, 1).
  const double u = f * d.tp;
  const double fl = std::floor(u);
  const double t = u - fl;
  // f is in [0, 1], so fl in [0, tp]: the wrap without an integer division.
  int k0 = static_cast<int>(fl);
  if (k0 >= d.tp) k0 -= d.tp;
  const int k1 = k0 + 1 == d.tp ? 0 : k0 + 1;
  // Radius: cubic Lagrange through the 4 nodes around it (2 when the table has fewer than 4).
  const int np = std::min(d.tr, 4);
  const double sr = (c - d.r_min) / (d.r_max - d.r_min) * (d.tr - 1);  // in node units
  const int l0 = std::clamp(static_cast<int>(std::floor(sr)) - (np - 2) / 2, 0, d.tr - np);
  double lag[4];
  if (const double s = sr - l0; np == 4) {  // the basis through nodes 0..3, written out
    const double s1 = s - 1, s2 = s - 2, s3 = s - 3;
    lag[0] = -(s1 * s2 * s3) * (1.0 / 6);
    lag[1] = s * s2 * s3 * 0.5;
    lag[2] = -(s * s1 * s3) * 0.5;
    lag[3] = s * s1 * s2 * (1.0 / 6);
  } else {
    for (int l = 0; l < np; ++l) {
      double v = 1;
      for (int q = 0; q < np; ++q)
        if (q != l) v *= (s - q) / (l - q);
      lag[l] = v;
    }
  }
  // Cubic Hermite basis in t.
  const double t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + t, h01 = 3 * t2 - 2 * t3, h11 = t3 - t2;
  const size_t stride = 2 * static_cast<size_t>(I);
  TableLookup q;
  q.np = np;
  q.a0 = &d.table[(static_cast<size_t>(k0) * static_cast<size_t>(d.tr) + static_cast<size_t>(l0)) *
                  stride];
  q.b0 = &d.table[(static_cast<size_t>(k1) * static_cast<size_t>(d.tr) + static_cast<size_t>(l0)) *
                  stride];
  for (int l = 0; l < np; ++l) {
    q.wa[l] = static_cast<float>(lag[l] * h00);
    q.wb[l] = static_cast<float>(lag[l] * h01);
    q.wda[l] = static_cast<float>(lag[l] * h10);
    q.wdb[l] = static_cast<float>(lag[l] * h11);
  }
  return q;
}

[[gnu::always_inline]] inline void PhaseMaps::Impl::sum(const TableLookup& q, double* out) const {
  const Impl& d = *this;
  const int I = d.signals, np = q.np;
  const size_t stride = 2 * static_cast<size_t>(I);
  const TableValue *a0 = q.a0, *b0 = q.b0;
  const float *wa = q.wa, *wb = q.wb, *wda = q.wda, *wdb = q.wdb;
  // Single precision (the table's quantisation, steps of at most 6e-5 of the source SD, is below
  // the interpolation error); blocks of 16 and then 8 signals with all terms in one pass so the
  // compiler vectorises them.
  int i0 = 0;
  const float* scale = d.table_scale.data();
  for (; i0 + 16 <= I; i0 += 16)
    table_block<16>(a0, b0, stride, I, np, wa, wb, wda, wdb, scale, i0, out);
  for (; i0 + 8 <= I; i0 += 8)
    table_block<8>(a0, b0, stride, I, np, wa, wb, wda, wdb, scale, i0, out);
  for (; i0 < I; ++i0) {
    float acc = 0;
    for (int l = 0; l < np; ++l) {
      const TableValue* a = a0 + static_cast<size_t>(l) * stride + i0;
      const TableValue* b = b0 + static_cast<size_t>(l) * stride + i0;
      acc += wa[l] * static_cast<float>(a[0]) + wb[l] * static_cast<float>(b[0]) +
             wda[l] * static_cast<float>(a[I]) + wdb[l] * static_cast<float>(b[I]);
    }
    out[i0] = acc * scale[i0];
  }
}

// Compiled twice: for x86-64-v3 (AVX2) where the processor has it, and the baseline.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void PhaseMaps::predict_table(const Eigen::Vector2d& input, double* out) const {
  impl_->sum(impl_->lookup(input), out);
}

// The same, several maps at once: every set-up first, so that their chains of dependent
// operations (square root, arctangent, divisions, the rows' addresses) overlap instead of
// each waiting for the sums of the map before.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__)
__attribute__((target_clones("arch=x86-64-v3", "default")))
#endif
void PhaseMaps::predict_tables(const std::vector<PhaseMaps>& maps, const Eigen::Vector2d* inputs,
                               double* const* outs) {
  constexpr size_t kGroup = 4;
  for (size_t j0 = 0; j0 < maps.size(); j0 += kGroup) {
    const size_t n = std::min(kGroup, maps.size() - j0);
    TableLookup q[kGroup];
    for (size_t j = 0; j < n; ++j) q[j] = maps[j0 + j].impl_->lookup(inputs[j0 + j]);
    for (size_t j = 0; j < n; ++j) maps[j0 + j].impl_->sum(q[j], outs[j0 + j]);
  }
}

void PhaseMaps::predict_table(const Eigen::Vector2d& input, Eigen::Ref<Eigen::VectorXd> out) const {
  if (out.size() != impl_->signals)
    throw std::invalid_argument("PhaseMaps::predict_table: expected an output of " + std::to_string(impl_->signals) +
                                " signals, found " + std::to_string(out.size()));
  predict_table(input, out.data());
}

TableError PhaseMaps::table_error(int inputs) const {
  const Impl& d = *impl_;
  TableError e;
  e.inputs = std::max(inputs, 1);
  Eigen::VectorXd exact(d.signals), table(d.signals);
  // Directions and radii from two incommensurate sequences (golden-ratio steps): every part of
  // the annulus and of the table's intervals gets covered, the same inputs every time.
  const double g1 = 0.6180339887498949, g2 = 0.7548776662466927;
  for (int n = 0; n < e.inputs; ++n) {
    const double f = std::fmod(0.5 + g1 * n, 1.0), v = std::fmod(0.5 + g2 * n, 1.0);
    // Inside: every relative radius of the annulus. Beyond: below it (0.05 .. r_min) for half
    // the inputs, above it (r_max .. 5) for the other half.
    const double inside = d.r_min + (d.r_max - d.r_min) * v;
    const double beyond = n % 2 == 0 ? 0.05 + (d.r_min - 0.05) * v : d.r_max + (5 - d.r_max) * v;
    for (int region = 0; region < 2; ++region) {
      const Eigen::Vector2d x = d.at(f, region == 0 ? inside : beyond);
      predict(x, exact);
      predict_table(x, table.data());
      const double err = (table - exact).cwiseAbs().maxCoeff() / std::max(d.source_sd, 1e-300);
      (region == 0 ? e.annulus : e.beyond) = std::max(region == 0 ? e.annulus : e.beyond, err);
    }
  }
  return e;
}

double PhaseMaps::source_sd() const { return impl_->source_sd; }

std::size_t PhaseMaps::table_bytes() const {
  return impl_->table.size() * sizeof(TableValue) + impl_->table_scale.size() * sizeof(float);
}

Eigen::MatrixXd PhaseMaps::targets() const { return impl_->targets; }

Eigen::Vector2d PhaseMaps::cycle_input(int sample) const {
  return impl_->cycle.at(static_cast<size_t>(sample));
}

int PhaseMaps::cycle_samples() const { return impl_->m; }

OscState PhaseMaps::cycle_state(int sample, double omega0) const {
  const Eigen::Vector2d x = cycle_input(sample);
  return {x.x() * impl_->amplitude, x.y() * impl_->amplitude * omega0};
}

Eigen::MatrixXd PhaseMaps::predictions() const {
  const Impl& d = *impl_;
  Eigen::MatrixXd p(d.m, d.signals);
  Eigen::VectorXd row(d.signals);
  for (int l = 0; l < d.m; ++l) {
    predict(d.cycle[static_cast<size_t>(l)], row);
    p.row(l) = row.transpose();
  }
  return p;
}

Eigen::VectorXd PhaseMaps::residual_rms() const {
  // On the states halfway between the training samples: what the maps do between them.
  const Impl& d = *impl_;
  Eigen::VectorXd row(d.signals), sum = Eigen::VectorXd::Zero(d.signals);
  for (int l = 0; l < d.m; ++l) {
    predict(d.between[static_cast<size_t>(l)], row);
    sum += (row - d.between_targets.row(l).transpose()).array().square().matrix();
  }
  return (sum / d.m).array().sqrt() / std::max(d.source_sd, 1e-300);
}

}  // namespace synergy
