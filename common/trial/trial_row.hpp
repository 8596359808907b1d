#pragma once
// One row of a trial recording: one master tick. The CSV columns (name and unit in each header) are defined
// here once, for the master that writes them and the analysis that reads them.
#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace forcelink {

struct TrialRow {
  double t_s = 0;
  std::array<double, 3> master_position_m{}, master_velocity_mps{};
  std::array<double, 3> demand_n{}, env_force_n{}, operator_force_n{};
  std::array<double, 3> slave_position_m{}, slave_velocity_mps{};
  std::uint8_t contact = 0;
  double depth_m = 0;
  double rtt_us = 0;
  std::uint8_t engagement = 0;  ///< 0 disabled, 1 aligning, 2 enabled
  std::uint8_t saturated = 0;
  std::uint8_t link_ok = 0;
  double age_us = 0;         ///< age of the feedback acted on: now − the echoed demand's send time
  std::uint32_t missed = 0;  ///< control deadlines skipped right before this tick (the loop fell behind)
  std::int32_t contact_obstacle = -1;  ///< which obstacle the slave touches (protocol 1.3); −1: no detail
  std::array<double, 3> contact_point_m{};  ///< where, in the environment's frame [m]
  /// The link's energy as the master knows it this tick (docs/MODELS.md, "Passivity under delay"): what it
  /// was given and what it let out, both ways, the slave's side as its latest feedback told [J]; 0 and 0
  /// when not observed (the coupling closed at the master). energy_out_j − energy_in_j is what it created.
  double energy_in_j = 0, energy_out_j = 0;
  double passivity_alpha = 0;  ///< the master's passivity damping this tick [N*s/m; N*m*s/rad]
  /// The real-time loop's phase lock (docs/LATENCY.md): 0 free running (lockstep too), 1 acquiring, 2 locked;
  /// and the latest demand's arrival against its aim [µs] (+: that much earlier than aimed; 0: none).
  std::uint8_t phase_lock = 0;
  double phase_error_us = 0;
  /// The age of the device's measurement this tick acted on (docs/DEVICES.md, "Rate": the Falcon's status in
  /// real time) [µs]; −1: the device does not measure it (a simulated device, a lockstep trial).
  double device_age_us = -1;
  /// How long ago the slave sent the F_e this tick acted on as a sample: 0 without its deadband, and on a
  /// tick that got a new sample; the age of the held value otherwise (docs/DATA_REDUCTION.md) [µs].
  double feedback_hold_us = 0;
  friend bool operator==(const TrialRow&, const TrialRow&) = default;
};

/// The row without what the clock measured (round trip, age, the phase lock's state and error): the part
/// a model's replay must reproduce exactly.
inline TrialRow without_timing(TrialRow r) {
  r.rtt_us = r.age_us = r.phase_error_us = r.device_age_us = 0;
  r.phase_lock = 0;
  return r;
}

/// Rows equal in every recorded quantity but the measured timing: what two replays must share.
inline bool same_physics(const TrialRow& a, const TrialRow& b) {
  return without_timing(a) == without_timing(b);
}

inline constexpr std::string_view kTrialCsvHeader =
    "t_s,pm_x_m,pm_y_m,pm_z_m,vm_x_mps,vm_y_mps,vm_z_mps,fs_x_n,fs_y_n,fs_z_n,fe_x_n,fe_y_n,fe_z_n,"
    "fm_x_n,fm_y_n,fm_z_n,ps_x_m,ps_y_m,ps_z_m,vs_x_mps,vs_y_mps,vs_z_mps,contact,depth_m,rtt_us,engagement,"
    "saturated,link_ok,age_us,missed,contact_obstacle,pc_x_m,pc_y_m,pc_z_m,energy_in_j,energy_out_j,"
    "passivity_alpha,phase_lock,phase_error_us,device_age_us,fe_hold_us";
inline constexpr int kTrialCsvColumns = 41;
/// Recordings made before the perceptual deadband (protocol 1.7) have the first 40 columns; they are still
/// read, with no hold.
inline constexpr std::string_view kTrialCsvHeaderBefore17 =
    kTrialCsvHeader.substr(0, kTrialCsvHeader.find(",fe_hold_us"));
inline constexpr int kTrialCsvColumnsBefore17 = 40;
/// Recordings made before the device's measurement age have the first 39 columns; they are still read, with
/// no age (−1).
inline constexpr std::string_view kTrialCsvHeaderBefore16 =
    kTrialCsvHeader.substr(0, kTrialCsvHeader.find(",device_age_us"));
inline constexpr int kTrialCsvColumnsBefore16 = 39;
/// Recordings made before the phase lock (protocol 1.4) have the first 37 columns; they are still read, free
/// running.
inline constexpr std::string_view kTrialCsvHeaderBefore15 =
    kTrialCsvHeader.substr(0, kTrialCsvHeader.find(",phase_lock"));
inline constexpr int kTrialCsvColumnsBefore15 = 37;
/// Recordings made before the link's energy (forcelink with protocol 1.3) have the first 34 columns; they
/// are still read, with energies of 0.
inline constexpr std::string_view kTrialCsvHeaderBefore14 =
    kTrialCsvHeader.substr(0, kTrialCsvHeader.find(",energy_in_j"));
inline constexpr int kTrialCsvColumnsBefore14 = 34;
/// Recordings made before the contact detail (forcelink with protocol 1.2) have the first 30 columns only;
/// they are still read, with no contact detail.
inline constexpr std::string_view kTrialCsvHeaderBefore13 =
    kTrialCsvHeader.substr(0, kTrialCsvHeader.find(",contact_obstacle"));
inline constexpr int kTrialCsvColumnsBefore13 = 30;
/// The recording's last line, "# ended_by: REASON", written when the master finishes the trial (a comment
/// to CSV readers; absent when the master was killed).
inline constexpr std::string_view kEndedByPrefix = "# ended_by: ";
/// The one ending that is a completion (a time limit, a signal or lost control is not): what a scenario
/// says when its task is done, and what the summary and forcelink-analyze test for.
inline constexpr const char* kTaskFinished = "task finished";
/// Zero-based positions of the columns that hold flags or counts (the parser checks their values).
inline constexpr int kColumnContact = 22, kColumnEngagement = 25, kColumnSaturated = 26, kColumnLinkOk = 27,
                     kColumnMissed = 29, kColumnContactObstacle = 30, kColumnPhaseLock = 37;

/// Writes one row (no allocation; %.9g keeps every value to float precision and more).
int write_trial_row(std::FILE* out, const TrialRow& r);

/// Where a trial's rows go: the CSV recorder, or memory in studies and tests. push() is called from the
/// control loop, so an implementation must not block it in real time.
class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void push(const TrialRow& row) noexcept = 0;
  [[nodiscard]] virtual std::uint64_t dropped() const { return 0; }
};

enum class RowParse { kOk, kTruncated, kBad };
/// Parses one CSV line. kTruncated: fewer fields than a row has (a crash cut the last line); kBad: anything
/// else.
RowParse parse_trial_row(std::string_view line, TrialRow& out, int columns = kTrialCsvColumns);

}  // namespace forcelink
