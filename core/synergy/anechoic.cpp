#include "synergy/anechoic.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <stdexcept>

#include "synergy/vaf.h"
#include "util/error.h"

namespace synergy {

namespace {

using cd = std::complex<double>;
constexpr double kTwoPi = 2 * std::numbers::pi;
constexpr int kScreenIterations = 30;
constexpr int kDefaultRefineSteps = 0;
constexpr int kJointRounds = 20;  // most joint delay searches per finalist
constexpr int kJointPasses = 10;  // passes of the alternation after each joint delay search
constexpr int kJointGrid = 100;   // most steps of the joint search's delay grid over the window

// Real periodic signals of N samples through their harmonics 1..K (K = (N-1)/2; the mean is
// removed beforehand and the Nyquist term, if any, is left out).
struct Spectrum {
  int n = 0, k = 0;
  Eigen::MatrixXcd forward;  // K x N: exp(-i w_k t)
  Eigen::MatrixXcd inverse;  // N x K: (2/N) exp(+i w_k t); x = Re(inverse * X)
  Eigen::VectorXd omega;     // K: radians per sample

  explicit Spectrum(int samples) : n(samples), k((samples - 1) / 2) {
    forward.resize(k, n);
    inverse.resize(n, k);
    omega.resize(k);
    for (int h = 0; h < k; ++h) {
      omega(h) = kTwoPi * (h + 1) / n;
      for (int t = 0; t < n; ++t) {
        forward(h, t) = std::polar(1.0, -omega(h) * t);
        inverse(t, h) = std::polar(2.0 / n, omega(h) * t);
      }
    }
  }
  Eigen::MatrixXcd transform(const Eigen::MatrixXd& x) const { return forward * x; }
  Eigen::MatrixXd time(const Eigen::MatrixXcd& X) const { return (inverse * X).real(); }
  Eigen::VectorXcd phase(double delay) const { return rotation(-delay); }
  // exp(+i w_k tau) for all harmonics, by recurrence (w_k = k w_1).
  Eigen::VectorXcd rotation(double tau) const {
    Eigen::VectorXcd e(k);
    if (k == 0) return e;
    const cd step = std::polar(1.0, omega(0) * tau);
    e(0) = step;
    for (int h = 1; h < k; ++h) e(h) = e(h - 1) * step;
    return e;
  }
};

struct State {
  Eigen::MatrixXcd S;            // K x J source spectra
  Eigen::MatrixXd tau;           // I x J delays in samples
  std::vector<Eigen::MatrixXd> W;  // per trial I x J
};

class Solver {
 public:
  Solver(const std::vector<Eigen::MatrixXd>& data, const AnechoicOptions& o)
      : spec_(static_cast<int>(data[0].rows())), data_(data) {
    n_ = spec_.n;
    i_ = static_cast<int>(data[0].cols());
    s_ = static_cast<int>(data.size());
    j_ = o.sources;
    window_ = o.delay_window * n_;
    for (const auto& x : data_) X_.push_back(spec_.transform(x));
    // Delay grid of the scans: one-sample steps over the window (Newton refines between them).
    const int steps = static_cast<int>(std::floor(2 * window_)) + 1;
    grid_tau_.resize(steps);
    grid_.resize(spec_.k, steps);
    for (int g = 0; g < steps; ++g) {
      grid_tau_(g) = std::min(-window_ + g, window_);
      grid_.col(g) = spec_.rotation(grid_tau_(g));
    }
    // Delay grid of the joint search: at most kJointGrid steps over the window, one sample or
    // more each (its cost grows with the cube of the grid; the alternation refines after it).
    const int joint_steps = std::min(steps - 1, kJointGrid) + 1;
    joint_tau_.resize(joint_steps);
    joint_grid_.resize(spec_.k, joint_steps);
    for (int g = 0; g < joint_steps; ++g) {
      joint_tau_(g) = joint_steps > 1 ? -window_ + 2 * window_ * g / (joint_steps - 1) : 0.0;
      joint_grid_.col(g) = spec_.rotation(joint_tau_(g));
    }
    data_energy_ = 0;
    for (const auto& x : X_) data_energy_ += x.squaredNorm();
  }

  State pca_start() const {
    Eigen::MatrixXd rows(static_cast<Eigen::Index>(s_) * i_, n_);
    for (int s = 0; s < s_; ++s) rows.middleRows(static_cast<Eigen::Index>(s) * i_, i_) = data_[s].transpose();
    const Eigen::BDCSVD<Eigen::MatrixXd> svd(rows, Eigen::ComputeThinV);
    State st;
    Eigen::MatrixXd src(n_, j_);
    for (int j = 0; j < j_; ++j) {
      src.col(j) = j < svd.matrixV().cols() ? Eigen::VectorXd(svd.matrixV().col(j)) : Eigen::VectorXd::Zero(n_);
      // The decomposition's sign is arbitrary (it differs between SVD implementations): fix it,
      // largest-magnitude sample positive, so that the start does not depend on it.
      Eigen::Index t = 0;
      src.col(j).cwiseAbs().maxCoeff(&t);
      if (src(t, j) < 0) src.col(j) = -src.col(j);
    }
    st.S = spec_.transform(src);
    st.tau = Eigen::MatrixXd::Zero(i_, j_);
    st.W.assign(static_cast<size_t>(s_), Eigen::MatrixXd::Zero(i_, j_));
    return st;
  }

  // Pure harmonics as sources (source j: harmonic j + 1) and, for every signal, the delay that
  // best aligns that harmonic over all trials (the principal axis of the trials' coefficients
  // X_s(h, i) in the complex plane): needs no SVD, so it does not depend on the signs a
  // decomposition picks.
  State harmonic_start() const {
    State st;
    st.S = Eigen::MatrixXcd::Zero(spec_.k, j_);
    st.tau = Eigen::MatrixXd::Zero(i_, j_);
    for (int j = 0; j < j_; ++j) {
      const int h = j % std::max(1, spec_.k);
      if (spec_.k == 0) break;
      st.S(h, j) = cd(n_ / std::sqrt(2.0), 0);  // unit RMS
      for (int i = 0; i < i_; ++i) {
        cd sq = 0;
        for (int s = 0; s < s_; ++s) sq += X_[s](h, i) * X_[s](h, i);
        // X e^{+i w tau} real along the principal axis: w tau = -arg(sum X^2) / 2 (mod pi).
        double t = -0.5 * std::arg(sq) / spec_.omega(h);
        const double half = std::numbers::pi / spec_.omega(h);  // a sign flip away
        while (t > window_ && t - half >= -window_) t -= half;
        while (t < -window_ && t + half <= window_) t += half;
        st.tau(i, j) = std::clamp(t, -window_, window_);
      }
    }
    st.W.assign(static_cast<size_t>(s_), Eigen::MatrixXd::Zero(i_, j_));
    return st;
  }

  // One alternating pass. Returns the residual energy afterwards.
  // The delays stay within the window; the re-centring at the start of the next pass moves
  // them by the (vanishing, at convergence) change of their weighted mean.
  double iterate(State& st, bool scan) {
    center(st);
    update_delays(st, scan);
    update_weights(st);
    update_sources(st);
    scale(st);
    return residual(st);
  }

  void update_weights(State& st) const {
    for (int i = 0; i < i_; ++i) solve_weights(st, i);
  }

  // Signal i's weights in every trial by least squares for its present delays.
  void solve_weights(State& st, int i) const {
    const Eigen::MatrixXcd B = basis(st, i);
    Eigen::MatrixXd G = (B.adjoint() * B).real();
    G.diagonal().array() += 1e-12 * (G.trace() + 1e-30);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(G);
    for (int s = 0; s < s_; ++s) {
      const Eigen::VectorXd rhs = (B.adjoint() * X_[s].col(i)).real();
      st.W[s].row(i) = ldlt.solve(rhs).transpose();
    }
  }

  void update_sources(State& st) const {
    Eigen::MatrixXcd A(static_cast<Eigen::Index>(s_) * i_, j_);
    Eigen::VectorXcd y(static_cast<Eigen::Index>(s_) * i_);
    for (int h = 0; h < spec_.k; ++h) {
      for (int i = 0; i < i_; ++i) {
        Eigen::VectorXcd e(j_);
        for (int j = 0; j < j_; ++j) e(j) = std::polar(1.0, -spec_.omega(h) * st.tau(i, j));
        for (int s = 0; s < s_; ++s) {
          const Eigen::Index r = static_cast<Eigen::Index>(s) * i_ + i;
          for (int j = 0; j < j_; ++j) A(r, j) = st.W[s](i, j) * e(j);
          y(r) = X_[s](h, i);
        }
      }
      Eigen::MatrixXcd G = A.adjoint() * A;
      const double ridge = 1e-12 * (G.trace().real() + 1e-30);
      G.diagonal().array() += ridge;
      st.S.row(h) = G.ldlt().solve(A.adjoint() * y).transpose();
    }
  }

  void update_delays(State& st, bool scan) const {
    Eigen::MatrixXcd P(spec_.k, s_);
    for (int i = 0; i < i_; ++i) {
      Eigen::MatrixXcd B = basis(st, i);
      for (int j = 0; j < j_; ++j) {
        const double energy = st.S.col(j).squaredNorm();
        if (energy <= 0) continue;
        // Residual of signal i without source j, correlated with source j: P(k, s).
        for (int s = 0; s < s_; ++s) {
          Eigen::VectorXcd r = X_[s].col(i) - B * st.W[s].row(i).transpose();
          r += B.col(j) * st.W[s](i, j);
          P.col(s) = st.S.col(j).conjugate().cwiseProduct(r);
        }
        double best = std::clamp(st.tau(i, j), -window_, window_);
        double f_best = objective(P, best);
        if (scan) {
          best = scan_delay(st, B, i, j);
          f_best = objective(P, best);
        }
        best = newton(P, best, f_best);
        st.tau(i, j) = best;
        const Eigen::VectorXd c = correlations(P, best);
        for (int s = 0; s < s_; ++s) st.W[s](i, j) = c(s) / energy;
        B.col(j) = st.S.col(j).cwiseProduct(spec_.phase(best));
      }
    }
  }

  // The grid delay of source j for signal i that fits best with ALL of the signal's weights
  // re-optimised (the other delays fixed): lets the other sources give up compensations they
  // made for a wrong delay, which a one-source search cannot. With o the other sources, A their
  // fixed Gram matrix, c(tau) their cross terms with source j and r their correlations with the
  // data, the residual falls with tau by (Schur complement)
  //   sum_s (r_js(tau) - c(tau)^T A^-1 r_os)^2 / (|S_j|^2 - c(tau)^T A^-1 c(tau)),
  // whose parts are trigonometric polynomials in tau, evaluated on the whole grid at once.
  double scan_delay(const State& st, const Eigen::MatrixXcd& B, int i, int j) const {
    const Eigen::VectorXcd sj = st.S.col(j).conjugate();
    std::vector<int> others;
    for (int l = 0; l < j_; ++l)
      if (l != j) others.push_back(l);
    const Eigen::Index m = static_cast<Eigen::Index>(others.size());
    Eigen::MatrixXcd Bo(spec_.k, m), XS(spec_.k, s_);
    for (Eigen::Index l = 0; l < m; ++l) Bo.col(l) = B.col(others[l]);
    for (int s = 0; s < s_; ++s) XS.col(s) = X_[s].col(i);
    const Eigen::MatrixXd rj = (XS.transpose() * sj.asDiagonal() * grid_).real();  // S x G
    Eigen::MatrixXd numer = rj;
    Eigen::VectorXd denom = Eigen::VectorXd::Constant(grid_.cols(), sj.squaredNorm());
    if (m > 0) {
      Eigen::MatrixXd A = (Bo.adjoint() * Bo).real();
      A.diagonal().array() += 1e-12 * (A.trace() + 1e-30);
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
      const Eigen::MatrixXd Q = ldlt.solve((Bo.adjoint() * XS).real());        // m x S
      const Eigen::MatrixXd C = ((sj.asDiagonal() * Bo).transpose() * grid_).real();  // m x G
      numer -= Q.transpose() * C;
      denom -= (C.array() * ldlt.solve(C).array()).colwise().sum().matrix().transpose();
    }
    const Eigen::VectorXd gain =
        numer.colwise().squaredNorm().transpose().cwiseQuotient(denom.cwiseMax(1e-300));
    Eigen::Index g = 0;
    gain.maxCoeff(&g);
    return grid_tau_(g);
  }

  // Joint delay search (eq. 1 with the sources fixed): for every signal, the grid delays of a
  // group of sources chosen all at once (all sources when J <= 3, otherwise every pair), the
  // signal's weights in every trial eliminated by least squares, the other sources'
  // delays fixed. A pass of `update_delays` moves one delay at a time, so it cannot leave an
  // optimum where two or three delays of a signal are wrong together; this search can. With B
  // the delayed sources and X_s the trials' spectra of signal i, the energy they explain is
  //   sum_s b_s^T G^-1 b_s,  b_s = Re(B^H X_s),  G = Re(B^H B),
  // where b_s(j) is source j's circular cross-correlation with the trial (a table over the
  // grid) and G(j, l) depends on the delays of j and l only (a table over pairs of grid delays).
  // The sources outside the group are projected out of both. Every combination of grid delays
  // is evaluated from these tables (G^3 of them for three sources, about 25 flops each,
  // through the Schur complement of the third source). The signals are independent when the
  // sources are fixed, so each signal's residual only falls. A signal's delays are moved only
  // when that explains more than its present delays by `min_gain` (energy), so that a grid
  // point next to the present (fractional) optimum does not replace it. Returns the number of
  // signals moved.
  int joint_delays(State& st, double min_gain) const {
    // Groups of three cost G^3 combinations each, and there are J (J - 1) (J - 2) / 6 of them:
    // beyond three sources the groups are pairs (G^2 each).
    const int m = j_ <= 3 ? j_ : 2;
    if (m < 2) return 0;  // one source: a scan is already exhaustive
    std::vector<std::array<int, 3>> groups;
    for (int a = 0; a < j_; ++a)
      for (int b = a + 1; b < j_; ++b) {
        if (m == 2) {
          groups.push_back({a, b, -1});
        } else {
          for (int c = b + 1; c < j_; ++c) groups.push_back({a, b, c});
        }
      }
    // H_j = diag(conj S_j) grid: b_s(j, g) = Re(X_s^T H_j(:, g)), and the Gram of sources j
    // and l at grid delays g and g' is Re(H_j(:, g)^T conj(H_l(:, g'))).
    Tables t;
    t.H.resize(static_cast<size_t>(j_));
    for (int j = 0; j < j_; ++j) t.H[j] = st.S.col(j).conjugate().asDiagonal() * joint_grid_;
    t.cross.resize(static_cast<size_t>(j_) * j_);
    for (int j = 0; j < j_; ++j)
      for (int l = j + 1; l < j_; ++l) t.cross[j * j_ + l] = (t.H[j].transpose() * t.H[l].conjugate()).real();
    t.XS.resize(spec_.k, s_);
    int moved = 0;
    for (int i = 0; i < i_; ++i) {
      for (int s = 0; s < s_; ++s) t.XS.col(s) = X_[s].col(i);
      const Eigen::RowVectorXd before = st.tau.row(i);
      const double present = explained(st, i, t.XS);
      double now = present;
      for (const auto& group : groups) {
        const Joint best = joint_search(st, i, t, group, m);
        if (best.energy <= now + min_gain) continue;
        for (int q = 0; q < m; ++q) st.tau(i, group[q]) = joint_tau_(best.g[q]);
        now = explained(st, i, t.XS);
      }
      // The tables' rounding could fake a gain: keep the move only if it is real.
      if (now > present + min_gain) {
        solve_weights(st, i);
        ++moved;
      } else {
        st.tau.row(i) = before;
      }
    }
    return moved;
  }

  // Shifts each source so that its delays have weighted mean zero (the fit is unchanged).
  void center(State& st) const {
    for (int j = 0; j < j_; ++j) {
      double num = 0, den = 0;
      for (int i = 0; i < i_; ++i) {
        double a = 0;
        for (int s = 0; s < s_; ++s) a += st.W[s](i, j) * st.W[s](i, j);
        num += a * st.tau(i, j);
        den += a;
      }
      if (den > 0) {
        const double d = num / den;
        st.tau.col(j).array() -= d;
        st.S.col(j) = st.S.col(j).cwiseProduct(spec_.phase(d));
      }
    }
  }

  // Scales each source to unit RMS over the cycle; the weights take the amplitude.
  void scale(State& st) const {
    for (int j = 0; j < j_; ++j) {
      const double rms = std::sqrt(2.0 * st.S.col(j).squaredNorm()) / n_;
      if (rms > 0) {
        st.S.col(j) /= rms;
        for (auto& w : st.W) w.col(j) *= rms;
      }
    }
  }

  double residual(const State& st) const {
    double e = 0;
    for (int i = 0; i < i_; ++i) {
      const Eigen::MatrixXcd B = basis(st, i);
      for (int s = 0; s < s_; ++s) e += (X_[s].col(i) - B * st.W[s].row(i).transpose()).squaredNorm();
    }
    return e;
  }

  // Joint Levenberg-Marquardt (Gauss-Newton with damping) on all sources and delays at once,
  // the weights eliminated: the normal equations of (sources, delays, weights) are reduced to
  // sources and delays by the Schur complement of the weight blocks (one J x J block per signal,
  // shared by all trials), and after every step the weights are re-solved by least squares
  // (variable projection). Stops when a step lowers the residual by less than `tolerance` of the
  // data's energy, or after `steps` steps. Returns the residual energy.
  double refine(State& st, int steps, double tolerance) const {
    const int K = spec_.k, J = j_;
    const int nS = 2 * K * J;   // Re, Im of S(h, j) at 2 (h J + j) + {0, 1}
    const int nG = nS + i_ * J;  // then tau(i, j) at nS + i J + j
    const int nR = nS + J;       // the parameters one signal's residual depends on
    const bool periodic = window_ >= 0.5 * n_ - 1e-9;
    update_weights(st);
    double e = residual(st);
    double lambda = 1e-4;
    int small = 0;
    Eigen::MatrixXd A(nG, nG), Arel(nR, nR), M(nR, static_cast<Eigen::Index>(s_) * J);
    Eigen::VectorXd b(nG), brel(nR);
    Eigen::MatrixXcd phi(K, J), B(K, J);
    Eigen::VectorXcd dg(3 * J);  // model derivatives at one harmonic: S_h (Re, Im), tau_i
    for (int step = 0; step < steps; ++step) {
      A.setZero();
      b.setZero();
      for (int i = 0; i < i_; ++i) {
        for (int j = 0; j < J; ++j) {
          phi.col(j) = spec_.phase(st.tau(i, j));
          B.col(j) = st.S.col(j).cwiseProduct(phi.col(j));
        }
        // The weight block, shared by all trials: V = Re(B^H B) = L L^T.
        Eigen::MatrixXd V = (B.adjoint() * B).real();
        V.diagonal().array() += 1e-12 * (V.trace() + 1e-30);
        const Eigen::LLT<Eigen::MatrixXd> llt(V);
        Arel.setZero();
        brel.setZero();
        for (int s = 0; s < s_; ++s) {
          const Eigen::VectorXd w = st.W[s].row(i).transpose();
          const Eigen::VectorXcd r = X_[s].col(i) - B * w;
          Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(nR, J);  // relevant parameters x weights
          Eigen::VectorXd bl = (B.adjoint() * r).real();
          for (int h = 0; h < K; ++h) {
            const double om = spec_.omega(h);
            for (int j = 0; j < J; ++j) {
              dg(2 * j) = w(j) * phi(h, j);
              dg(2 * j + 1) = cd(0, 1) * w(j) * phi(h, j);
              dg(2 * J + j) = cd(0, -om) * w(j) * B(h, j);
            }
            // Blocks of this harmonic's S parameters and of the delays in Arel's layout.
            const int hs = 2 * h * J;
            for (int p = 0; p < 3 * J; ++p) {
              const int gp = p < 2 * J ? hs + p : nS + (p - 2 * J);
              const cd dp = std::conj(dg(p));
              brel(gp) += (dp * r(h)).real();
              for (int q = 0; q <= p; ++q) {
                const int gq = q < 2 * J ? hs + q : nS + (q - 2 * J);
                Arel(gp, gq) += (dp * dg(q)).real();
              }
              for (int l = 0; l < J; ++l) Y(gp, l) += (dp * B(h, l)).real();
            }
          }
          // Schur complement of the weights: subtract Y V^-1 Y^T, via M = Y L^-T.
          M.middleCols(static_cast<Eigen::Index>(s) * J, J) =
              llt.matrixL().solve(Y.transpose()).transpose();
          brel -= Y * llt.solve(bl);
        }
        // Arel holds the lower triangle (with gp >= gq when p >= q, by layout).
        Arel.triangularView<Eigen::StrictlyUpper>() = Arel.transpose().triangularView<Eigen::StrictlyUpper>();
        Arel.noalias() -= M * M.transpose();
        // Scatter: S block, S-tau_i, tau_i block.
        const int ti = nS + i * J;
        A.topLeftCorner(nS, nS) += Arel.topLeftCorner(nS, nS);
        A.block(0, ti, nS, J) += Arel.block(0, nS, nS, J);
        A.block(ti, 0, J, nS) += Arel.block(nS, 0, J, nS);
        A.block(ti, ti, J, J) += Arel.block(nS, nS, J, J);
        b.head(nS) += brel.head(nS);
        b.segment(ti, J) += brel.tail(J);
      }
      const Eigen::VectorXd diag = A.diagonal().cwiseMax(1e-12 * A.diagonal().maxCoeff());
      bool accepted = false;
      for (int tries = 0; tries < 12 && !accepted; ++tries) {
        Eigen::MatrixXd D = A;
        D.diagonal() += lambda * diag;
        const Eigen::VectorXd delta = D.ldlt().solve(b);
        State trial = st;
        for (int h = 0; h < K; ++h)
          for (int j = 0; j < J; ++j)
            trial.S(h, j) += cd(delta(2 * (h * J + j)), delta(2 * (h * J + j) + 1));
        for (int i = 0; i < i_; ++i)
          for (int j = 0; j < J; ++j) {
            double t = st.tau(i, j) + delta(nS + i * J + j);
            if (periodic) t -= n_ * std::round(t / n_);
            trial.tau(i, j) = std::clamp(t, -window_, window_);
          }
        update_weights(trial);
        const double et = residual(trial);
        if (et < e) {
          const double gain = (e - et) / std::max(data_energy_, 1e-300);
          st = std::move(trial);
          e = et;
          lambda = std::max(lambda / 3, 1e-9);
          accepted = true;
          // Converged when several steps in a row gain less than the tolerance (a single
          // small gain may be a strongly damped step).
          small = gain < tolerance ? small + 1 : 0;
          if (small >= 5) return e;
        } else {
          lambda *= 4;
        }
      }
      if (!accepted) break;
      center(st);
      scale(st);
    }
    return e;
  }

  double data_energy() const { return data_energy_; }
  double window() const { return window_; }
  const Spectrum& spectrum() const { return spec_; }
  int signals() const { return i_; }
  int trials() const { return s_; }

  // Model spectra of trial s (K x I).
  Eigen::MatrixXcd model_spectrum(const State& st, int s) const {
    Eigen::MatrixXcd M(spec_.k, i_);
    for (int i = 0; i < i_; ++i) M.col(i) = basis(st, i) * st.W[s].row(i).transpose();
    return M;
  }

 private:
  // What joint_delays shares between signals (the sources' tables) and per signal (its data).
  struct Tables {
    std::vector<Eigen::MatrixXcd> H;     // per source: K x G, diag(conj S_j) grid
    std::vector<Eigen::MatrixXd> cross;  // [j J + l], j < l: G x G Gram of j and l
    Eigen::MatrixXcd XS;                 // K x S: signal i in every trial
  };
  struct Joint {
    double energy = -1;      // explained by all J sources
    std::array<int, 3> g{};  // grid indices of the group's delays
  };

  // Energy of signal i (all trials) that the model explains at the present delays, with the
  // weights at their least-squares values.
  double explained(const State& st, int i, const Eigen::MatrixXcd& XS) const {
    const Eigen::MatrixXcd B = basis(st, i);
    Eigen::MatrixXd G = (B.adjoint() * B).real();
    G.diagonal().array() += 1e-12 * (G.trace() + 1e-30);
    const Eigen::MatrixXd b = (B.adjoint() * XS).real();  // J x S
    return (b.array() * G.ldlt().solve(b).array()).sum();
  }

  // The best grid delays of the sources in `group` (m of them) for signal i, the others fixed
  // at their present delays and projected out.
  Joint joint_search(const State& st, int i, const Tables& t, const std::array<int, 3>& group, int m) const {
    const int G = static_cast<int>(joint_tau_.size());
    std::vector<int> fixed;
    for (int j = 0; j < j_; ++j)
      if (std::find(group.begin(), group.begin() + m, j) == group.begin() + m) fixed.push_back(j);
    const Eigen::Index f = static_cast<Eigen::Index>(fixed.size());
    // Per group member: R (S x G) its correlations with the trials, d (G) its energy, both
    // after projecting out the fixed sources; and the pairs' cross terms (G x G).
    std::array<Eigen::MatrixXd, 3> R, V;
    std::array<Eigen::VectorXd, 3> d, own;
    std::array<double, 3> energy{};
    double e_fixed = 0;
    Eigen::MatrixXd Q;  // f x S: A_F^-1 r_F
    Eigen::LDLT<Eigen::MatrixXd> ldlt;
    if (f > 0) {
      Eigen::MatrixXcd D(spec_.k, f);
      for (Eigen::Index l = 0; l < f; ++l)
        D.col(l) = st.S.col(fixed[l]).cwiseProduct(spec_.phase(st.tau(i, fixed[l])));
      Eigen::MatrixXd A = (D.adjoint() * D).real();
      A.diagonal().array() += 1e-12 * (A.trace() + 1e-30);
      ldlt.compute(A);
      const Eigen::MatrixXd r = (D.adjoint() * t.XS).real();
      Q = ldlt.solve(r);
      e_fixed = (r.array() * Q.array()).sum();
      for (int q = 0; q < m; ++q) V[q] = (D.adjoint() * t.H[group[q]].conjugate()).real();  // f x G
    }
    for (int q = 0; q < m; ++q) {
      const int j = group[q];
      energy[q] = st.S.col(j).squaredNorm();
      R[q] = (t.XS.transpose() * t.H[j]).real();
      d[q] = Eigen::VectorXd::Constant(G, energy[q]);
      if (f > 0) {
        R[q] -= Q.transpose() * V[q];
        d[q] -= (V[q].array() * ldlt.solve(V[q]).array()).colwise().sum().matrix().transpose();
      }
      own[q] = R[q].colwise().squaredNorm().transpose();
    }
    auto pair_gram = [&](int p, int q) {  // G x G, rows: p's delay
      const int a = group[p], b = group[q];
      Eigen::MatrixXd c = a < b ? t.cross[a * j_ + b] : Eigen::MatrixXd(t.cross[b * j_ + a].transpose());
      if (f > 0) c -= V[p].transpose() * ldlt.solve(V[q]);
      return c;
    };
    const Eigen::MatrixXd G01 = pair_gram(0, 1), M01 = R[0].transpose() * R[1];
    Joint best;
    if (m == 2) {
      for (int g1 = 0; g1 < G; ++g1)
        for (int g0 = 0; g0 < G; ++g0) {
          const double a = d[0](g0), b = d[1](g1), c = G01(g0, g1);
          const double det = a * b - c * c;
          if (!(a > 1e-9 * energy[0] && b > 1e-9 * energy[1] && det > 1e-9 * a * b)) continue;
          const double e = (b * own[0](g0) - 2 * c * M01(g0, g1) + a * own[1](g1)) / det;
          if (e > best.energy) best = {e, {g0, g1, 0}};
        }
      best.energy += e_fixed;
      return best;
    }
    // Three: the pair (0, 1) by its 2 x 2 inverse, the third through its Schur complement:
    //   gain = sum_s (b_2s - u^T b_01s)^2 / (d_2 - c^T u),  u = A^-1 c,
    // with A, b_01 the pair's Gram and correlations and c the third's cross terms with the pair.
    // G x G tables with the third's delay down the rows (a column per delay of 0, resp. 1).
    const Eigen::MatrixXd C02 = pair_gram(0, 2).transpose(), C12 = pair_gram(1, 2).transpose();
    const Eigen::MatrixXd M02 = R[2].transpose() * R[0], M12 = R[2].transpose() * R[1];
    const double floor2 = 1e-9 * energy[2];
    for (int g1 = 0; g1 < G; ++g1)
      for (int g0 = 0; g0 < G; ++g0) {
        const double a = d[0](g0), b = d[1](g1), c = G01(g0, g1);
        const double det = a * b - c * c;
        if (!(a > 1e-9 * energy[0] && b > 1e-9 * energy[1] && det > 1e-9 * a * b)) continue;
        const double i00 = b / det, i01 = -c / det, i11 = a / det;
        const double p00 = own[0](g0), p01 = M01(g0, g1), p11 = own[1](g1);
        const double e01 = i00 * p00 + 2 * i01 * p01 + i11 * p11;
        const double* c0 = C02.col(g0).data();
        const double* c1 = C12.col(g1).data();
        const double* m0 = M02.col(g0).data();
        const double* m1 = M12.col(g1).data();
        const double* d2 = d[2].data();
        const double* p22 = own[2].data();
        double top = -1;
        int at = 0;
        for (int g2 = 0; g2 < G; ++g2) {
          const double u0 = i00 * c0[g2] + i01 * c1[g2], u1 = i01 * c0[g2] + i11 * c1[g2];
          const double den = d2[g2] - (c0[g2] * u0 + c1[g2] * u1);
          const double num = p22[g2] - 2 * (u0 * m0[g2] + u1 * m1[g2]) + u0 * u0 * p00 + 2 * u0 * u1 * p01 +
                             u1 * u1 * p11;
          const double gain = den > floor2 ? num / den : 0;
          if (gain > top) top = gain, at = g2;
        }
        if (e01 + top > best.energy) best = {e01 + top, {g0, g1, at}};
      }
    best.energy += e_fixed;
    return best;
  }

  Eigen::MatrixXcd basis(const State& st, int i) const {
    Eigen::MatrixXcd B(spec_.k, j_);
    for (int j = 0; j < j_; ++j) B.col(j) = st.S.col(j).cwiseProduct(spec_.phase(st.tau(i, j)));
    return B;
  }

  Eigen::VectorXd correlations(const Eigen::MatrixXcd& P, double tau) const {
    return (P.transpose() * spec_.rotation(tau)).real();
  }

  double objective(const Eigen::MatrixXcd& P, double tau) const {
    return correlations(P, tau).squaredNorm();
  }

  // Maximises sum_s c_s(tau)^2 near `tau` within the window (safeguarded Newton).
  double newton(const Eigen::MatrixXcd& P, double tau, double f) const {
    Eigen::VectorXcd e(spec_.k), e1(spec_.k), e2(spec_.k);
    for (int it = 0; it < 10; ++it) {
      e = spec_.rotation(tau);
      for (int h = 0; h < spec_.k; ++h) {
        const double w = spec_.omega(h);
        e1(h) = cd(0, w) * e(h);
        e2(h) = -w * w * e(h);
      }
      const Eigen::VectorXd c = (P.transpose() * e).real();
      const Eigen::VectorXd c1 = (P.transpose() * e1).real();
      const Eigen::VectorXd c2 = (P.transpose() * e2).real();
      const double g = 2 * c.dot(c1);
      const double hess = 2 * (c1.squaredNorm() + c.dot(c2));
      double step = hess < 0 ? -g / hess : (g > 0 ? 0.5 : -0.5);
      step = std::clamp(step, -1.0, 1.0);
      bool improved = false;
      for (int tries = 0; tries < 6; ++tries, step *= 0.5) {
        const double t = std::clamp(tau + step, -window_, window_);
        const double ft = objective(P, t);
        if (ft > f) {
          improved = std::abs(t - tau) > 1e-9;
          tau = t;
          f = ft;
          break;
        }
      }
      if (!improved || std::abs(step) < 1e-7) break;
    }
    return tau;
  }

  Spectrum spec_;
  std::vector<Eigen::MatrixXd> data_;
  std::vector<Eigen::MatrixXcd> X_;
  Eigen::MatrixXcd grid_;     // K x G: exp(+i w_k tau_g)
  Eigen::VectorXd grid_tau_;  // G delays (samples)
  Eigen::MatrixXcd joint_grid_;  // the same for the joint delay search
  Eigen::VectorXd joint_tau_;
  int n_ = 0, i_ = 0, s_ = 0, j_ = 0;
  double window_ = 0, data_energy_ = 0;
};

// Sign and order conventions; returns the fit in time-domain form.
AnechoicFit finish(const Solver& solver, State st, const AnechoicOptions& o) {
  const Spectrum& spec = solver.spectrum();
  const int J = o.sources, I = solver.signals(), S = solver.trials();
  // Sign: the largest-magnitude weight of every source is positive.
  for (int j = 0; j < J; ++j) {
    double big = 0;
    for (const auto& w : st.W)
      for (int i = 0; i < I; ++i)
        if (std::abs(w(i, j)) > std::abs(big)) big = w(i, j);
    if (big < 0) {
      st.S.col(j) = -st.S.col(j);
      for (auto& w : st.W) w.col(j) = -w.col(j);
    }
  }
  // Order: dominant harmonic, lowest first; then by power.
  std::vector<int> order(static_cast<size_t>(J));
  std::vector<int> dominant(static_cast<size_t>(J));
  std::vector<double> power(static_cast<size_t>(J), 0.0);
  for (int j = 0; j < J; ++j) {
    Eigen::Index h = 0;
    st.S.col(j).cwiseAbs2().maxCoeff(&h);
    dominant[j] = static_cast<int>(h);
    for (const auto& w : st.W) power[j] += w.col(j).squaredNorm();
    order[j] = j;
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return dominant[a] != dominant[b] ? dominant[a] < dominant[b] : power[a] > power[b];
  });
  AnechoicFit fit;
  const Eigen::MatrixXd src = spec.time(st.S);
  fit.sources.resize(spec.n, J);
  fit.delays.resize(I, J);
  fit.weights.assign(static_cast<size_t>(S), Eigen::MatrixXd(I, J));
  for (int j = 0; j < J; ++j) {
    fit.sources.col(j) = src.col(order[j]);
    fit.delays.col(j) = st.tau.col(order[j]) / spec.n;
    for (int s = 0; s < S; ++s) fit.weights[s].col(j) = st.W[s].col(order[j]);
  }
  return fit;
}

}  // namespace

int harmonics_holding(const Eigen::VectorXd& signal, double share) {
  const Spectrum spec(static_cast<int>(signal.size()));
  if (spec.k == 0) return 0;
  const Eigen::VectorXd energy = (spec.forward * (signal.array() - signal.mean()).matrix()).cwiseAbs2();
  const double total = energy.sum();
  if (!(total > 0)) return 1;
  double held = 0;
  for (int h = 0; h < spec.k; ++h) {
    held += energy(h);
    if (held >= share * total * (1 - 1e-12)) return h + 1;
  }
  return spec.k;
}

Eigen::VectorXd through_harmonics(const Eigen::VectorXd& signal, int harmonics) {
  const Spectrum spec(static_cast<int>(signal.size()));
  const double mean = signal.mean();
  Eigen::VectorXcd X = spec.forward * (signal.array() - mean).matrix();
  for (int h = std::max(0, harmonics); h < spec.k; ++h) X(h) = 0;
  return (spec.inverse * X).real().array() + mean;
}

Eigen::VectorXd delayed(const Eigen::VectorXd& signal, double delay_cycles) {
  const int n = static_cast<int>(signal.size());
  const Spectrum spec(n);
  const double mean = signal.mean();
  Eigen::VectorXcd X = spec.forward * (signal.array() - mean).matrix();
  X = X.cwiseProduct(spec.phase(delay_cycles * n));
  return (spec.inverse * X).real().array() + mean;
}

std::vector<Eigen::MatrixXd> reconstruct(const AnechoicFit& fit) {
  const int n = fit.sample_count(), I = fit.signal_count(), J = fit.source_count();
  std::vector<Eigen::MatrixXd> out;
  // Delayed copies of the sources, shared by all trials.
  std::vector<Eigen::MatrixXd> shifted(static_cast<size_t>(J), Eigen::MatrixXd(n, I));
  for (int j = 0; j < J; ++j)
    for (int i = 0; i < I; ++i) shifted[j].col(i) = delayed(fit.sources.col(j), fit.delays(i, j));
  for (const auto& w : fit.weights) {
    Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, I);
    for (int j = 0; j < J; ++j) x += shifted[j] * w.col(j).asDiagonal();
    out.push_back(x);
  }
  return out;
}

std::vector<Eigen::MatrixXd> fit_weights(const AnechoicFit& fit,
                                         const std::vector<Eigen::MatrixXd>& trials) {
  const int n = fit.sample_count(), I = fit.signal_count(), J = fit.source_count();
  std::vector<Eigen::MatrixXd> out;
  for (const auto& raw : trials) {
    if (raw.rows() != n || raw.cols() != I)
      throw std::invalid_argument("fit_weights: expected trials of " + std::to_string(n) + " samples x " + std::to_string(I) +
                                  " signals (the model's), found " + std::to_string(raw.rows()) + " x " +
                                  std::to_string(raw.cols()));
    const Eigen::MatrixXd x = raw.rowwise() - raw.colwise().mean();
    Eigen::MatrixXd w(I, J);
    for (int i = 0; i < I; ++i) {
      Eigen::MatrixXd B(n, J);
      for (int j = 0; j < J; ++j) B.col(j) = delayed(fit.sources.col(j), fit.delays(i, j));
      w.row(i) = B.colPivHouseholderQr().solve(x.col(i)).transpose();
    }
    out.push_back(w);
  }
  return out;
}

AnechoicFit fit_anechoic(const std::vector<Eigen::MatrixXd>& trials_in, const AnechoicOptions& o,
                         const Progress& progress) {
  if (trials_in.empty()) throw std::invalid_argument("fit_anechoic: expected one trial or more, found none");
  if (o.sources < 1)
    throw std::invalid_argument("fit_anechoic: expected one source or more, found " + std::to_string(o.sources));
  if (!(o.delay_window >= 0 && o.delay_window <= 0.5))
    throw std::invalid_argument("fit_anechoic: expected a delay window in 0 .. 0.5 cycles, found " +
                                number_text(o.delay_window));
  const Eigen::Index n = trials_in[0].rows(), I = trials_in[0].cols();
  if (n < 8)
    throw std::invalid_argument("fit_anechoic: expected 8 samples per cycle or more, found " + std::to_string(n));
  for (size_t s = 0; s < trials_in.size(); ++s) {
    const Eigen::MatrixXd& t = trials_in[s];
    if (t.rows() != n || t.cols() != I)
      throw std::invalid_argument("fit_anechoic: expected every trial " + std::to_string(n) + " x " + std::to_string(I) +
                                  " (the first one's shape), found trial " + std::to_string(s) + " " +
                                  std::to_string(t.rows()) + " x " + std::to_string(t.cols()));
    if (!t.allFinite())
      throw std::invalid_argument("fit_anechoic: expected finite data, found " +
                                  std::to_string((!t.array().isFinite()).count()) + " values not finite in trial " +
                                  std::to_string(s));
  }
  const std::vector<Eigen::MatrixXd> trials = remove_means(trials_in);
  Solver solver(trials, o);
  const int restarts = o.only_start >= 0 ? 1 : std::max(1, o.restarts);

  // Every restart is run for a few iterations; the best one is then run to convergence.
  const int screen = restarts > 1 ? std::min(o.max_iterations, kScreenIterations) : o.max_iterations;
  // The best screened restarts (a quarter of them, at least two) are run to convergence.
  const int finalists = std::min(restarts, std::max(2, restarts / 4));
  const double total_passes = restarts * screen + finalists * (o.max_iterations - screen);
  // Passes first..last-1 of the alternation; `base` is the progress count at pass `first`, which
  // is reported up to `ceiling` at most.
  auto run = [&](State& st, int first, int last, double base, double ceiling, double& previous) {
    int it = first;
    bool force_scan = false;
    for (; it < last; ++it) {
      // Rescans escape poor delays; convergence is declared only by a pass with a scan.
      const bool scan = it < 3 || it % 10 == 0 || force_scan;
      force_scan = false;
      const State before = st;
      double e = solver.iterate(st, scan);
      // Extrapolation along the step (accelerates alternating least squares); kept only
      // when it lowers the residual.
      if (it >= 3) {
        const double alpha = std::cbrt(static_cast<double>(it));
        State jump = st;
        jump.S = before.S + alpha * (st.S - before.S);
        jump.tau = (before.tau + alpha * (st.tau - before.tau))
                       .cwiseMax(-solver.window())
                       .cwiseMin(solver.window());
        for (size_t s = 0; s < jump.W.size(); ++s)
          jump.W[s] = before.W[s] + alpha * (st.W[s] - before.W[s]);
        const double ej = solver.residual(jump);
        if (ej < e) {
          st = std::move(jump);
          e = ej;
        }
      }
      const double change = std::abs(previous - e) / std::max(solver.data_energy(), 1e-300);
      previous = e;
      if (progress && !progress(std::min(1.0, std::min(ceiling, base + it - first + 1.0) / total_passes)))
        throw Cancelled();
      if (change < o.tolerance) {
        if (scan) return it + 1;
        force_scan = true;
      }
    }
    return it;
  };

  std::vector<State> states;
  std::vector<double> residuals, restart_vaf;
  std::vector<int> done;
  for (int slot = 0; slot < restarts; ++slot) {
    const int r = o.only_start >= 0 ? o.only_start : slot;
    const bool harmonic = r == 1 && o.harmonic_start;
    State st = harmonic ? solver.harmonic_start() : solver.pca_start();
    if (r > 0 && !harmonic) {
      std::mt19937 rng(o.seed * 7919u + static_cast<unsigned>(r));
      std::uniform_real_distribution<double> u(-0.5 * solver.window(), 0.5 * solver.window());
      for (Eigen::Index i = 0; i < st.tau.rows(); ++i)
        for (Eigen::Index j = 0; j < st.tau.cols(); ++j) st.tau(i, j) = u(rng);
    }
    solver.update_weights(st);
    double e = solver.residual(st);
    done.push_back(run(st, 0, screen, static_cast<double>(slot) * screen, (slot + 1.0) * screen, e));
    residuals.push_back(e);
    states.push_back(std::move(st));
  }
  // The two best screened restarts are run to convergence (a screening rank is not final).
  std::vector<int> rank(static_cast<size_t>(restarts));
  for (int r = 0; r < restarts; ++r) rank[r] = r;
  std::stable_sort(rank.begin(), rank.end(), [&](int a, int b) { return residuals[a] < residuals[b]; });
  int r_best = rank[0];
  const double min_gain = o.tolerance * solver.data_energy();
  for (int c = 0; c < finalists; ++c) {
    const int r = rank[c];
    const double band = restarts * screen + c * (o.max_iterations - screen);
    const double band_end = band + (o.max_iterations - screen);
    if (done[r] >= screen) done[r] = run(states[r], screen, o.max_iterations, band, band_end, residuals[r]);
    // Where the alternation stalls: the joint delay search, then a few passes of the
    // alternation from where it leads, until no signal's delays move (or kJointRounds
    // searches); then the alternation to convergence.
    bool moved = false, converged = true;
    auto at = [&] { return std::min(band_end, band + std::max(0, done[r] - screen)); };  // progress count
    for (int round = 0; o.joint_delay_search && round < kJointRounds; ++round) {
      if (solver.joint_delays(states[r], min_gain) == 0) break;
      moved = true;
      residuals[r] = solver.residual(states[r]);
      const int cap = std::min(kJointPasses, o.max_iterations);
      const int passes = run(states[r], 0, cap, at(), band_end, residuals[r]);
      converged = passes < cap;
      done[r] += passes;
    }
    if (moved && !converged) done[r] += run(states[r], 0, o.max_iterations, at(), band_end, residuals[r]);
    const int refine_steps = o.refine_steps < 0 ? kDefaultRefineSteps : o.refine_steps;
    if (refine_steps > 0) residuals[r] = solver.refine(states[r], refine_steps, 1e-10);
    if (residuals[r] < residuals[r_best]) r_best = r;
  }
  State st = std::move(states[r_best]);
  const int iterations = done[r_best];
  for (double res : residuals) restart_vaf.push_back(1.0 - res / solver.data_energy());

  solver.center(st);
  st.tau = st.tau.cwiseMax(-solver.window()).cwiseMin(solver.window());
  solver.scale(st);
  solver.update_weights(st);
  AnechoicFit best = finish(solver, st, o);
  best.vaf = vaf(trials, reconstruct(best));
  best.iterations = iterations;
  best.best_restart = r_best;
  best.restart_vaf = restart_vaf;
  return best;
}

}  // namespace synergy
