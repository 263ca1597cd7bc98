// SPDX-License-Identifier: Apache-2.0
// The segmentation's data and likelihood (runtime/promp/): input checks, the speed profile and
// its minima (candidate boundaries), resampled candidate segments and the ProMP scores (Eq. 5):
// the EM's tempered one, the exact start-conditioned density and the NIW evidence of K.
#include "runtime/promp/segmentation_model.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Cholesky>

#include "util/threads.hpp"

namespace mpg::promp::segmentation_detail {

namespace {

// The speed profile: central differences over +-h samples, each DOF divided by its velocity
// scale, the Euclidean norm, smoothed by a moving average of 2h + 1 samples.
Eigen::VectorXd speed_profile(const Demonstration& demo, Eigen::Index h,
                              const Eigen::VectorXd& vscale) {
  const Eigen::Index T = demo.time.size();
  Eigen::VectorXd s(T);
  for (Eigen::Index t = 0; t < T; ++t) {
    const Eigen::Index a = std::max<Eigen::Index>(0, t - h), b = std::min(T - 1, t + h);
    const Eigen::RowVectorXd v =
        (demo.positions.row(b) - demo.positions.row(a)) / (demo.time(b) - demo.time(a));
    s(t) = (v.array() / vscale.transpose().array()).matrix().norm();
  }
  Eigen::VectorXd out(T);
  for (Eigen::Index t = 0; t < T; ++t) {
    const Eigen::Index a = std::max<Eigen::Index>(0, t - h), b = std::min(T - 1, t + h);
    out(t) = s.segment(a, b - a + 1).mean();
  }
  return out;
}

// Raw per-DOF velocities of every recording, for the velocity scales (95th percentile of |v|).
Eigen::VectorXd velocity_scales(const std::vector<Segment>& recs, Eigen::Index D) {
  Eigen::VectorXd scale(D);
  for (Eigen::Index d = 0; d < D; ++d) {
    std::vector<double> v;
    for (const Segment& r : recs) {
      const Demonstration& x = r.demo;
      for (Eigen::Index t = 1; t < x.time.size(); ++t)
        v.push_back(std::abs(x.positions(t, d) - x.positions(t - 1, d)) /
                    (x.time(t) - x.time(t - 1)));
    }
    const auto k = static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    scale(d) = v[static_cast<size_t>(k)];
  }
  const double floor = std::max(0.1 * scale.maxCoeff(), 1e-12);
  return scale.cwiseMax(floor);
}

// Candidates: 0, T - 1 and every sample that is the smallest speed within +-radius (the first
// of ties), at least radius from the ends. Deep: below 0.35 of the lower neighbouring peak.
void find_candidates(const Eigen::VectorXd& s, Prepared& rec) {
  const Eigen::Index T = s.size(), R = rec.radius;
  rec.cand = {0};
  for (Eigen::Index t = R; t + R <= T - 1; ++t) {
    const Eigen::Index a = t - R, b = t + R;
    Eigen::Index where = 0;
    s.segment(a, b - a + 1).minCoeff(&where);
    if (a + where == t) rec.cand.push_back(t);
  }
  rec.cand.push_back(T - 1);
  const size_t C = rec.cand.size();
  rec.deep.assign(C, 1);
  for (size_t c = 1; c + 1 < C; ++c) {
    const Eigen::Index p = rec.cand[c - 1], t = rec.cand[c], n = rec.cand[c + 1];
    const double left = s.segment(p, t - p + 1).maxCoeff();
    const double right = s.segment(t, n - t + 1).maxCoeff();
    rec.deep[c] = s(t) < 0.35 * std::min(left, right) ? 1 : 0;  // the ends stay 1
  }
}

// The resampled segment a..b at the M phases, M x D.
Eigen::MatrixXd resample(const Demonstration& demo, Eigen::Index a, Eigen::Index b,
                         const Eigen::VectorXd& phases) {
  Eigen::MatrixXd Y(phases.size(), demo.positions.cols());
  for (Eigen::Index m = 0; m < phases.size(); ++m) Y.row(m) = interpolate(demo, a, b, phases(m));
  return Y;
}

// The score of segment_score for the resampled segment Y; -inf as soon as offset + the score
// cannot exceed `bound`. Every term is rounded monotonically, so the partial bound is at least
// the full score in floating point too, and an unpruned score has the bits of the full sum.
double raw_score(const Context& ctx, const Model& model, const Eigen::MatrixXd& Y, double samples,
                 double duration, double offset = 0.0,
                 double bound = -std::numeric_limits<double>::infinity()) {
  const Eigen::Index M = ctx.phases.size();
  const double z = (duration - model.dur_mean) / model.dur_sd;
  const double dur = -0.5 * z * z - model.dur_log_norm;
  const double weight = samples / static_cast<double>(M - 1);
  const Eigen::VectorXd start = (Y.row(0) - model.mean.row(0)).transpose();
  double quad = 0.0;
  for (Eigen::Index m = 1; m < M; ++m) {
    const auto r = Y.row(m).transpose() - model.mean.row(m).transpose() -
                   model.G[static_cast<size_t>(m)].cwiseProduct(start);
    quad += (r.array().square() * model.inv_var.row(m).transpose().array()).sum();
    if (offset + (weight * (model.log_norm - 0.5 * quad) + dur + model.log_pi) <= bound)
      return -std::numeric_limits<double>::infinity();
  }
  const double fit = model.log_norm - 0.5 * quad;
  return weight * fit + dur + model.log_pi;
}

std::string check_options(const SegmentationOptions& o) {
  if (o.k_min < 1 || o.k_max < o.k_min)
    return fmt::format("need 1 <= k_min <= k_max, got {} and {}", o.k_min, o.k_max);
  if (!(o.min_duration > 0.0) || !(o.max_duration > o.min_duration))
    return fmt::format("need 0 < min_duration < max_duration, got {} s and {} s", o.min_duration,
                       o.max_duration);
  if (o.max_span < 1) return fmt::format("max_span must be >= 1, got {}", o.max_span);
  if (o.phases < 2) return fmt::format("phases must be >= 2, got {}", o.phases);
  if (o.iterations < 1) return fmt::format("iterations must be >= 1, got {}", o.iterations);
  if (auto bad = check_basis(o.learn.basis)) return *bad;
  return {};
}

}  // namespace

Eigen::RowVectorXd interpolate(const Demonstration& demo, Eigen::Index a, Eigen::Index b,
                               double z) {
  const double t = demo.time(a) + z * (demo.time(b) - demo.time(a));
  const auto* begin = demo.time.data() + a;
  const auto* end = demo.time.data() + b + 1;
  Eigen::Index j = static_cast<Eigen::Index>(std::upper_bound(begin, end, t) - demo.time.data());
  j = std::clamp<Eigen::Index>(j, a + 1, b);
  const double u = (t - demo.time(j - 1)) / (demo.time(j) - demo.time(j - 1));
  return (1.0 - u) * demo.positions.row(j - 1) + u * demo.positions.row(j);
}

Demonstration slice(const Demonstration& demo, Eigen::Index a, Eigen::Index b) {
  return Demonstration{demo.time.segment(a, b - a + 1), demo.positions.middleRows(a, b - a + 1)};
}

Expected<Context> prepare(const std::vector<Segment>& recordings,
                          const SegmentationOptions& options) {
  if (recordings.empty()) return make_error("segmentation: no recordings");
  if (std::string bad = check_options(options); !bad.empty())
    return make_error("segmentation: " + bad);
  Context ctx;
  ctx.options = &options;
  ctx.D = recordings.front().demo.positions.cols();
  for (const Segment& r : recordings) {
    if (r.dof_names != recordings.front().dof_names)
      return make_error(fmt::format(
          "{}: DOF columns [{}] differ from [{}] in {}", r.source, fmt::join(r.dof_names, ","),
          fmt::join(recordings.front().dof_names, ","), recordings.front().source));
    const Demonstration& d = r.demo;
    if (d.time.size() < 2 || d.positions.rows() != d.time.size() || !d.positions.allFinite() ||
        !d.time.allFinite())
      return make_error(fmt::format("{}: needs at least 2 finite samples", r.source));
    for (Eigen::Index t = 1; t < d.time.size(); ++t)
      if (!(d.time(t) > d.time(t - 1)))
        return make_error(fmt::format("{}: time does not increase at sample {}", r.source, t + 1));
    const double len = d.time(d.time.size() - 1) - d.time(0);
    if (len < options.min_duration)
      return make_error(fmt::format(
          "{}: the recording lasts {:g} s ({} samples), shorter than the shortest primitive "
          "(min duration {:g} s)",
          // At its last sample, where it ends too early.
          r.last_line > 0 ? fmt::format("{}:{}:1", r.source, r.last_line) : r.source, len,
          d.time.size(), options.min_duration));
  }
  ctx.phases = linspace_phases(options.phases);
  const Eigen::VectorXd vscale = velocity_scales(recordings, ctx.D);
  ctx.scale = Eigen::VectorXd::Zero(ctx.D);
  Eigen::Index total = 0;
  for (const Segment& r : recordings) {
    const Eigen::RowVectorXd mu = r.demo.positions.colwise().mean();
    ctx.scale += (r.demo.positions.rowwise() - mu).colwise().squaredNorm().transpose();
    total += r.demo.time.size();
  }
  ctx.scale = (ctx.scale / static_cast<double>(total)).cwiseSqrt();
  ctx.scale = ctx.scale.cwiseMax(std::max(0.1 * ctx.scale.maxCoeff(), 1e-12));
  const auto S = static_cast<size_t>(options.max_span);
  for (const Segment& r : recordings) {
    Prepared rec;
    rec.demo = &r.demo;
    const Eigen::Index T = r.demo.time.size();
    const double dt = (r.demo.time(T - 1) - r.demo.time(0)) / static_cast<double>(T - 1);
    rec.radius = std::max<Eigen::Index>(1, std::lround(0.5 * options.min_duration / dt));
    const Eigen::Index h = std::max<Eigen::Index>(1, rec.radius / 2);
    find_candidates(speed_profile(r.demo, h, vscale), rec);
    for (size_t c = 1; c < rec.cand.size(); ++c) ctx.initial_segments += rec.deep[c];
    ctx.recs.push_back(std::move(rec));
  }
  // The candidate segments, resampled and fitted (Eq. 2), one recording per task.
  parallel_for(static_cast<unsigned>(ctx.recs.size()), [&](unsigned r) {
    Prepared& rec = ctx.recs[r];
    const Demonstration& demo = *rec.demo;
    rec.resampled.resize(rec.cand.size() * S);
    rec.fits.resize(rec.cand.size() * S);
    for (size_t i = 0; i + 1 < rec.cand.size(); ++i) {
      for (size_t s = 1; s <= S && i + s < rec.cand.size(); ++s) {
        const Eigen::Index a = rec.cand[i], b = rec.cand[i + s];
        if (s > 1 && demo.time(b) - demo.time(a) > options.max_duration) break;
        rec.resampled[i * S + s - 1] = resample(demo, a, b, ctx.phases);
        rec.fits[i * S + s - 1] = fit_demonstration(slice(demo, a, b), options.learn);
      }
    }
  });
  return ctx;
}

void set_phase_model(const Context& ctx, const ProMP& p, Model& model) {
  const Eigen::Index M = ctx.phases.size(), D = ctx.D, n = p.basis.n;
  // Psi_z = I_D (x) phi(z)^T for every phase, then the blocks of the joint Gaussian.
  std::vector<Eigen::MatrixXd> Psi(static_cast<size_t>(M), Eigen::MatrixXd::Zero(D, D * n));
  Eigen::VectorXd phi(n);
  for (Eigen::Index m = 0; m < M; ++m) {
    basis_values(p.basis, ctx.phases(m), phi);
    for (Eigen::Index d = 0; d < D; ++d)
      Psi[static_cast<size_t>(m)].block(d, d * n, 1, n) = phi.transpose();
  }
  const Eigen::MatrixXd Sigma_Psi0T = p.Sigma_w * Psi[0].transpose();  // Dn x D
  Eigen::MatrixXd S_00 = Psi[0] * Sigma_Psi0T;
  S_00 += p.Sigma_obs;
  model.mean.resize(M, D);
  model.inv_var = Eigen::MatrixXd::Ones(M, D);
  model.G.assign(static_cast<size_t>(M), Eigen::VectorXd::Zero(D));
  model.log_norm = 0.0;
  for (Eigen::Index m = 0; m < M; ++m) {
    const Eigen::MatrixXd& Psi_m = Psi[static_cast<size_t>(m)];
    model.mean.row(m) = (Psi_m * p.mu_w).transpose();  // Eq. 5
    if (m == 0) continue;
    // Each DOF conditioned on its own start only (a diagonal gain).
    const Eigen::VectorXd S_z0 = (Psi_m * Sigma_Psi0T).diagonal();
    const Eigen::VectorXd S_zz = (Psi_m * p.Sigma_w * Psi_m.transpose()).diagonal();
    // The gain is clamped to [0, 1]: a start offset persists or fades, it never flips, so
    // one primitive cannot explain two opposite movements (close and open) by its start.
    const Eigen::VectorXd G = S_z0.cwiseQuotient(S_00.diagonal()).cwiseMax(0.0).cwiseMin(1.0);
    const Eigen::VectorXd var =
        (S_zz - 2.0 * G.cwiseProduct(S_z0) + G.cwiseProduct(G).cwiseProduct(S_00.diagonal()) +
         p.Sigma_obs.diagonal())
            .cwiseMax(1e-12);
    model.G[static_cast<size_t>(m)] = G;
    model.inv_var.row(m) = var.cwiseInverse().transpose();
    model.log_norm += -0.5 * (2.0 * std::numbers::pi * var.array()).log().sum();
  }
  model.mu_w = p.mu_w;
  model.sigma_obs = p.Sigma_obs.diagonal();
  model.chol_w.resize(static_cast<size_t>(D));
  for (Eigen::Index d = 0; d < D; ++d)
    model.chol_w[static_cast<size_t>(d)] =
        p.Sigma_w.block(d * n, d * n, n, n).llt().matrixL().toDenseMatrix();
}

void fit_model(const Context& ctx, const std::vector<const DemoFit*>& fits, double share,
               Model& model) {
  set_phase_model(ctx, promp_from_fits("segment", fits, ctx.options->learn), model);
  double sum = 0.0, sq = 0.0;
  for (const DemoFit* f : fits) {
    sum += f->duration;
    sq += f->duration * f->duration;
  }
  const auto count = static_cast<double>(fits.size());
  model.dur_mean = sum / count;
  const double var = count > 1 ? std::max(0.0, (sq - sum * sum / count) / (count - 1)) : 0.0;
  model.dur_sd = std::max({std::sqrt(var), 0.05 * model.dur_mean, 1e-3});
  model.dur_log_norm = std::log(model.dur_sd * std::sqrt(2.0 * std::numbers::pi));
  model.log_pi = std::log(share);
}

SegmentStats segment_stats(const Demonstration& demo, Eigen::Index a, Eigen::Index b,
                           const Basis& basis) {
  const Eigen::MatrixXd Phi = basis_matrix(basis, phases_of(demo.time.segment(a, b - a + 1)));
  const auto Y = demo.positions.middleRows(a, b - a + 1);
  SegmentStats st;
  st.G = Phi.transpose() * Phi;
  st.phi0 = Phi.row(0).transpose();
  st.h = Phi.transpose() * Y;
  st.yy = Y.colwise().squaredNorm().transpose();
  st.y0 = Y.row(0).transpose();
  st.T = b - a + 1;
  st.duration = demo.time(b) - demo.time(a);
  return st;
}

double conditioned_block_log_density(const SegmentStats& st, Eigen::Index d,
                                     const Eigen::VectorXd& mu, const Eigen::MatrixXd& L,
                                     double sigma2) {
  const auto T = static_cast<double>(st.T);
  const Eigen::Index n = mu.size();
  constexpr double kLog2Pi = 1.8378770664093453;  // ln(2 pi)
  // C = sigma2 I + U U^T with U = Phi L: C^-1 = (I - U B^-1 U^T / sigma2) / sigma2 and
  // ln |C| = T ln sigma2 + ln |B| for B = I + U^T U / sigma2 = I + L^T G L / sigma2. The
  // residual r = y - Phi mu enters through Phi^T r = h - G mu and r^T r.
  const Eigen::VectorXd G_mu = st.G * mu;
  const Eigen::VectorXd Phi_r = st.h.col(d) - G_mu;
  const double rr = st.yy(d) - 2.0 * mu.dot(st.h.col(d)) + mu.dot(G_mu);
  Eigen::MatrixXd B = Eigen::MatrixXd::Identity(n, n);
  B.noalias() += L.transpose() * st.G * L / sigma2;
  const Eigen::LLT<Eigen::MatrixXd> llt(B);
  const Eigen::VectorXd q = L.transpose() * Phi_r;
  const double quad = (std::max(rr, 0.0) - q.dot(llt.solve(q)) / sigma2) / sigma2;
  const double log_det =
      T * std::log(sigma2) + 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  const double joint = -0.5 * (T * kLog2Pi + log_det + quad);
  // The start's marginal: phi_0^T Sigma phi_0 + sigma2.
  const double v0 = (L.transpose() * st.phi0).squaredNorm() + sigma2;
  const double r0 = st.y0(d) - st.phi0.dot(mu);
  const double start = -0.5 * (kLog2Pi + std::log(v0) + r0 * r0 / v0);
  return joint - start;
}

double niw_log_marginal(const Eigen::MatrixXd& X, const Eigen::VectorXd& mu0, double kappa0,
                        const Eigen::MatrixXd& Lambda0, double nu0) {
  const Eigen::Index d = X.rows();
  const auto N = static_cast<double>(X.cols());
  const auto dd = static_cast<double>(d);
  const double kappa_N = kappa0 + N, nu_N = nu0 + N;
  const Eigen::VectorXd xbar = X.rowwise().mean();
  const Eigen::MatrixXd centred = X.colwise() - xbar;
  const Eigen::VectorXd shift = xbar - mu0;
  Eigen::MatrixXd Lambda_N = Lambda0;
  Lambda_N.noalias() += centred * centred.transpose();
  Lambda_N.noalias() += (kappa0 * N / kappa_N) * shift * shift.transpose();
  // ln Gamma_d(a) = d (d - 1) / 4 ln pi + sum_{j=1..d} ln Gamma(a + (1 - j) / 2).
  const auto log_gamma_d = [&](double a) {
    double v = dd * (dd - 1.0) / 4.0 * std::log(std::numbers::pi);
    for (Eigen::Index j = 1; j <= d; ++j)
      v += std::lgamma(a + (1.0 - static_cast<double>(j)) / 2.0);
    return v;
  };
  const auto log_det = [](const Eigen::MatrixXd& A) {
    const Eigen::LLT<Eigen::MatrixXd> llt(A);
    return 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  };
  return -0.5 * N * dd * std::log(std::numbers::pi) + log_gamma_d(nu_N / 2.0) -
         log_gamma_d(nu0 / 2.0) + 0.5 * nu0 * log_det(Lambda0) - 0.5 * nu_N * log_det(Lambda_N) +
         0.5 * dd * std::log(kappa0 / kappa_N);
}

double exact_score(const Context& ctx, const Model& model, const SegmentStats& stats) {
  const Eigen::Index n = ctx.options->learn.basis.n;
  double sum = 0.0;
  for (Eigen::Index d = 0; d < ctx.D; ++d)
    sum += conditioned_block_log_density(stats, d, model.mu_w.segment(d * n, n),
                                         model.chol_w[static_cast<size_t>(d)], model.sigma_obs(d));
  const double z = (stats.duration - model.dur_mean) / model.dur_sd;
  return sum - 0.5 * z * z - model.dur_log_norm + model.log_pi;
}

double segment_score(const Context& ctx, const Model& model, std::size_t r, Eigen::Index a,
                     Eigen::Index b, bool with_prior) {
  const Demonstration& d = *ctx.recs[r].demo;
  const Eigen::MatrixXd Y = resample(d, a, b, ctx.phases);
  const double v = raw_score(ctx, model, Y, static_cast<double>(b - a), d.time(b) - d.time(a));
  return with_prior ? v : v - model.log_pi;
}

double bounded_score(const Context& ctx, const Model& model, std::size_t r, std::size_t i,
                     std::size_t span, double offset, double bound) {
  const Prepared& rec = ctx.recs[r];
  const auto S = static_cast<size_t>(ctx.options->max_span);
  const Eigen::Index a = rec.cand[i], b = rec.cand[i + span];
  return raw_score(ctx, model, rec.resampled[i * S + span - 1], static_cast<double>(b - a),
                   rec.demo->time(b) - rec.demo->time(a), offset, bound);
}

}  // namespace mpg::promp::segmentation_detail
