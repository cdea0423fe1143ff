// The QP balance controller's matrices, built in compiled code (issue #17).
//
// controllers/qp/qp_formulation.py, QpFormulation.build_state and BalanceQp.condensed_problem,
// operation for operation, and controllers/qp/osqp_workspace.py's layout of the condensed
// problem for OSQP. Every constant (the inequality matrix G_z, the cost diagonal, the
// bounds, the gains, the joint ranges) is computed by the Python formulation and handed
// over at construction: nothing of the QP's design is written here, only its arithmetic.
// controllers/qp/compiled_build.py wraps it and checks it against the Python build when it
// is made; tests/controllers/qp/test_compiled_build.py checks every array to 1e-12 on
// random states and whole trials for identical constraint activity.
//
// The two factorisations are Eigen's (LLT for M_pp, partial-pivoting LU for the reference
// system) where Python calls LAPACK's dposv and dgesv: the same algorithms, so the results
// agree to rounding, not bit for bit.
//
// Layout (rmp_pin/person/model.py): q = [deck (7), person (10)], v = [deck (6), person (9)];
// z = [a (9), w (6)] with w the deck-on-foot wrench [f, tau_O] in the foot frame.
#pragma once

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace qp_build {

constexpr int kNv = 9;       // person's velocity coordinates = torques
constexpr int kNz = 15;      // z = [a (9), w (6)]
constexpr int kNIneq = 27;   // COP (4), normal force (1), friction (4), joint ranges (18)
constexpr int kNUpper = kNv * (kNv + 1) / 2;

using Vec = Eigen::VectorXd;
using Vec9 = Eigen::Matrix<double, kNv, 1>;
using Vec15 = Eigen::Matrix<double, kNz, 1>;
using Vec27 = Eigen::Matrix<double, kNIneq, 1>;
using Mat9 = Eigen::Matrix<double, kNv, kNv>;
using Mat15x9 = Eigen::Matrix<double, kNz, kNv>;
using Mat27x15 = Eigen::Matrix<double, kNIneq, kNz>;
using Mat27x9 = Eigen::Matrix<double, kNIneq, kNv>;
using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// What build() found: the Python build raises (or the workspace refuses) in the same cases.
enum Status : int {
  kOk = 0,
  kMassNotPositiveDefinite = 1,  // dposv info != 0
  kReferenceSingular = 2,        // dgesv info != 0
  kNotFinite = 3,                // OsqpWorkspace: "the QP's data are not finite"
};

// The gains and setpoints of QpFormulation.build_state (QpGains; RmpParameters).
struct Gains {
  double hip_kp, hip_kd, leg_kp, leg_kd, mass_kp, mass_kd, leg_length_m, horizon_s;
  Eigen::Vector3d setpoint_masses_m;
  bool use_hip;
};

class QpBuilder {
 public:
  QpBuilder(pinocchio::Model model, const RowMatrix& inequality_matrix,
            const Vec& inequality_bound, const Vec& cost_diagonal, double regularisation,
            const Vec& lower, const Vec& upper, const std::vector<int>& fixed_rows,
            const RowMatrix& fixed_matrix, const Vec& q_min, const Vec& q_max,
            const Gains& gains, double osqp_infinity)
      : model_(std::move(model)),
        data_(model_),
        gains_(gains),
        regularisation_(regularisation),
        infinity_(osqp_infinity),
        fixed_rows_(fixed_rows) {
    if (model_.nq != 17 || model_.nv != 15 || inequality_matrix.rows() != kNIneq ||
        inequality_matrix.cols() != kNz || inequality_bound.size() != kNIneq ||
        cost_diagonal.size() != kNz || lower.size() != kNv || upper.size() != kNv ||
        q_min.size() != kNv || q_max.size() != kNv ||
        fixed_matrix.rows() != static_cast<Eigen::Index>(fixed_rows.size()) ||
        (fixed_matrix.rows() > 0 && fixed_matrix.cols() != kNv)) {
      throw std::invalid_argument("_rmp_pin_kernel.QpBuilder: arrays of the wrong shape");
    }
    for (const int row : fixed_rows) {
      if (row < 0 || row >= kNv) {
        throw std::invalid_argument("_rmp_pin_kernel.QpBuilder: fixed row out of range");
      }
    }
    g_z_ = inequality_matrix;
    h_z_base_ = inequality_bound;
    sqrt_cost_ = cost_diagonal.cwiseSqrt();
    lower_ = lower;
    upper_ = upper;
    fixed_matrix_ = fixed_matrix;
    q_min_ = q_min;
    q_max_ = q_max;
    q_full_ = Vec::Zero(17);
    v_full_ = Vec::Zero(15);
    a_full_ = Vec::Zero(15);
    task_.setZero();
    task_.block<kNv - 2, kNv - 2>(2, 2).setIdentity();
    // The OSQP arrays' constant parts: the bound rows' identity in A, the inequality
    // rows' lower bound -inf (clamped to OSQP's infinity) and the torque bounds.
    a_full_values_.setZero(kNv * (kNIneq + kNv));
    for (int j = 0; j < kNv; ++j) {
      a_full_values_[j * (kNIneq + kNv) + kNIneq + j] = 1.0;
    }
    l_full_.resize(kNIneq + kNv);
    u_full_.resize(kNIneq + kNv);
    l_full_.head<kNIneq>().setConstant(clamp(-std::numeric_limits<double>::infinity()));
    for (int j = 0; j < kNv; ++j) {
      l_full_[kNIneq + j] = clamp(lower_[j]);
      u_full_[kNIneq + j] = clamp(upper_[j]);
    }
    p_upper_.setZero(kNUpper);
    gradient_.setZero(kNv);
  }

  // QpFormulation.build_state + BalanceQp.condensed_problem + the OSQP layout.
  int build(const Eigen::Ref<const Eigen::Vector3d>& position_foot_in_world,
            const Eigen::Ref<const RowMat3>& rotation_foot_to_world,
            const Eigen::Ref<const Vec>& velocity_foot_local,
            const Eigen::Ref<const Vec>& acceleration_foot_local,
            const Eigen::Ref<const Vec>& q_person, const Eigen::Ref<const Vec>& v_person,
            double cop_desired_x, double cop_desired_y) {
    if (velocity_foot_local.size() != 6 || acceleration_foot_local.size() != 6 ||
        q_person.size() != 10 || v_person.size() != kNv) {
      throw std::invalid_argument(
          "_rmp_pin_kernel.QpBuilder.build: deck velocity and acceleration (6), q_person "
          "(10), v_person (9)");
    }
    q_full_.head<3>() = position_foot_in_world;
    q_full_.segment<4>(3) = Eigen::Quaterniond(RowMat3(rotation_foot_to_world)).coeffs();
    q_full_.tail<10>() = q_person;
    v_full_.head<6>() = velocity_foot_local;
    v_full_.tail<kNv>() = v_person;
    a_full_.head<6>() = acceleration_foot_local;
    pinocchio::rnea(model_, data_, q_full_, v_full_, a_full_);
    pinocchio::crba(model_, data_, q_full_);
    const Vec15 bias = data_.tau;
    const Mat9 m_pp = data_.M.bottomRightCorner<kNv, kNv>().selfadjointView<Eigen::Upper>();
    const Eigen::Matrix<double, 6, kNv> m_bp = data_.M.topRightCorner<6, kNv>();
    Eigen::LLT<Mat9> llt(m_pp);
    if (llt.info() != Eigen::Success) return kMassNotPositiveDefinite;
    const Mat9 m_inv = llt.solve(Mat9::Identity());
    const Vec9 m_inv_h = llt.solve(Vec9(bias.tail<kNv>()));
    selection_.topRows<kNv>() = m_inv;
    selection_.bottomRows<6>() = m_bp * m_inv;
    offset_.head<kNv>() = -m_inv_h;
    offset_.tail<6>() = bias.head<6>() - m_bp * m_inv_h;

    // Desired accelerations of the tasks (coordinates: ankle, leg, hip rotation vector
    // 2 sign(w) xyz, mass pairs).
    const Gains& g = gains_;
    Vec9 coords;
    coords.head<3>() = q_person.head<3>();
    const double hip_sign = q_person[6] >= 0.0 ? 2.0 : -2.0;
    coords.segment<3>(3) = hip_sign * q_person.segment<3>(3);
    coords.tail<3>() = q_person.tail<3>();
    const Eigen::Vector3d hip_lock =
        -g.hip_kp * coords.segment<3>(3) - g.hip_kd * v_person.segment<3>(3);
    hip_lock_ = g.use_hip ? hip_lock : Eigen::Vector3d::Zero();
    Vec9 r1;
    r1[0] = r1[1] = 0.0;
    r1[2] = g.leg_kp * (g.leg_length_m - coords[2]) - g.leg_kd * v_person[2];
    r1.segment<3>(3) = hip_lock;
    r1.tail<3>() = g.mass_kp * (g.setpoint_masses_m - coords.tail<3>()) -
                   g.mass_kd * v_person.tail<3>();

    // The reference strategy: T1 tau* = r1 (COP rows 0-1 on the wrench: -tau_y - x f_z,
    // tau_x - y f_z).
    task_(0, kNv + 4) = -1.0;
    task_(0, kNv + 2) = -cop_desired_x;
    task_(1, kNv + 3) = 1.0;
    task_(1, kNv + 2) = -cop_desired_y;
    Mat9 t1 = task_ * selection_;
    r1 -= task_ * offset_;
    for (std::size_t k = 0; k < fixed_rows_.size(); ++k) {
      t1.row(fixed_rows_[k]) = fixed_matrix_.row(static_cast<Eigen::Index>(k));
      r1[fixed_rows_[k]] = 0.0;
    }
    Eigen::PartialPivLU<Mat9> lu(t1);
    const Vec9 pivots = lu.matrixLU().diagonal();
    for (int j = 0; j < kNv; ++j) {
      if (pivots[j] == 0.0) return kReferenceSingular;  // dgesv's info > 0
    }
    tau_reference_ = lu.solve(r1);

    // Joint ranges as acceleration bounds.
    const Vec9 drift = coords + v_person * g.horizon_s;
    const double scale = 2.0 / (g.horizon_s * g.horizon_s);
    h_z_ = h_z_base_;
    h_z_.segment<kNv>(9) = scale * (q_max_ - drift);
    h_z_.segment<kNv>(18) = -scale * (q_min_ - drift);

    // The condensed problem: P = (S sqrt(D))^T (S sqrt(D)) + w_reg I, q = -P tau*,
    // G = G_z S, h = h_z - G_z s0.
    const Mat15x9 scaled = sqrt_cost_.asDiagonal() * selection_;
    hessian_.noalias() = scaled.transpose() * scaled;
    hessian_.diagonal().array() += regularisation_;
    gradient_ = -(hessian_ * tau_reference_);
    g_.noalias() = g_z_ * selection_;
    h_ = h_z_ - g_z_ * offset_;

    // OSQP's arrays: P's upper triangle column by column, A = [G; I] column-major, and
    // l, u clamped to +-OSQP_INFTY (osqp_workspace.OsqpWorkspace).
    double total = 0.0;
    for (int j = 0, k = 0; j < kNv; ++j) {
      for (int i = 0; i <= j; ++i, ++k) {
        p_upper_[k] = hessian_(i, j);
        total += p_upper_[k];
      }
      for (int i = 0; i < kNIneq; ++i) a_full_values_[j * (kNIneq + kNv) + i] = g_(i, j);
    }
    for (int i = 0; i < kNIneq; ++i) u_full_[i] = clamp(h_[i]);
    total += gradient_.sum() + g_.sum() + u_full_.sum() + selection_.sum() + offset_.sum() +
             tau_reference_.sum();
    return std::isfinite(total) ? kOk : kNotFinite;
  }

  // For torques tau: (largest violation of the full problem, COP margin / f_z, f_z, hip
  // departure, COP x, COP y), as QpBalanceController's _solve and step read a solution.
  std::array<double, 6> evaluate(const Eigen::Ref<const Vec>& tau) const {
    if (tau.size() != kNv) {
      throw std::invalid_argument("_rmp_pin_kernel.QpBuilder.evaluate: tau (9)");
    }
    double violation = (g_ * tau - h_).maxCoeff();
    violation = std::max(violation, (lower_ - tau).maxCoeff());
    violation = std::max(violation, (tau - upper_).maxCoeff());
    const Vec15 z = selection_ * tau + offset_;
    const Eigen::Vector4d margin = h_z_.head<4>() - g_z_.topRows<4>() * z;
    const double f_z = std::max(z[kNv + 2], 1e-9);
    const double departure = (z.segment<3>(3) - hip_lock_).norm();
    return {violation, margin.minCoeff() / f_z, f_z, departure, -z[kNv + 4] / f_z,
            z[kNv + 3] / f_z};
  }

  // Read-only views for Python (controllers/qp/compiled_build.py).
  const Vec& p_upper() const { return p_upper_; }
  const Vec& gradient() const { return gradient_; }
  // OSQP's arrays of the full problem (the controller builds the rare relaxed one in Python).
  const Vec& a_values() const { return a_full_values_; }
  const Vec& osqp_lower() const { return l_full_; }
  const Vec& osqp_upper() const { return u_full_; }
  const Mat9& hessian() const { return hessian_; }
  const Mat27x9& inequality_matrix() const { return g_; }
  const Vec27& inequality_bound() const { return h_; }
  const Mat15x9& selection() const { return selection_; }
  const Vec15& offset() const { return offset_; }
  const Vec27& inequality_bound_z() const { return h_z_; }
  const Vec9& tau_reference() const { return tau_reference_; }
  const Eigen::Vector3d& hip_acceleration_lock() const { return hip_lock_; }
  const Vec& lower() const { return lower_; }
  const Vec& upper() const { return upper_; }

 private:
  double clamp(double x) const { return std::min(std::max(x, -infinity_), infinity_); }

  pinocchio::Model model_;
  pinocchio::Data data_;
  Gains gains_;
  double regularisation_, infinity_;
  std::vector<int> fixed_rows_;
  RowMatrix fixed_matrix_;
  Mat27x15 g_z_;
  Vec27 h_z_base_, h_z_, h_;
  Vec15 sqrt_cost_, offset_;
  Vec lower_, upper_, q_min_, q_max_, q_full_, v_full_, a_full_;
  Eigen::Matrix<double, kNv, kNz> task_;
  Mat15x9 selection_;
  Vec9 tau_reference_;
  Eigen::Vector3d hip_lock_ = Eigen::Vector3d::Zero();
  Mat9 hessian_;
  Mat27x9 g_;
  Vec p_upper_, gradient_, a_full_values_, l_full_, u_full_;
};

}  // namespace qp_build
