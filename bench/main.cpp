// forcelink-bench: every figure beside its baseline, measured in the same run, with the ratio to it.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "bench_util.hpp"
#include "common/app/cli.hpp"
#include "common/app/parse_command_line.hpp"
#include "common/app/source_dir.hpp"
#include "floor.hpp"
#include "forcelink_cases.hpp"
#include "peers.hpp"

using namespace forcelink;
using namespace forcelink::bench;

namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

void say(bool quiet, const char* what) {
  if (!quiet) std::fprintf(stderr, "forcelink-bench: %s\n", what);
}

/// The ratios of forcelink to one peer, or the reason it was skipped.
void add_peer(json& peers, const char* name, const json& peer, const json& forcelink) {
  peers[name] = peer;
  if (peer.contains("skipped")) return;
  peers[std::string("forcelink_vs_") + name + "_p50_ratio"] = ratio(forcelink["p50_us"], peer["p50_us"]);
  peers[std::string("forcelink_vs_") + name + "_p99_ratio"] = ratio(forcelink["p99_us"], peer["p99_us"]);
}

json measure_round_trips(double seconds, bool quiet, json& out) {
  say(quiet, "round trip: bare socket floor, then forcelink");
  json rt_forcelink = forcelink_round_trip(seconds);
  json rt_floor = bare_ping_pong(rt_forcelink["request_bytes"], rt_forcelink["reply_bytes"], seconds);
  out["round_trip"] = {{"floor", rt_floor},
                       {"forcelink", rt_forcelink},
                       {"p50_ratio", ratio(rt_forcelink["p50_us"], rt_floor["p50_us"])},
                       {"p99_ratio", ratio(rt_forcelink["p99_us"], rt_floor["p99_us"])}};
  say(quiet, "round trip over TLS 1.3 against the clear");
  out["tls"] = tls_round_trip(seconds, app::kSourceDir);  // for scripts/certs
  say(quiet, "peers: ZeroMQ and OpenIGTLink");
  json peers = json::object();
  add_peer(peers, "zeromq",
           zeromq_ping_pong(rt_forcelink["request_bytes"], rt_forcelink["reply_bytes"], seconds),
           rt_forcelink);
  add_peer(peers, "openigtlink", openigtlink_ping_pong(seconds), rt_forcelink);
  out["peers"] = peers;
  return rt_forcelink;
}

/// Issue 19's figures side by side, each arm in alternating rounds (this host's load moves over seconds):
/// the lockstep round trip against the bare floor and OpenIGTLink, and the real-time round trip, locked and
/// free, against that lockstep round trip.
json measure_latency(double seconds, bool quiet) {
  say(quiet,
      "latency: lockstep against the floor and OpenIGTLink; real time locked and free against lockstep");
  constexpr int kRounds = 3;
  const double each = seconds / kRounds;
  json out;
  std::vector<json> lockstep, floor, igtl, locked, free_running;
  for (int round = 0; round < kRounds; ++round) {
    lockstep.push_back(forcelink_round_trip(each));
    floor.push_back(bare_ping_pong(lockstep.back()["request_bytes"], lockstep.back()["reply_bytes"], each));
    igtl.push_back(openigtlink_ping_pong(each));
    locked.push_back(realtime_round_trip(std::max(each, 0.5), true));
    free_running.push_back(realtime_round_trip(std::max(each, 0.5), false));
  }
  // The median round of each arm: one noisy round does not decide.
  const auto median_of = [](std::vector<json> v) {
    std::sort(v.begin(), v.end(), [](const json& a, const json& b) { return a["p50_us"] < b["p50_us"]; });
    return v[v.size() / 2];
  };
  out["lockstep"] = median_of(lockstep);
  out["floor"] = median_of(floor);
  out["realtime_locked"] = median_of(locked);
  out["realtime_free"] = median_of(free_running);
  const json igtl_median = median_of(igtl);
  out["openigtlink"] = igtl_median;
  for (const char* q : {"p50", "p99"}) {
    const std::string k = std::string(q) + "_us";
    out[std::string("lockstep_vs_floor_") + q + "_ratio"] = ratio(out["lockstep"][k], out["floor"][k]);
    if (!igtl_median.contains("skipped"))
      out[std::string("lockstep_vs_openigtlink_") + q + "_ratio"] = ratio(out["lockstep"][k], igtl_median[k]);
    out[std::string("realtime_locked_vs_lockstep_") + q + "_ratio"] =
        ratio(out["realtime_locked"][k], out["lockstep"][k]);
    out[std::string("realtime_free_vs_lockstep_") + q + "_ratio"] =
        ratio(out["realtime_free"][k], out["lockstep"][k]);
  }
  out["rounds"] = kRounds;
  // What bounds the ratios on this host: the same floor and lockstep with every core kept awake. The drop in
  // the floor is the cost of waking idle cores; forcelink's own cost, lockstep − floor, is what stays.
  say(quiet, "latency: the floor and lockstep again, every core kept awake");
  json awake_floor, awake_lockstep;
  {
    const CoresAwake awake;
    awake_lockstep = forcelink_round_trip(each);
    awake_floor = bare_ping_pong(awake_lockstep["request_bytes"], awake_lockstep["reply_bytes"], each);
  }
  const auto us = [](const json& j) { return j["p50_us"].get<double>(); };
  out["cores_awake"] = {
      {"floor", awake_floor},
      {"lockstep", awake_lockstep},
      {"floor_awake_vs_floor_p50_ratio", ratio(awake_floor["p50_us"], out["floor"]["p50_us"])},
      {"lockstep_vs_floor_p50_ratio", ratio(awake_lockstep["p50_us"], awake_floor["p50_us"])},
      {"wake_up_cost_p50_us", us(out["floor"]) - us(awake_floor)},
      {"lockstep_over_floor_p50_us", us(awake_lockstep) - us(awake_floor)}};
  out["lockstep_over_floor_p50_us"] = us(out["lockstep"]) - us(out["floor"]);
  return out;
}

json loop_block(const json& loops) {
  const json& bare = loops["bare"];
  json j = {{"bare", bare},
            {"master", loops["master"]},
            {"slave", loops["slave"]},
            {"master_p99_ratio", ratio(loops["master"]["p99_us"], bare["p99_us"])},
            {"slave_p99_ratio", ratio(loops["slave"]["p99_us"], bare["p99_us"])}};
  for (const char* key : {"realtime_rtt", "priority_applied"})
    if (loops.contains(key)) j[key] = loops[key];
  return j;
}

void measure_loops(double seconds, bool quiet, json& out) {
  say(quiet, "loop timing: the master and slave loops in a real-time trial, a bare loop beside them");
  out["loop_timing"] = loop_block(loop_timing(seconds, [&] { return bare_loop(1000.0, seconds); }));
  json fifo = loop_block(loop_timing(
      seconds, [&] { return bare_loop(1000.0, seconds, 80); }, 80));
  fifo.erase("realtime_rtt");
  out["loop_timing_fifo80"] = fifo;
}

void measure_replay_and_scale(double seconds, bool quiet, const json& rt_forcelink, json& out) {
  say(quiet, "replay throughput: scripted operator in lockstep, over TCP and in process");
  // The floor again, right before: throughput drifts with the machine's load, so compare neighbours.
  const json floor_now = bare_ping_pong(rt_forcelink["request_bytes"], rt_forcelink["reply_bytes"], seconds);
  json replay = replay_throughput(seconds);
  replay["floor_round_trips_per_s"] = floor_now["round_trips_per_s"];
  replay["tcp_ratio"] = ratio(replay["tcp_steps_per_s"], floor_now["round_trips_per_s"]);
  out["replay"] = replay;

  say(quiet, "scale: 1, 8, 64, 256 lockstep sessions; 0, 10, 100 observers");
  json sessions = json::array();
  for (int n : {1, 8, 64, 256}) sessions.push_back(scale_sessions(n, seconds));
  json observers = json::array();
  for (int n : {0, 10, 100}) observers.push_back(scale_observers(n, seconds));
  out["scale"] = {{"sessions", sessions},
                  {"observers", observers},
                  {"observers_10_p99_ratio", ratio(observers[1]["p99_us"], observers[0]["p99_us"])},
                  {"observers_100_p99_ratio", ratio(observers[2]["p99_us"], observers[0]["p99_us"])},
                  {"observers_10_one_way_p99_ratio", ratio(observers[1]["feedback_one_way"]["p99_us"],
                                                           observers[0]["feedback_one_way"]["p99_us"])}};
}

void measure_view(double seconds, bool quiet, json& out) {
  say(quiet, "forcelink-view: the slave loop's lateness with five views open and with none");
  // Host noise (another tenant, the hypervisor) comes and goes over seconds and would land in one arm or the
  // other: the arms alternate in short rounds and each pools its rounds.
  json& v = out["view"];
  constexpr int kRounds = 6;
  for (const int priority : {0, 80}) {
    ViewLoad arms[2];
    for (int round = 0; round < kRounds; ++round)
      for (int arm = 0; arm < 2; ++arm) {
        const ViewLoad r = view_load(arm ? 5 : 0, seconds / kRounds, priority);
        arms[arm].lateness.merge(r.lateness);
        arms[arm].messages_per_s += r.messages_per_s / kRounds;
        arms[arm].priority_applied =
            round == 0 ? r.priority_applied : arms[arm].priority_applied && r.priority_applied;
      }
    const std::string suffix = priority ? "_fifo" + std::to_string(priority) : "";
    for (int arm = 0; arm < 2; ++arm)
      v[(arm ? "five" : "none") + suffix] = {{"slave_loop", distribution_us(arms[arm].lateness)},
                                             {"priority_applied", arms[arm].priority_applied},
                                             {"view_messages_per_s", arms[arm].messages_per_s}};
    if (priority && !(arms[0].priority_applied && arms[1].priority_applied)) {
      v["loop_p99" + suffix] = "skipped: SCHED_FIFO refused (needs root or CAP_SYS_NICE)";
      continue;
    }
    v["loop_p99" + suffix + "_ratio"] =
        ratio(v["five" + suffix]["slave_loop"]["p99_us"], v["none" + suffix]["slave_loop"]["p99_us"]);
  }
}

void row(const char* name, const json& j) {
  if (j.contains("skipped")) {
    std::printf("%-44s skipped: %s\n", name, j["skipped"].get<std::string>().c_str());
    return;
  }
  std::printf("%-44s %10.1f %10.1f %10.1f %10.1f\n", name, j["p50_us"].get<double>(),
              j["p99_us"].get<double>(), j["p999_us"].get<double>(), j["max_us"].get<double>());
}

void print_latency(const json& out) {
  const auto& r = out["round_trip"];
  std::printf("machine: %d cores, %s\n\n", out["machine"]["nproc"].get<int>(),
              out["machine"]["cpu"].get<std::string>().c_str());
  std::printf("%-44s %10s %10s %10s %10s\n", "round trip (us)", "p50", "p99", "p99.9", "max");
  row("bare socket ping-pong (floor)", r["floor"]);
  row("forcelink lockstep (demand -> step -> feedback)", r["forcelink"]);
  row("ZeroMQ PAIR, same sizes", out["peers"]["zeromq"]);
  row("OpenIGTLink TRANSFORM, 106 bytes each way", out["peers"]["openigtlink"]);
  std::printf("forcelink / floor: p50 %.2fx, p99 %.2fx (targets 1.25x, 1.5x)\n", r["p50_ratio"].get<double>(),
              r["p99_ratio"].get<double>());
  if (const auto& t = out["tls"]; !t.contains("skipped")) {
    row("forcelink lockstep over TLS 1.3", t["tls"]);
    row("  the same in the clear, alternating", t["clear"]);
    std::printf("TLS / clear: p50 %.2fx (target 1.3x), p99 %.2fx; connect p50 %.2f ms against %.2f ms\n",
                t["p50_ratio"].get<double>(), t["p99_ratio"].get<double>(),
                t["connect_tls_p50_ms"].get<double>(), t["connect_clear_p50_ms"].get<double>());
  }
  const auto& lat = out["latency"];
  row("real time, phase-locked (demand -> its feedback)", lat["realtime_locked"]);
  row("real time, free running", lat["realtime_free"]);
  row("  lockstep, the same rounds", lat["lockstep"]);
  std::printf("real time locked / lockstep: p50 %.2fx (target 2x), p99 %.2fx (target 3x); free: p50 %.2fx\n",
              lat["realtime_locked_vs_lockstep_p50_ratio"].get<double>(),
              lat["realtime_locked_vs_lockstep_p99_ratio"].get<double>(),
              lat["realtime_free_vs_lockstep_p50_ratio"].get<double>());
  const auto& awake = lat["cores_awake"];
  row("bare socket ping-pong, every core kept awake", awake["floor"]);
  row("forcelink lockstep, every core kept awake", awake["lockstep"]);
  std::printf(
      "waking idle cores costs the floor %.1f us at p50; lockstep - floor: %.1f us asleep, %.1f us awake\n",
      awake["wake_up_cost_p50_us"].get<double>(), lat["lockstep_over_floor_p50_us"].get<double>(),
      awake["lockstep_over_floor_p50_us"].get<double>());
  std::printf("\n");
  const auto& l = out["loop_timing"];
  std::printf("%-44s %10s %10s %10s %10s\n", "1 kHz loop lateness (us)", "p50", "p99", "p99.9", "max");
  row("bare clock_nanosleep loop", l["bare"]);
  row("forcelink-master loop", l["master"]);
  row("forcelink-slave loop", l["slave"]);
  std::printf("p99 / bare: master %.2fx, slave %.2fx (target 1.2x)\n", l["master_p99_ratio"].get<double>(),
              l["slave_p99_ratio"].get<double>());
  const auto& ff = out["loop_timing_fifo80"];
  row("with SCHED_FIFO 80: bare loop", ff["bare"]);
  row("with SCHED_FIFO 80: forcelink-master loop", ff["master"]);
  row("with SCHED_FIFO 80: forcelink-slave loop", ff["slave"]);
  std::printf("p99 / bare at SCHED_FIFO 80%s: master %.2fx, slave %.2fx\n\n",
              ff["priority_applied"].get<bool>() ? "" : " (REFUSED by the system)",
              ff["master_p99_ratio"].get<double>(), ff["slave_p99_ratio"].get<double>());
}

void print_throughput(const json& out) {
  const auto& replay = out["replay"];
  std::printf(
      "replay: %.0f steps/s over TCP (%.2fx the floor's %.0f round trips/s, target 0.8x); %.0f steps/s in "
      "process (target 2e6)\n\n",
      replay["tcp_steps_per_s"].get<double>(), replay["tcp_ratio"].get<double>(),
      replay["floor_round_trips_per_s"].get<double>(), replay["in_process_steps_per_s"].get<double>());
  std::printf("%-12s %14s %18s %16s\n", "sessions", "steps/s", "p99 median (us)", "p99 max (us)");
  for (const auto& s : out["scale"]["sessions"])
    std::printf("%-12d %14.0f %18.1f %16.1f\n", s["sessions"].get<int>(), s["steps_per_s"].get<double>(),
                s["session_p99_us_median"].get<double>(), s["session_p99_us_max"].get<double>());
  std::printf("\n%-12s %14s %14s %22s\n", "observers", "ctl RTT p50", "ctl RTT p99", "feedback one-way p99");
  for (const auto& o : out["scale"]["observers"])
    std::printf("%-12d %14.1f %14.1f %22.1f\n", o["observers"].get<int>(), o["p50_us"].get<double>(),
                o["p99_us"].get<double>(), o["feedback_one_way"]["p99_us"].get<double>());
  const json& v = out["view"];
  std::printf(
      "slave loop lateness p99 with five views / none: %.1f / %.1f us = %.2fx at normal priority, %s at "
      "SCHED_FIFO 80 (target <= 1.1x); %.1f states/s to each view\n",
      v["five"]["slave_loop"]["p99_us"].get<double>(), v["none"]["slave_loop"]["p99_us"].get<double>(),
      v["loop_p99_ratio"].get<double>(),
      v.contains("loop_p99_fifo80_ratio")
          ? fmt::format("{:.2f}x", v["loop_p99_fifo80_ratio"].get<double>()).c_str()
          : "not measured",
      v["five"]["view_messages_per_s"].get<double>());
  std::printf("p99 with 10 observers / none: %.2fx (target <= 1.1x); with 100: %.2fx\n\n",
              out["scale"]["observers_10_p99_ratio"].get<double>(),
              out["scale"]["observers_100_p99_ratio"].get<double>());
  const auto& f = out["footprint"];
  std::printf(
      "footprint over %.0f s: peak RSS slave %.1f MB, master %.1f MB (target 20 MB); slave RSS %.1f -> %.1f "
      "MB, fds %d -> %d\n",
      f["seconds"].get<double>(), f["slave_peak_rss_mb"].get<double>(), f["master_peak_rss_mb"].get<double>(),
      f["slave_rss_mb_start"].get<double>(), f["slave_rss_mb_end"].get<double>(),
      f["slave_fds_start"].get<int>(), f["slave_fds_end"].get<int>());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "forcelink-bench: forcelink's round trip, loop timing, replay throughput, scale and footprint,\n"
      "each beside its baseline measured in the same run (a bare socket ping-pong, a bare clock_nanosleep\n"
      "loop, ZeroMQ, OpenIGTLink), with the ratio to it. Figures and their reading: docs/PERFORMANCE.md."};
  double seconds = 3.0, footprint_seconds = 60.0;
  bool json_out = false, quick = false, soak = false;
  const auto self = std::filesystem::read_symlink("/proc/self/exe");
  std::string build_dir = self.parent_path().parent_path().string();
  std::string source_dir = app::kSourceDir;
  app.add_flag("--json", json_out, "print one JSON object (keys ending in _ratio compare with the baseline)");
  app.add_option("--seconds", seconds, "measuring time of each case [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--footprint-seconds", footprint_seconds,
                 "length of the real-time session whose RSS is measured [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--soak", soak, "a 10-minute footprint run: RSS and file descriptors at start and end");
  app.add_flag("--quick", quick, "a fraction of a second per case (a smoke run, not a measurement)");
  std::string only;
  app.add_option("--only", only,
                 "measure one part alone and print its JSON: latency, loops, view, tls or replay (a run to "
                 "profile)")
      ->check(CLI::IsMember({"latency", "loops", "view", "tls", "replay"}));
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  if (quick) seconds = 0.3, footprint_seconds = 3.0;
  if (soak) footprint_seconds = 600.0;

  return run_main("forcelink-bench", [&] {
    setup_logging("bench", "warn");  // on stderr: stdout carries the JSON
    json out;
    out["machine"] = {{"nproc", std::thread::hardware_concurrency()}, {"cpu", cpu_model()}};
    out["seconds_per_case"] = seconds;
    if (only == "tls") {
      out["tls"] = tls_round_trip(seconds, source_dir);
    } else if (only == "replay") {
      out["replay"] = replay_throughput(seconds);
    } else if (only == "latency") {
      out["latency"] = measure_latency(seconds, true);
    } else if (!only.empty()) {
      (only == "view" ? measure_view : measure_loops)(seconds, true, out);
    }
    if (!only.empty()) {
      std::printf("%s\n", out.dump(2).c_str());
      return 0;
    }
    const json rt_forcelink = measure_round_trips(seconds, json_out, out);
    out["latency"] = measure_latency(seconds, json_out);
    measure_loops(seconds, json_out, out);
    measure_replay_and_scale(seconds, json_out, rt_forcelink, out);
    measure_view(seconds, json_out, out);
    say(json_out,
        soak ? "soak: a 10-minute real-time session" : "footprint: a real-time session of both daemons");
    out["footprint"] = footprint(build_dir, source_dir + "/configs/master-soak.yaml", footprint_seconds);
    if (json_out) {
      std::printf("%s\n", out.dump(2).c_str());
      return 0;
    }
    print_latency(out);
    print_throughput(out);
    return 0;
  });
}
