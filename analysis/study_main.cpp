// forcelink-study: seed 000's user study with scripted operators (Tables 1–3).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <CLI/CLI.hpp>

#include "analysis/report.hpp"
#include "analysis/study.hpp"
#include "common/app/cli.hpp"
#include "common/app/parse_command_line.hpp"
#include "common/app/source_dir.hpp"
#include "common/config/loader.hpp"
#include "common/rt/clock.hpp"
#include "master/operators/operator_population.hpp"

using namespace forcelink;

int main(int argc, char** argv) {
  CLI::App app{
      "forcelink-study: a population of scripted operators runs the three-round cutting task once per\n"
      "condition (velocity-force with B = 0 and B = 2, position-force for comparison), and the analogues of\n"
      "seed 000's Tables 1-3 are printed. In process by default (seconds); --over-tcp runs the very same\n"
      "trials against forcelink-slave processes in lockstep over loopback, with identical numbers. A study\n"
      "without operators runs the master config's own device once per condition (seed 001's arms under\n"
      "delay: configs/study/delay-arms.yaml)."};
  std::string config_path;
  bool json = false, over_tcp = false;
  unsigned threads = 0;
  const auto self = std::filesystem::read_symlink("/proc/self/exe");
  // Beside it when installed (/usr/bin); the build tree's slave/ folder otherwise.
  std::string slave_binary = app::installed_data_dir()
                                 ? (self.parent_path() / "forcelink-slave").string()
                                 : (self.parent_path().parent_path() / "slave" / "forcelink-slave").string();
  std::string draw_dir;
  int population_seed = master::kDefaultPopulationSeed, population_count = 10;
  auto* config_option =
      app.add_option("-c,--config", config_path, "the study (YAML, e.g. configs/study/paper-tables.yaml)");
  auto* draw_option = app.add_option("--draw-operators", draw_dir,
                                     "write a population of operator files (op01.yaml, ...) drawn from the "
                                     "published ranges into this folder, "
                                     "and exit");
  app.add_option("--population-seed", population_seed, "the draw's seed")->capture_default_str();
  app.add_option("--population-count", population_count, "how many operators to draw")
      ->capture_default_str()
      ->check(CLI::Range(1, 99));
  config_option->excludes(draw_option);
  app.add_flag("--json", json, "print the results as JSON");
  app.add_flag("--over-tcp", over_tcp, "run every trial over loopback TCP against forcelink-slave");
  app.add_option("--slave-binary", slave_binary,
                 "forcelink-slave to start for --over-tcp (default: the one beside this program when "
                 "installed, else the build tree's)");
  app.add_option("-j,--threads", threads, "trials run at once (default: every core)");
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;

  if (config_path.empty() && draw_dir.empty()) {
    std::fprintf(stderr, "forcelink-study: --config is required (or --draw-operators); see --help\n");
    return 2;
  }
  return run_main("forcelink-study", [&] {
    if (!draw_dir.empty()) {
      std::filesystem::create_directories(draw_dir);
      for (const auto& op : master::draw_population(population_count, population_seed)) {
        const auto path = std::filesystem::path(draw_dir) / (op.name + ".yaml");
        std::ofstream(path) << master::operator_file_text(op, population_seed);
        std::printf("%s\n", path.c_str());
      }
      return 0;
    }
    const auto study = config::load_file<analysis::StudyConfig>(config_path);
    analysis::StudyOptions options{over_tcp, slave_binary, threads};
    const std::uint64_t start = monotonic_ns();
    const auto results = analysis::run_study(study, options);
    const double seconds = static_cast<double>(monotonic_ns() - start) * 1e-9;
    if (json) {
      std::printf("%s\n", analysis::to_json(results).dump(2).c_str());
    } else {
      std::printf("%s", analysis::study_tables(results).c_str());
    }
    std::size_t trials = 0;
    for (const auto& r : results) trials += r.trials.size();
    std::fprintf(stderr, "forcelink-study: %zu trials %s in %.1f s\n", trials,
                 over_tcp ? "over loopback TCP" : "in process", seconds);
    return 0;
  });
}
