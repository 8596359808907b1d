#include "common/trial/trial_row.hpp"

#include <charconv>
#include <cmath>

namespace forcelink {

int write_trial_row(std::FILE* out, const TrialRow& r) {
  const auto& a = r;
  return std::fprintf(
      out,
      "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%"
      ".9g,%.9g,%.9g,%.9g,%.9g,"
      "%d,%.9g,%.3f,%d,%d,%d,%.3f,%u,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.3f,%.3f,%.3f\n",
      a.t_s, a.master_position_m[0], a.master_position_m[1], a.master_position_m[2], a.master_velocity_mps[0],
      a.master_velocity_mps[1], a.master_velocity_mps[2], a.demand_n[0], a.demand_n[1], a.demand_n[2],
      a.env_force_n[0], a.env_force_n[1], a.env_force_n[2], a.operator_force_n[0], a.operator_force_n[1],
      a.operator_force_n[2], a.slave_position_m[0], a.slave_position_m[1], a.slave_position_m[2],
      a.slave_velocity_mps[0], a.slave_velocity_mps[1], a.slave_velocity_mps[2], a.contact, a.depth_m,
      a.rtt_us, a.engagement, a.saturated, a.link_ok, a.age_us, static_cast<unsigned>(a.missed),
      static_cast<int>(a.contact_obstacle), a.contact_point_m[0], a.contact_point_m[1], a.contact_point_m[2],
      a.energy_in_j, a.energy_out_j, a.passivity_alpha, a.phase_lock, a.phase_error_us, a.device_age_us,
      a.feedback_hold_us);
}

RowParse parse_trial_row(std::string_view line, TrialRow& out, int columns) {
  if (columns != kTrialCsvColumns && columns != kTrialCsvColumnsBefore17 && columns != kTrialCsvColumnsBefore16 &&
      columns != kTrialCsvColumnsBefore15 && columns != kTrialCsvColumnsBefore14 &&
      columns != kTrialCsvColumnsBefore13)
    return RowParse::kBad;
  double v[kTrialCsvColumns] = {};
  int n = 0;
  const char* p = line.data();
  const char* end = line.data() + line.size();
  while (n < columns) {
    const auto [next, ec] = std::from_chars(p, end, v[n]);
    if (ec != std::errc() || !std::isfinite(v[n])) return (p == end) ? RowParse::kTruncated : RowParse::kBad;
    ++n;
    p = next;
    if (n == columns) break;
    if (p == end) return RowParse::kTruncated;
    if (*p != ',') return RowParse::kBad;
    ++p;
  }
  if (p != end && !(p + 1 == end && *p == '\r')) return RowParse::kBad;
  // The flag columns are 0 or 1 and the engagement 0, 1 or 2: anything else is not a forcelink row.
  auto flag = [&](int column) { return v[column] == 0.0 || v[column] == 1.0; };
  const double engagement = v[kColumnEngagement];
  const double missed = v[kColumnMissed];
  if (!flag(kColumnContact) || !flag(kColumnSaturated) || !flag(kColumnLinkOk) ||
      !(engagement == 0.0 || engagement == 1.0 || engagement == 2.0) ||
      !(missed >= 0 && missed <= 4e9 && missed == std::floor(missed)))
    return RowParse::kBad;
  const double obstacle = columns > kColumnContactObstacle ? v[kColumnContactObstacle] : -1.0;
  if (!(obstacle >= -1 && obstacle < 65535 && obstacle == std::floor(obstacle))) return RowParse::kBad;
  const double lock = columns > kColumnPhaseLock ? v[kColumnPhaseLock] : 0.0;
  if (!(lock == 0.0 || lock == 1.0 || lock == 2.0)) return RowParse::kBad;
  int i = 0;
  auto vec = [&](std::array<double, 3>& a) {
    for (double& x : a) x = v[i++];
  };
  out.t_s = v[i++];
  vec(out.master_position_m);
  vec(out.master_velocity_mps);
  vec(out.demand_n);
  vec(out.env_force_n);
  vec(out.operator_force_n);
  vec(out.slave_position_m);
  vec(out.slave_velocity_mps);
  out.contact = static_cast<std::uint8_t>(v[i++] != 0);
  out.depth_m = v[i++];
  out.rtt_us = v[i++];
  out.engagement = static_cast<std::uint8_t>(v[i++]);
  out.saturated = static_cast<std::uint8_t>(v[i++] != 0);
  out.link_ok = static_cast<std::uint8_t>(v[i++] != 0);
  out.age_us = v[i++];
  out.missed = static_cast<std::uint32_t>(v[i++]);
  out.contact_obstacle = static_cast<std::int32_t>(obstacle);
  out.contact_point_m = {};
  if (columns > kColumnContactObstacle) out.contact_point_m = {v[i + 1], v[i + 2], v[i + 3]};
  out.energy_in_j = out.energy_out_j = out.passivity_alpha = 0;
  if (columns > kTrialCsvColumnsBefore14) {
    out.energy_in_j = v[kTrialCsvColumnsBefore14];
    out.energy_out_j = v[kTrialCsvColumnsBefore14 + 1];
    out.passivity_alpha = v[kTrialCsvColumnsBefore14 + 2];
  }
  out.phase_lock = static_cast<std::uint8_t>(lock);
  out.phase_error_us = columns > kColumnPhaseLock ? v[kColumnPhaseLock + 1] : 0.0;
  out.device_age_us = columns > kTrialCsvColumnsBefore16 ? v[kTrialCsvColumnsBefore16] : -1.0;
  out.feedback_hold_us = columns > kTrialCsvColumnsBefore17 ? v[kTrialCsvColumnsBefore17] : 0.0;
  return RowParse::kOk;
}

}  // namespace forcelink
