#pragma once
// The measures of a coupled-arm trial — seed 001's 1-DOF arms or its 3-DOF manipulator, master and slave
// joined joint by joint (forcelink-analyze coupling): how closely the slave tracked the master on each axis,
// how long and how hard it was in contact with its environment, in how long. Streamed, a row at a time.
#include <cstdint>

#include <nlohmann/json.hpp>

#include "common/trial/trial_row.hpp"
#include "common/types.hpp"

namespace forcelink::analysis {

struct CouplingMetrics {
  std::uint64_t rows = 0;
  double duration_s = 0.0;
  double engaged_share = 0.0;        ///< rows with the coupling engaged / rows
  Vec3 tracking_rms = Vec3::Zero();  ///< √mean((q_m − q_s)²) per axis over the engaged rows [rad or m]
  Vec3 tracking_max = Vec3::Zero();  ///< max |q_m − q_s| per axis over the engaged rows
  double contact_share = 0.0;        ///< rows in contact / rows
  double first_contact_s = -1.0;     ///< [s] −1: never
  double peak_env_effort = 0.0;      ///< max |F_e| (joint space: N·m and N together, as the wire's vec3)
  double mean_env_effort_in_contact = 0.0;
};

class CouplingAccumulator {
 public:
  void add(const TrialRow& r) {
    ++rows_;
    if (r.engagement == 2) {  // tracking is the coupling's only while it is engaged (not homing, aligning)
      ++engaged_;
      const Vec3 e = to_vec(r.master_position_m) - to_vec(r.slave_position_m);
      sum_sq_ += e.cwiseProduct(e);
      max_ = max_.cwiseMax(e.cwiseAbs());
    }
    const double fe = to_vec(r.env_force_n).norm();
    peak_ = std::max(peak_, fe);
    if (r.contact) {
      ++contact_;
      contact_effort_ += fe;
      if (first_contact_ < 0) first_contact_ = r.t_s;
    }
    if (rows_ == 1) t0_ = r.t_s;
    t1_ = r.t_s;
  }
  [[nodiscard]] CouplingMetrics finish() const {
    CouplingMetrics m;
    m.rows = rows_;
    if (!rows_) return m;
    const double n = static_cast<double>(rows_);
    m.duration_s = t1_ - t0_;
    m.engaged_share = static_cast<double>(engaged_) / n;
    if (engaged_) m.tracking_rms = (sum_sq_ / static_cast<double>(engaged_)).cwiseSqrt();
    m.tracking_max = max_;
    m.contact_share = static_cast<double>(contact_) / n;
    m.first_contact_s = first_contact_;
    m.peak_env_effort = peak_;
    m.mean_env_effort_in_contact = contact_ ? contact_effort_ / static_cast<double>(contact_) : 0.0;
    return m;
  }

 private:
  std::uint64_t rows_ = 0, contact_ = 0, engaged_ = 0;
  Vec3 sum_sq_ = Vec3::Zero(), max_ = Vec3::Zero();
  double peak_ = 0, contact_effort_ = 0, first_contact_ = -1, t0_ = 0, t1_ = 0;
};

inline nlohmann::json to_json(const CouplingMetrics& m) {
  const auto v = [](const Vec3& x) { return nlohmann::json::array({x.x(), x.y(), x.z()}); };
  return {{"rows", m.rows},
          {"duration_s", m.duration_s},
          {"engaged_share", m.engaged_share},
          {"tracking_rms", v(m.tracking_rms)},
          {"tracking_max", v(m.tracking_max)},
          {"contact_share", m.contact_share},
          {"first_contact_s",
           m.first_contact_s < 0 ? nlohmann::json(nullptr) : nlohmann::json(m.first_contact_s)},
          {"peak_env_effort", m.peak_env_effort},
          {"mean_env_effort_in_contact", m.mean_env_effort_in_contact}};
}

}  // namespace forcelink::analysis
