// PCC dynamics: the model's constants, the dispatch to the sweeps, the per-segment elastic force,
// the tip. See dynamics.hpp for the model and conventions.
#include "core/dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/elastic.hpp"
#include "core/status.hpp"

namespace softik::core {

DynamicsData::DynamicsData(const PccDynamics& model) {
  const int n = model.dof();
  M.setZero(n, n);
  Mw.setZero(n);
  Cqd.setZero(n);
  G.setZero(n);
  Kq.setZero(n);
  dKq.setZero(n, n);
  auto& s = scratch;
  s.jbv.resize(n);
  s.jbw.resize(n);
  s.jv.resize(n);
  s.jw.resize(n);
  s.djbv.resize(n);
  s.djbw.resize(n);
  s.djv.resize(n);
  s.djw.resize(n);
  s.pjbv.resize(n);
  s.pjv.resize(n);
  s.dpjbv.resize(n);
  s.dpjv.resize(n);
  s.pjbw.resize(n);
  s.pjw.resize(n);
  s.cols.resize(n);
  s.tw.resize(n);
}

PccDynamics::PccDynamics(const RobotModel& model, const DynamicsConfig& params) : params_(params) {
  segments_ = model.segment_count();
  planar_ = model.planar();
  vps_ = planar_ ? 2 : 3;
  n_ = segments_ * vps_;
  SOFTIK_CHECK(segments_ >= 1, "at least one segment, got " << segments_);
  for (const auto& s : model.segments) {
    l0_.push_back(s.length_mm * 1e-3);
    mass_.push_back(params.line_density_kg_per_m * s.length_mm * 1e-3);
  }
  gauss_legendre_01(params.quadrature_points, nodes_, weights_);
  if (planar_) {
    // local x -> world Y, local y -> world Z, local z -> world X.
    base_ << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  } else {
    base_.setIdentity();
  }
  gravity_local_ = base_.transpose() * params.gravity_mps2;
  c_rot_ = 0.25 * params.radius_m * params.radius_m;
  if (segments_ == 1 && vps_ == 3) {
    // The one-segment kernel's lanes: the quadrature points, the payload's tip, zero padding.
    for (std::size_t g = 0; g < nodes_.size(); ++g) {
      lane_s_.push_back(nodes_[g] * l0_[0]);
      lane_dm_.push_back(mass_[0] * weights_[g]);
      lane_point_.push_back(0.0);
      lane_rot_.push_back(c_rot_);
    }
    if (params.payload_kg > 0.0) {
      lane_s_.push_back(l0_[0]);
      lane_dm_.push_back(0.0);
      lane_point_.push_back(params.payload_kg);
      lane_rot_.push_back(0.0);
    }
    for (double x : lane_s_) lane_s_max_ = std::max(lane_s_max_, x);
    while (lane_s_.size() % 4 != 0) {
      lane_s_.push_back(0.0);
      lane_dm_.push_back(0.0);
      lane_point_.push_back(0.0);
      lane_rot_.push_back(0.0);
    }
  }
  damping_.resize(n_);
  creep_decay_.setZero(n_);
  creep_coupling_.setZero(n_);
  creep_gain_.setZero(n_);
  creep_storage_.setZero(n_);
  creep_dissipation_.setZero(n_);
  for (int i = 0; i < segments_; ++i) {
    for (int c = 0; c < vps_; ++c) {
      const int j = i * vps_ + c;
      const int kind = c == 0 ? 0 : 1;  // elongation, bending
      damping_[j] = kind == 0 ? params.damping_elongation : params.damping_bending;
      if (params.creep) {
        creep_decay_[j] = params.creep_decay[kind];
        creep_coupling_[j] = params.creep_coupling[kind];
        creep_gain_[j] = params.creep_gain[kind];
        if (creep_coupling_[j] > 0.0) {
          creep_storage_[j] = creep_gain_[j] / creep_coupling_[j];
          creep_dissipation_[j] = creep_storage_[j] * creep_decay_[j];
        }
      }
    }
  }
}

double PccDynamics::creep_energy(const Eigen::VectorXd& lam) const {
  SOFTIK_CHECK_SIZE(lam.size(), n_);
  double e = 0.0;
  const double* w = creep_storage_.data();
  for (int j = 0; j < n_; ++j) e += w[j] * lam[j] * lam[j];
  return 0.5 * e;
}

void PccDynamics::evaluate_with(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, unsigned parts,
                                DynamicsData& data, const Eigen::VectorXd* w, bool kernel) const {
  SOFTIK_CHECK_SIZE(q.size(), n_);
  SOFTIK_CHECK_SIZE(data.G.size(), n_);
  if (parts & kCoriolis) SOFTIK_CHECK_SIZE(qd.size(), n_);
  if (parts & kMassTimes) SOFTIK_CHECK(w && w->size() == n_, "a vector w of size " << n_);
  if (kernel && !lane_s_.empty()) {
    sweep_one_segment(q, qd, w, parts, data);
  } else if (planar_) {
    sweep_planar(q, qd, w, parts, data);
  } else {
    sweep_spatial(q, qd, w, parts, data);
  }
  const bool energies = (parts & kForcesOnly) == 0;
  if (!energies) data.gravity_energy = std::numeric_limits<double>::quiet_NaN();
  if (!(parts & kNoElastic)) {
    elastic(q, data.Kq, energies ? &data.elastic_energy : nullptr,
            (parts & kElasticJacobian) ? &data.dKq : nullptr);
    if (!energies) data.elastic_energy = std::numeric_limits<double>::quiet_NaN();
  }
  if (parts & kMass) {
    // 1/2 qd^T M qd without a temporary.
    double T = 0.0;
    if (qd.size() == n_) {
      const double* M = data.M.data();
      for (int k = 0; k < n_; ++k) {
        double c = 0.0;
        for (int j = 0; j < n_; ++j) c += M[j + n_ * k] * qd[j];
        T += qd[k] * c;
      }
    }
    data.kinetic = 0.5 * T;
  }
}

void PccDynamics::elastic(const Eigen::VectorXd& q, Eigen::VectorXd& Kq, double* energy,
                          Eigen::MatrixXd* jacobian) const {
  SOFTIK_CHECK_SIZE(q.size(), n_);
  if (Kq.size() != n_) Kq.resize(n_);
  if (jacobian) {
    if (jacobian->rows() != n_ || jacobian->cols() != n_) jacobian->resize(n_, n_);
    if (segments_ > 1) jacobian->setZero();  // the blocks off the diagonal
  }
  if (segments_ == 1) {  // one segment: straight into the outputs
    double J[9];
    secant_elastic_force(params_, l0_[0], q[0], q[1], vps_ == 3 ? q[2] : 0.0, vps_, Kq.data(),
                         energy, jacobian ? J : nullptr);
    if (jacobian) {
      double* d = jacobian->data();
      for (int r = 0; r < vps_; ++r)
        for (int c = 0; c < vps_; ++c) d[r + vps_ * c] = J[r * vps_ + c];
    }
    return;
  }
  double u_total = 0.0, J[9];
  for (int s = 0; s < segments_; ++s) {
    const int off = s * vps_;
    double u = 0.0;
    secant_elastic_force(params_, l0_[s], q[off], q[off + 1], (vps_ == 3) ? q[off + 2] : 0.0, vps_,
                         Kq.data() + off, energy ? &u : nullptr, jacobian ? J : nullptr);
    u_total += u;
    if (jacobian)
      for (int r = 0; r < vps_; ++r)
        for (int c = 0; c < vps_; ++c) (*jacobian)(off + r, off + c) = J[r * vps_ + c];
  }
  if (energy) *energy = u_total;
}

Eigen::Vector3d PccDynamics::tip_position_m(const Eigen::VectorXd& q) const {
  SOFTIK_CHECK_SIZE(q.size(), n_);
  // Chain the segments' tips: p = pb + Rb p_i, Rb = Rb R_i.
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (int s = 0; s < segments_; ++s) {
    const int off = s * vps_;
    ArcPoint<double> ap;
    arc_point(l0_[s], q[off], q[off + 1], vps_ == 3 ? q[off + 2] : 0.0, ap, true, true);
    Eigen::Matrix3d Ri;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) Ri(r, c) = ap.R[r][c];
    p += R * Eigen::Vector3d(ap.p[0], ap.p[1], ap.p[2]);
    R = R * Ri;
  }
  return base_ * p;
}

}  // namespace softik::core
