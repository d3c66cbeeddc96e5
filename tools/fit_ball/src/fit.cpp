#include "tt/ball_fit/fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cmath>

namespace tt::ball_fit {
bool fitStateBlock(const ball::BallModel& model, const LabFrame& frame, const Flight& flight,
                   std::size_t first, std::size_t last, int size, ball::BallState& state);

namespace {

// kd, km, K(3), b(3), restitution, friction, table_z, normal offset, linear spin gain
constexpr int kGlobals = 13;

using VecG = Eigen::Matrix<double, kGlobals, 1>;
using MatG = Eigen::Matrix<double, kGlobals, kGlobals>;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

VecG packGlobals(const ball::BallModel& m, const LabFrame& f) {
  VecG g;
  g << m.flight.drag_kd, m.flight.magnus_km, m.bounce.linear.k, m.bounce.linear.b,
      m.bounce.spin.restitution, m.bounce.spin.friction, f.table_z, m.bounce.spin.normal_offset,
      m.bounce.linear.spin_gain;
  return g;
}

void unpackGlobals(const VecG& g, ball::BallModel& m, LabFrame& f) {
  m.flight.drag_kd = g[0];
  m.flight.magnus_km = g[1];
  m.bounce.linear.k = g.segment<3>(2);
  m.bounce.linear.b = g.segment<3>(5);
  m.bounce.spin.restitution = g[8];
  m.bounce.spin.friction = g[9];
  f.table_z = g[10];
  m.bounce.spin.normal_offset = g[11];
  m.bounce.linear.spin_gain = g[12];
}

// Per-flight unknowns: position, velocity and (with spin) spin at the first sample.
ball::BallState stateOf(const VecX& x) {
  ball::BallState s;
  s.position = x.head<3>();
  s.velocity = x.segment<3>(3);
  if (x.size() == 9) {
    s.spin = x.tail<3>();
  }
  return s;
}

// Residuals (world, weighted) of one flight over [first, last).
Eigen::VectorXd residuals(const ball::BallModel& m, const LabFrame& frame, const Flight& f,
                          std::size_t first, std::size_t last, const VecX& x,
                          const Eigen::VectorXd* weights, std::vector<Vec3>& scratch) {
  ball::BallState s = stateOf(x);
  s.t = f.t[first];
  simulateSamples(m, s, f, first, last, scratch);
  Eigen::VectorXd r(static_cast<Eigen::Index>(3 * (last - first)));
  for (std::size_t i = first; i < last; ++i) {
    const Vec3 d = scratch[i - first] - frame.toWorld(f.p[i]);
    r.segment<3>(static_cast<Eigen::Index>(3 * (i - first))) = d;
  }
  if (weights != nullptr) {
    r = r.cwiseProduct(*weights);
  }
  return r;
}

Eigen::VectorXd huberWeights(const Eigen::VectorXd& r, double c) {
  Eigen::VectorXd w(r.size());
  for (Eigen::Index i = 0; i + 2 < r.size(); i += 3) {
    const double n = r.segment<3>(i).norm();
    const double wi = n <= c ? 1.0 : std::sqrt(c / n);
    w.segment<3>(i).setConstant(wi);
  }
  return w;
}

VecX initialGuess(const LabFrame& frame, const Flight& f, std::size_t first, std::size_t last,
                  int size) {
  // Straight-line fit of the first few samples (gravity-corrected velocity).
  const std::size_t n = std::min<std::size_t>(6, last - first);
  const Vec3 p0 = frame.toWorld(f.p[first]);
  const Vec3 p1 = frame.toWorld(f.p[first + n - 1]);
  const double dt = f.t[first + n - 1] - f.t[first];
  Vec3 v = (p1 - p0) / dt;
  v.z() += 0.5 * 9.8 * dt;
  VecX x = VecX::Zero(size);
  x.head<3>() = p0;
  x.segment<3>(3) = v;
  return x;
}

}  // namespace

void simulateSamples(const ball::BallModel& model, const ball::BallState& initial,
                     const Flight& flight, std::size_t first, std::size_t last,
                     std::vector<Vec3>& out) {
  out.resize(last - first);
  ball::BallState s = initial;
  ball::FlyOptions opt;
  opt.check_net = false;
  for (std::size_t i = first; i < last; ++i) {
    opt.t_end = flight.t[i];
    for (;;) {
      const auto ev = ball::flyToNextEvent(model, s, opt);
      if (ev != ball::FlightEvent::kTableBounce) {
        break;
      }
    }
    out[i - first] = s.position;
  }
}

bool fitState(const ball::BallModel& model, const LabFrame& frame, const Flight& flight,
              std::size_t first, std::size_t last, ball::BallState& state) {
  return fitStateBlock(model, frame, flight, first, last, 6, state);
}

bool fitStateBlock(const ball::BallModel& model, const LabFrame& frame, const Flight& flight,
                   std::size_t first, std::size_t last, int size, ball::BallState& state) {
  if (last - first < 3) {
    return false;
  }
  std::vector<Vec3> scratch;
  VecX x = initialGuess(frame, flight, first, last, size);
  if (size == 9) {
    x.tail<3>() = state.spin;
  }
  double lambda = 1e-3;
  VecX r = residuals(model, frame, flight, first, last, x, nullptr, scratch);
  double cost = r.squaredNorm();
  bool converged = false;
  for (int iter = 0; iter < 40; ++iter) {
    MatX j(r.size(), size);
    for (int k = 0; k < size; ++k) {
      VecX xp = x;
      const double h = k < 6 ? 1e-6 : 1e-3;
      xp[k] += h;
      j.col(k) = (residuals(model, frame, flight, first, last, xp, nullptr, scratch) - r) / h;
    }
    const MatX jtj = j.transpose() * j;
    const VecX jtr = j.transpose() * r;
    MatX a = jtj;
    a.diagonal() += lambda * jtj.diagonal() + VecX::Constant(size, 1e-12);
    const VecX dx = -a.ldlt().solve(jtr);
    const VecX xn = x + dx;
    const VecX rn = residuals(model, frame, flight, first, last, xn, nullptr, scratch);
    if (rn.squaredNorm() < cost) {
      x = xn;
      r = rn;
      const double gain = cost - rn.squaredNorm();
      cost = rn.squaredNorm();
      lambda *= 0.3;
      if (gain < 1e-12 * std::max(1.0, cost) || dx.norm() < 1e-9) {
        converged = true;
        break;
      }
    } else {
      lambda *= 10.0;
      if (lambda > 1e8) {
        converged = true;  // cannot improve: at the minimum
        break;
      }
    }
  }
  state = stateOf(x);
  state.t = flight.t[first];
  return converged || cost < 1e-2;
}

FitReport fitFlights(const std::vector<const Flight*>& flights, const ball::BallModel& model,
                     const LabFrame& frame, const FitOptions& options,
                     const FitProgress& progress) {
  FitReport rep;
  rep.model = model;
  rep.frame = frame;
  if (!options.fit_spin) {
    rep.model.flight.magnus_km = 0.0;
  }
  const int L = options.fit_spin ? 9 : 6;
  const std::size_t nf = flights.size();
  std::vector<VecX> states(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    ball::BallState s;
    (void)fitStateBlock(rep.model, rep.frame, *flights[f], 0, flights[f]->size(), 6, s);
    states[f] = VecX::Zero(L);
    states[f].head<3>() = s.position;
    states[f].segment<3>(3) = s.velocity;
    if (L == 9) {
      // Start from the launcher's nominal spin class (topspin about z x heading).
      const double nominal = flights[f]->spin_class == "topspin"    ? 250.0
                             : flights[f]->spin_class == "backspin" ? -300.0
                                                                    : 0.0;
      Vec3 heading = s.velocity;
      heading.z() = 0.0;
      states[f].tail<3>() = nominal * Vec3::UnitZ().cross(heading.normalized());
    }
  }
  const bool linear = rep.model.bounce.kind == ball::BounceKind::kLinear;
  const bool lin = options.fit_bounce && linear;
  const bool imp = options.fit_bounce && !linear;
  const bool active[kGlobals] = {options.fit_drag,
                                 options.fit_spin && options.fit_magnus,
                                 lin,
                                 lin,
                                 lin,
                                 lin,
                                 lin,
                                 lin,
                                 imp,
                                 imp,
                                 options.fit_table_z,
                                 imp,
                                 lin && options.fit_spin && options.fit_spin_gain};
  std::vector<Vec3> scratch;
  std::vector<Eigen::VectorXd> weights(nf);

  auto totalCost = [&](const ball::BallModel& m, const LabFrame& fr, const std::vector<VecX>& xs,
                       bool update_weights) {
    double c = 0.0;
    for (std::size_t f = 0; f < nf; ++f) {
      const Flight& fl = *flights[f];
      if (update_weights) {
        weights[f] = huberWeights(residuals(m, fr, fl, 0, fl.size(), xs[f], nullptr, scratch),
                                  options.huber_m);
      }
      c += residuals(m, fr, fl, 0, fl.size(), xs[f], &weights[f], scratch).squaredNorm();
    }
    return c;
  };

  double cost = totalCost(rep.model, rep.frame, states, true);
  double lambda = 1e-3;
  for (int iter = 0; iter < options.iterations; ++iter) {
    VecG g = packGlobals(rep.model, rep.frame);
    MatG v = MatG::Zero();
    VecG eb = VecG::Zero();
    std::vector<MatX> u(nf);
    std::vector<MatX> w(nf);
    std::vector<VecX> ea(nf);
    for (std::size_t f = 0; f < nf; ++f) {
      const Flight& fl = *flights[f];
      const Eigen::VectorXd r =
          residuals(rep.model, rep.frame, fl, 0, fl.size(), states[f], &weights[f], scratch);
      MatX ja(r.size(), L);
      MatX jb = MatX::Zero(r.size(), kGlobals);
      for (int k = 0; k < L; ++k) {
        VecX xp = states[f];
        const double h = k < 6 ? 1e-6 : 1e-3;
        xp[k] += h;
        ja.col(k) =
            (residuals(rep.model, rep.frame, fl, 0, fl.size(), xp, &weights[f], scratch) - r) / h;
      }
      for (int k = 0; k < kGlobals; ++k) {
        if (!active[k]) {
          continue;
        }
        VecG gp = g;
        const double h = k == 1 ? 1e-7 : 1e-6;
        gp[k] += h;
        ball::BallModel mp = rep.model;
        LabFrame fp = rep.frame;
        unpackGlobals(gp, mp, fp);
        jb.col(k) = (residuals(mp, fp, fl, 0, fl.size(), states[f], &weights[f], scratch) - r) / h;
      }
      u[f] = ja.transpose() * ja;
      w[f] = ja.transpose() * jb;
      ea[f] = ja.transpose() * r;
      v += jb.transpose() * jb;
      eb += jb.transpose() * r;
    }
    // Levenberg-Marquardt step by the Schur complement over flight blocks.
    for (int attempt = 0; attempt < 8; ++attempt) {
      MatG s = v;
      s.diagonal() += lambda * v.diagonal();
      VecG rhs = -eb;
      std::vector<MatX> uinv(nf);
      for (std::size_t f = 0; f < nf; ++f) {
        MatX uf = u[f];
        uf.diagonal() += lambda * u[f].diagonal() + VecX::Constant(L, 1e-12);
        uinv[f] = uf.inverse();
        s -= w[f].transpose() * uinv[f] * w[f];
        rhs += w[f].transpose() * uinv[f] * ea[f];
      }
      for (int k = 0; k < kGlobals; ++k) {
        if (!active[k]) {
          s.row(k).setZero();
          s.col(k).setZero();
          s(k, k) = 1.0;
          rhs[k] = 0.0;
        }
      }
      const VecG dg = s.ldlt().solve(rhs);
      std::vector<VecX> trial(nf);
      for (std::size_t f = 0; f < nf; ++f) {
        trial[f] = states[f] + uinv[f] * (-ea[f] - w[f] * dg);
      }
      ball::BallModel mt = rep.model;
      LabFrame ft = rep.frame;
      unpackGlobals(g + dg, mt, ft);
      const double c = totalCost(mt, ft, trial, false);
      if (c < cost) {
        rep.model = mt;
        rep.frame = ft;
        states = trial;
        cost = c;
        lambda = std::max(1e-7, lambda * 0.3);
        break;
      }
      lambda *= 10.0;
    }
    cost = totalCost(rep.model, rep.frame, states, true);  // re-weight at the new solution
    rep.iterations = iter + 1;
    if (progress) {
      std::size_t n = 0;
      for (const Flight* fl : flights) {
        n += fl->size();
      }
      progress(iter + 1, std::sqrt(cost / static_cast<double>(n)), rep);
    }
  }

  // Report per-flight residuals (unweighted).
  double sum = 0.0;
  std::size_t count = 0;
  rep.flights.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    const Flight& fl = *flights[f];
    const Eigen::VectorXd r =
        residuals(rep.model, rep.frame, fl, 0, fl.size(), states[f], nullptr, scratch);
    const std::size_t bounce = fl.lowestSample();
    double pre = 0.0;
    double post = 0.0;
    std::size_t npre = 0;
    std::size_t npost = 0;
    for (std::size_t i = 0; i < fl.size(); ++i) {
      const double e2 = r.segment<3>(static_cast<Eigen::Index>(3 * i)).squaredNorm();
      (i <= bounce ? pre : post) += e2;
      (i <= bounce ? npre : npost) += 1;
    }
    FlightFit& out = rep.flights[f];
    out.initial = stateOf(states[f]);
    out.rms = std::sqrt((pre + post) / static_cast<double>(fl.size()));
    out.rms_before_bounce = npre ? std::sqrt(pre / static_cast<double>(npre)) : 0.0;
    out.rms_after_bounce = npost ? std::sqrt(post / static_cast<double>(npost)) : 0.0;
    sum += pre + post;
    count += fl.size();
  }
  rep.rms = std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, count)));
  return rep;
}

}  // namespace tt::ball_fit
