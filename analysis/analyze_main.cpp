// forcelink-analyze: the measures of seed 000's study for one recorded trial, and seed 001's two-port.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#include <CLI/CLI.hpp>

#include "analysis/coupling_metrics.hpp"
#include "analysis/metrics.hpp"
#include "analysis/reach_metrics.hpp"
#include "analysis/recording.hpp"
#include "analysis/report.hpp"
#include "analysis/slave_tip.hpp"
#include "analysis/twoport.hpp"
#include "common/app/cli.hpp"
#include "common/app/parse_command_line.hpp"
#include "common/config/loader.hpp"
#include "common/error.hpp"
#include "slave/slave_config.hpp"

using namespace forcelink;

namespace {

/// How the trial ended, in words, for the table and the JSON.
std::string ending(const analysis::RecordingFacts& facts) {
  return facts.ended_by.empty() ? "unknown: no end line (the master was killed, or the file was cut)"
                                : facts.ended_by;
}

int analyze_recording(const std::string& run, const std::string& task_path, const std::string& series_path,
                      bool json) {
  const TaskConfig task = config::load_or_default<TaskConfig>(task_path);
  std::ifstream in(run, std::ios::binary);
  if (!in) throw DataError(run + ": cannot open recording");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> series(nullptr, &std::fclose);
  if (!series_path.empty()) {
    series.reset(std::fopen(series_path.c_str(), "w"));
    if (!series) throw DataError(series_path + ": cannot write the series");
    std::fprintf(series.get(), "t_s,d_m,d_line_m,x_m\n");
  }
  // Streamed: a row at a time through the measures and into the series, whatever the recording's length.
  analysis::MetricsAccumulator acc(task, [&](const analysis::MeasureSample& s) {
    if (series) std::fprintf(series.get(), "%.6f,%.9g,%.9g,%.9g\n", s.t_s, s.d_m, s.d_line_m, s.x_m);
  });
  const analysis::RecordingFacts facts =
      analysis::stream_recording(in, run, [&](const TrialRow& row) { acc.add(row); });
  if (series && std::fclose(series.release()) != 0)
    throw DataError(series_path + ": cannot write the series");
  const analysis::TrialMetrics m = acc.finish();
  if (json) {
    auto j = analysis::to_json(m);
    j["rows"] = facts.rows;
    j["truncated_last_row"] = facts.truncated_last_row;
    j["ended_by"] = facts.ended_by.empty() ? nlohmann::json(nullptr) : nlohmann::json(facts.ended_by);
    j["task_finished"] = facts.ended_by == kTaskFinished;
    j["error_peaks_s"] = m.error_peaks_s;
    j["task"] = {{"path_m", nlohmann::json::array()},
                 {"desired_depth_m", task.desired_depth_m},
                 {"error_threshold_m", task.error_threshold_m}};
    for (const auto& p : task.path_m) j["task"]["path_m"].push_back({p.x(), p.y()});
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s\n%s\n", analysis::table_header().c_str(), analysis::table_row("this run", m).c_str());
    std::printf(
        "  d to the infinite lines of eq. 10: mean %.2f mm, std %.2f mm; %zu rows after first contact at "
        "%.2f s\n",
        m.mean_d_line_mm, m.std_d_line_mm, m.samples, m.first_contact_s);
    if (m.touched_skin)
      std::printf(
          "  in the skin on %.1f %% of those rows; x there %.2f mm, above it %.2f mm; %.1f %% of x accrued "
          "in "
          "the skin\n",
          100 * m.in_skin_share, m.mean_x_in_skin_mm, m.mean_x_above_mm, 100 * m.x_in_skin_share);
    std::printf("  trial ended: %s%s\n", ending(facts).c_str(),
                facts.ended_by == kTaskFinished ? "" : " (the time is not a completion time)");
    if (!m.touched_skin) std::printf("  the scalpel never touched the skin: nothing to measure\n");
  }
  if (facts.truncated_last_row)
    std::fprintf(stderr,
                 "forcelink-analyze: note: the last row of %s is cut short (a crashed recording?); ignored\n",
                 run.c_str());
  return 0;
}

double degrees(analysis::Complex z) {
  return std::arg(z) * 180.0 / M_PI;
}

int analyze_twoport(const std::string& config_path, bool json) {
  const auto c = config::load_or_default<analysis::TwoPortConfig>(config_path);
  const auto sweep = analysis::hybrid_sweep(c);
  if (json) {
    nlohmann::json points = nlohmann::json::array();
    auto polar = [](analysis::Complex z) {
      return nlohmann::json{{"mag", std::abs(z)}, {"phase_deg", degrees(z)}};
    };
    for (const auto& p : sweep)
      points.push_back({{"frequency_hz", p.frequency_hz},
                        {"h11", polar(p.h11)},
                        {"h12", polar(p.h12)},
                        {"h21", polar(p.h21)},
                        {"h22", polar(p.h22)},
                        {"printed",
                         {{"h11", polar(p.printed_h11)},
                          {"h12", polar(p.printed_h12)},
                          {"h21", polar(p.printed_h21)},
                          {"h22", polar(p.printed_h22)}}},
                        {"transmitted_impedance", polar(p.transmitted)},
                        {"environment_impedance", polar(p.environment)},
                        {"llewellyn_eta", p.llewellyn_eta}});
    std::printf("%s\n", nlohmann::json{{"twoport", points},
                                       {"ideal", {{"h11", 0}, {"h12", 1}, {"h21", -1}, {"h22", 0}}}}
                            .dump(2)
                            .c_str());
    return 0;
  }
  std::printf(
      "Hybrid parameters of the 1-DOF teleoperator [F_h; -V_e] = H [V_h; F_e] (ideal: h11 = 0, h12 = 1,\n"
      "h21 = -1, h22 = 0). Magnitudes in SI (h11: N*m*s/rad, h22: rad/(N*m*s)), phases in degrees.\n\n");
  std::printf("%10s %11s %7s %9s %7s %9s %7s %11s %7s %9s %8s\n", "f (Hz)", "|h11|", "deg", "|h12|", "deg",
              "|h21|", "deg", "|h22|", "deg", "|Zt/Ze|", "eta");
  for (const auto& p : sweep)
    std::printf("%10.3g %11.4g %7.1f %9.4f %7.1f %9.4f %7.1f %11.4g %7.1f %9.3g %8.3g\n", p.frequency_hz,
                std::abs(p.h11), degrees(p.h11), std::abs(p.h12), degrees(p.h12), std::abs(p.h21),
                degrees(p.h21), std::abs(p.h22), degrees(p.h22),
                std::abs(p.transmitted) / std::abs(p.environment), p.llewellyn_eta);
  // Force transparency: the band where |h12| stays within 3 dB of 1.
  double band = 0;
  for (const auto& p : sweep) {
    if (std::fabs(20 * std::log10(std::abs(p.h12))) > 3.0) break;
    band = p.frequency_hz;
  }
  std::printf("\nforce transparency |h12| within 3 dB of 1 up to %.3g Hz\n", band);
  const auto& one = analysis::hybrid_at(c, 2 * M_PI * 1.0);
  std::printf(
      "seed 001's printed eqs. 4-7 at 1 Hz: |h11| = %.4g, |h12| = %.4g, |h21| = %.4g, |h22| = %.4g\n"
      "(the derived model gives %.4g, %.4g, %.4g, %.4g: see docs/MODELS.md, \"Two-port\")\n",
      std::abs(one.printed_h11), std::abs(one.printed_h12), std::abs(one.printed_h21),
      std::abs(one.printed_h22), std::abs(one.h11), std::abs(one.h12), std::abs(one.h21), std::abs(one.h22));
  return 0;
}

std::string fixed3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

/// The --json answer of the coupled-arm measures: the measures and how the trial ended.
void print_json(nlohmann::json j, const analysis::RecordingFacts& facts) {
  j["ended_by"] = facts.ended_by.empty() ? nlohmann::json(nullptr) : nlohmann::json(facts.ended_by);
  std::printf("%s\n", j.dump(2).c_str());
}

/// The table's lines that coupling and reach share: the contacts, and how the trial ended.
void print_contact_and_ending(const analysis::CouplingMetrics& m, const analysis::RecordingFacts& facts) {
  std::printf("  in contact %.1f %% of the rows%s; |F_e| peak %.3g, mean in contact %.3g\n",
              100 * m.contact_share,
              m.first_contact_s < 0 ? "" : (", first at " + fixed3(m.first_contact_s) + " s").c_str(),
              m.peak_env_effort, m.mean_env_effort_in_contact);
  std::printf("  trial ended: %s\n", ending(facts).c_str());
}

/// forcelink-analyze coupling: tracking, contact and effort of a coupled-arm recording.
int analyze_coupling(const std::string& run, bool json) {
  std::ifstream in(run, std::ios::binary);
  if (!in) throw DataError(run + ": cannot open recording");
  analysis::CouplingAccumulator acc;
  const analysis::RecordingFacts facts =
      analysis::stream_recording(in, run, [&](const TrialRow& row) { acc.add(row); });
  const analysis::CouplingMetrics m = acc.finish();
  if (json) {
    print_json(analysis::to_json(m), facts);
    return 0;
  }
  std::printf("coupled arms, %llu rows over %.2f s (x, y, z: the joints; rad, or m for a prismatic one)\n",
              static_cast<unsigned long long>(m.rows), m.duration_s);
  std::printf(
      "  tracking |q_m - q_s| while engaged (%.1f %% of the rows)  rms (%.3g, %.3g, %.3g)  max (%.3g, "
      "%.3g, %.3g)\n",
      100 * m.engaged_share, m.tracking_rms.x(), m.tracking_rms.y(), m.tracking_rms.z(), m.tracking_max.x(),
      m.tracking_max.y(), m.tracking_max.z());
  print_contact_and_ending(m, facts);
  return 0;
}

/// forcelink-analyze reach: time to each target, path, tracking and contact of a reach-task recording.
int analyze_reach(const std::string& run, const std::string& task_path, const std::string& slave_config,
                  bool json) {
  const auto task = config::load_file<TaskConfig>(task_path);
  if (task.targets.empty()) throw ConfigError(task_path + ": a reach task lists targets; this one has none");
  std::ifstream in(run, std::ios::binary);
  if (!in) throw DataError(run + ": cannot open recording");
  analysis::ReachAccumulator acc(task, analysis::slave_tip(slave_config));
  const analysis::RecordingFacts facts =
      analysis::stream_recording(in, run, [&](const TrialRow& row) { acc.add(row); });
  const analysis::ReachMetrics m = acc.finish();
  if (json) {
    print_json(analysis::to_json(m), facts);
    return 0;
  }
  std::printf("reach task, %zu of %zu targets reached%s; the tip went %.3f m\n", m.reached, m.targets.size(),
              m.task_time_s < 0 ? "" : (", all by " + fixed3(m.task_time_s) + " s").c_str(), m.path_length_m);
  double previous = 0.0;
  for (std::size_t i = 0; i < m.targets.size(); ++i) {
    const auto& t = m.targets[i];
    if (t.reached_s < 0) {
      std::printf("  %zu (%.3f, %.3f, %.3f) m: not reached\n", i + 1, t.at_m.x(), t.at_m.y(), t.at_m.z());
      continue;
    }
    std::printf("  %zu (%.3f, %.3f, %.3f) m: at %.2f s (%+.2f s after the one before)\n", i + 1, t.at_m.x(),
                t.at_m.y(), t.at_m.z(), t.reached_s, t.reached_s - previous);
    previous = t.reached_s;
  }
  std::printf(
      "  tracking |x_d - x| at the tip while engaged (%.1f %% of the rows)  rms (%.3g, %.3g, %.3g) m  "
      "max (%.3g, %.3g, %.3g) m\n",
      100 * m.tip.engaged_share, m.tip.tracking_rms.x(), m.tip.tracking_rms.y(), m.tip.tracking_rms.z(),
      m.tip.tracking_max.x(), m.tip.tracking_max.y(), m.tip.tracking_max.z());
  print_contact_and_ending(m.tip, facts);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "forcelink-analyze: path distance d, depth error x, task time and error count of a recorded\n"
      "trial (seed 000, Tables 1-3), from the first contact of scalpel and skin on; or, with the twoport\n"
      "subcommand, the hybrid two-port parameters of seed 001's 1-DOF teleoperator over frequency; with\n"
      "coupling, the tracking and contact of a coupled-arm trial (seed 001's 1-DOF arms or 3-DOF "
      "manipulator);\nwith reach, the times to the targets of seed 001's reach task."};
  std::string run, task_path, twoport_config, series_path;
  bool json = false;
  app.add_option("recording", run, "a CSV written by forcelink-master --record");
  app.add_option("-t,--task", task_path, "the task (YAML, configs/tasks/); default: the built-in rectangle");
  app.add_flag("--json", json, "print JSON instead of a table");
  app.add_option("--series", series_path, "also write d, d_line and x per sample to this CSV (for plots)");
  auto* twoport =
      app.add_subcommand("twoport", "hybrid parameters h11..h22 of the 1-DOF teleoperator over frequency");
  twoport->add_option("-c,--config", twoport_config, "the two-port (YAML, e.g. configs/arm1dof.yaml)");
  twoport->add_flag("--json", json, "print JSON instead of a table");
  std::string coupled_run;
  auto* coupling = app.add_subcommand(
      "coupling",
      "tracking error per joint, contact and effort of a coupled-arm recording (seed 001's arms)");
  coupling->add_option("recording", coupled_run, "a CSV written by forcelink-master --record")->required();
  coupling->add_flag("--json", json, "print JSON instead of a table");
  std::string reach_run, reach_task, reach_slave;
  auto* reach = app.add_subcommand(
      "reach", "time to each target, path, tip tracking and contact of seed 001's reach task (3-DOF arm)");
  reach->add_option("recording", reach_run, "a CSV written by forcelink-master --record")->required();
  reach->add_option("-t,--task", reach_task, "the reach task (YAML, e.g. configs/tasks/reach-obstacles.yaml)")
      ->required();
  reach->add_option("--slave-config", reach_slave,
                    "the slave's config, for a recording in the joint frame (its geometry gives the tip)");
  reach->add_flag("--json", json, "print JSON instead of a table");
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;

  return run_main("forcelink-analyze", [&] {
    if (*twoport) return analyze_twoport(twoport_config, json);
    if (*coupling) return analyze_coupling(coupled_run, json);
    if (*reach) return analyze_reach(reach_run, reach_task, reach_slave, json);
    if (run.empty()) throw ConfigError("name a recording to analyse (or the twoport subcommand); see --help");
    return analyze_recording(run, task_path, series_path, json);
  });
}
