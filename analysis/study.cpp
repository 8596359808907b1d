#include "analysis/study.hpp"

#include <atomic>
#include <deque>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "common/app/child_process.hpp"
#include "common/config/loader.hpp"
#include "common/config/printer.hpp"
#include "common/error.hpp"
#include "common/model/environment_kind.hpp"
#include "common/trial/vector_sink.hpp"
#include "master/control/master_controller.hpp"
#include "master/link/tcp_lockstep_link.hpp"
#include "master/operators/operator_params.hpp"
#include "master/operators/scripted_operator.hpp"
#include "master/trial/trial.hpp"
#include "slave/in_process_link.hpp"
#include "slave/slave_config.hpp"

namespace forcelink::analysis {
namespace {

struct TrialJob {
  std::size_t condition = 0;
  std::size_t op = 0;
};

master::MasterConfig master_for(const StudyConfig& study, const StudyCondition& c, const std::string& op) {
  auto m = config::load_or_default<master::MasterConfig>(study.master_config);
  m.rate_hz = study.rate_hz;
  m.mapping.kind = c.mapping;
  m.passivity = c.passivity;
  m.delay = c.delay(study.rate_hz);
  m.deadband.k = c.deadband_k;
  if (c.deadband_floor_fs_n >= 0) m.deadband.floor = c.deadband_floor_fs_n;
  if (op.empty()) return m;  // no operators: the config's own device and its script
  m.device.kind.select("scripted_operator");
  m.device.kind.params<master::ScriptedOperatorSettings>().operator_file = op;
  return m;
}

slave::SlaveConfig slave_for(const StudyConfig& study, const StudyCondition& c) {
  auto s = config::load_or_default<slave::SlaveConfig>(study.slave_config);
  auto& model = s.environment.model;
  const bool scalpel = environment_kind_of(model.name()).offers(model.described()).skin_cut;
  if (!study.operators.empty() && !scalpel)
    throw ConfigError(study.slave_config +
                      ": scripted operators cut the skin: the study needs the "
                      "scalpel_skin environment (or no operators, for the master config's own device)");
  if (scalpel) model.set_numbers({{"free_damping_nspm", c.free_damping_nspm}});
  s.passivity = c.passivity;
  s.deadband.k = c.deadband_k;
  if (c.deadband_floor_fe_n >= 0) s.deadband.floor = c.deadband_floor_fe_n;
  s.sessions = slave::Sessions::kIndependent;  // over TCP every operator gets a model of their own
  return s;
}

/// The largest peak-to-peak change of |F_e| within any `window_s` [s] of the trial [N]: how hard the contact
/// force oscillates (a monotonic-queue sliding maximum and minimum, O(rows)).
double largest_force_swing(const std::vector<TrialRow>& rows, double window_s) {
  std::deque<std::size_t> hi, lo;
  double largest = 0;
  const auto norm = [&](std::size_t i) { return to_vec(rows[i].env_force_n).norm(); };
  for (std::size_t i = 0, first = 0; i < rows.size(); ++i) {
    while (rows[i].t_s - rows[first].t_s > window_s) ++first;
    while (!hi.empty() && norm(hi.back()) <= norm(i)) hi.pop_back();
    while (!lo.empty() && norm(lo.back()) >= norm(i)) lo.pop_back();
    hi.push_back(i);
    lo.push_back(i);
    while (hi.front() < first) hi.pop_front();
    while (lo.front() < first) lo.pop_front();
    largest = std::max(largest, norm(hi.front()) - norm(lo.front()));
  }
  return largest;
}

StudyTrial run_one(LockstepLink& link, const master::MasterConfig& config) {
  const double dt = static_cast<double>(link.welcome().control_period_ns) * 1e-9;
  const TaskConfig task = master::load_task(config);
  master::TrialParts parts = master::make_trial_parts(config, link.welcome(), dt);
  VectorSink sink;
  master::TrialOptions options;
  options.dt = dt;
  options.max_duration_s = task.max_duration_s;
  options.sink = &sink;
  options.delay = config.delay;
  options.deadband = config.deadband;
  const master::TrialSummary summary = master::run_lockstep(link, parts, options);
  StudyTrial t;
  // A simulated person is named by their operator file; any other device by its kind.
  const auto* person = config.device.kind.params_if<master::ScriptedOperatorSettings>();
  t.operator_name = person ? config::load_or_default<master::OperatorParams>(person->operator_file).name
                           : config.device.kind.name();
  t.metrics = compute_metrics(sink.rows, task);
  CouplingAccumulator coupling;
  for (const auto& row : sink.rows) coupling.add(row);
  t.coupling = coupling.finish();
  t.finished = summary.task_finished();
  t.ended_by = summary.ended_by;
  t.energy_created_j = summary.energy.created();
  t.force_swing_n = largest_force_swing(sink.rows, 0.25);
  t.peak_created_j = summary.peak_created_j;
  // Without a deadband every tick is a frame each way.
  const DeadbandCounts frames = summary.deadband.value_or(
      DeadbandCounts{summary.ticks, summary.ticks, 0, summary.ticks, 0, 0, 0});
  const double seconds = std::max(1e-9, static_cast<double>(frames.ticks) * dt);
  t.demands_per_s = static_cast<double>(frames.demand_frames()) / seconds;
  t.feedback_per_s = static_cast<double>(frames.feedback_frames()) / seconds;
  t.ticks_per_s = static_cast<double>(frames.ticks) / seconds;
  return t;
}

/// forcelink-slave processes, one per condition, for --over-tcp.
class SlaveFleet {
 public:
  SlaveFleet(const StudyConfig& study, const std::string& binary) {
    dir_ = std::filesystem::temp_directory_path() / ("forcelink-study-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    for (std::size_t i = 0; i < study.conditions.size(); ++i) {
      auto s = slave_for(study, study.conditions[i]);
      const std::uint16_t port = free_port();
      s.listen = "127.0.0.1:" + std::to_string(port);
      const auto cfg = dir_ / ("slave" + std::to_string(i) + ".yaml");
      std::ofstream(cfg) << config::to_yaml(s);
      slaves_.push_back(std::make_unique<ChildProcess>(
          std::vector<std::string>{binary, "--config", cfg.string(), "--log-level", "warn"},
          (dir_ / ("slave" + std::to_string(i) + ".log")).string()));
      ports_.push_back(port);
      if (!wait_for_port(port, std::chrono::seconds(5)))
        throw NetworkError("forcelink-slave for condition '" + study.conditions[i].name +
                           "' did not start: " + slaves_.back()->log());
    }
  }
  ~SlaveFleet() {
    for (auto& s : slaves_) s->signal(SIGTERM);
    for (auto& s : slaves_) s->wait(std::chrono::seconds(5));
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  [[nodiscard]] boost::asio::ip::tcp::endpoint endpoint(std::size_t condition) const {
    return {boost::asio::ip::make_address("127.0.0.1"), ports_[condition]};
  }

 private:
  std::filesystem::path dir_;
  std::vector<std::unique_ptr<ChildProcess>> slaves_;
  std::vector<std::uint16_t> ports_;
};

TrialMetrics mean_of(const std::vector<StudyTrial>& trials) {
  TrialMetrics m;
  if (trials.empty()) return m;
  const double n = static_cast<double>(trials.size());
  for (const auto& t : trials) {
    m.mean_d_mm += t.metrics.mean_d_mm / n;
    m.std_d_mm += t.metrics.std_d_mm / n;
    m.mean_d_line_mm += t.metrics.mean_d_line_mm / n;
    m.std_d_line_mm += t.metrics.std_d_line_mm / n;
    m.mean_x_mm += t.metrics.mean_x_mm / n;
    m.std_x_mm += t.metrics.std_x_mm / n;
    m.time_s += t.metrics.time_s / n;
    m.max_d_mm += t.metrics.max_d_mm / n;
    m.errors += t.metrics.errors / n;
    m.in_skin_share += t.metrics.in_skin_share / n;
    m.mean_x_in_skin_mm += t.metrics.mean_x_in_skin_mm / n;
    m.mean_x_above_mm += t.metrics.mean_x_above_mm / n;
    m.x_in_skin_share += t.metrics.x_in_skin_share / n;
  }
  return m;
}

}  // namespace

std::vector<ConditionResult> run_study(const StudyConfig& study, const StudyOptions& options) {
  std::vector<ConditionResult> results(study.conditions.size());
  std::vector<TrialJob> jobs;
  for (std::size_t c = 0; c < study.conditions.size(); ++c) {
    results[c].condition = study.conditions[c];
    const std::size_t trials = std::max<std::size_t>(1, study.operators.size());
    results[c].trials.resize(trials);
    for (std::size_t o = 0; o < trials; ++o) jobs.push_back({c, o});
  }
  std::unique_ptr<SlaveFleet> fleet;
  if (options.over_tcp) fleet = std::make_unique<SlaveFleet>(study, options.slave_binary);

  std::atomic<std::size_t> next{0};
  std::mutex error_mutex;
  std::string first_error;
  auto worker = [&] {
    for (std::size_t j; (j = next.fetch_add(1)) < jobs.size();) {
      const auto& job = jobs[j];
      const auto& condition = study.conditions[job.condition];
      try {
        const std::string op = study.operators.empty() ? "" : study.operators[job.op];
        const auto master = master_for(study, condition, op);
        StudyTrial t;
        if (fleet) {
          master::TcpLockstepLink link(fleet->endpoint(job.condition), study.rate_hz, "study");
          t = run_one(link, master);
        } else {
          slave::InProcessLink link(slave_for(study, condition), study.rate_hz);
          t = run_one(link, master);
        }
        results[job.condition].trials[job.op] = std::move(t);
      } catch (const std::exception& e) {
        std::lock_guard lock(error_mutex);
        if (first_error.empty())
          first_error = "trial '" + condition.name + "'" +
                        (study.operators.empty() ? "" : " / " + study.operators[job.op]) + ": " + e.what();
      }
    }
  };
  const unsigned n = options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned i = 0; i < std::min<std::size_t>(n, jobs.size()); ++i) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!first_error.empty()) throw Error(first_error);

  for (auto& r : results) {
    r.average = mean_of(r.trials);
    for (const auto& t : r.trials) r.finished += t.finished ? 1 : 0;
  }
  return results;
}

}  // namespace forcelink::analysis
