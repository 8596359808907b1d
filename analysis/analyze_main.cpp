// forcelink-analyze: the measures of seed 000's study for one recorded trial.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "analysis/metrics.hpp"
#include "analysis/recording.hpp"
#include "analysis/report.hpp"
#include "common/cli.hpp"
#include "common/config_loader.hpp"

using namespace forcelink;

int main(int argc, char** argv) {
  CLI::App app{"forcelink-analyze: path distance d, depth error x, task time and error count of a recorded\n"
               "trial (seed 000, Tables 1-3), from the first contact of scalpel and skin on."};
  std::string run, task_path;
  bool json = false;
  app.add_option("recording", run, "a CSV written by forcelink-master --record")->required();
  app.add_option("-t,--task", task_path, "the task (YAML, configs/tasks/); default: the built-in rectangle");
  app.add_flag("--json", json, "print one JSON object instead of the table");
  CLI11_PARSE(app, argc, argv);

  return run_main("forcelink-analyze", [&] {
    const TaskConfig task = config::load_or_default<TaskConfig>(task_path);
    const analysis::Recording rec = analysis::read_recording(run);
    const analysis::TrialMetrics m = analysis::compute_metrics(rec.rows, task);
    if (json) {
      auto j = analysis::to_json(m);
      j["rows"] = rec.rows.size();
      j["truncated_last_row"] = rec.truncated_last_row;
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("%s\n%s\n", analysis::table_header().c_str(), analysis::table_row("this run", m).c_str());
      std::printf("  d to the infinite lines of eq. 10: mean %.2f mm, std %.2f mm; %zu rows after first contact at %.2f s\n",
                  m.mean_d_line_mm, m.std_d_line_mm, m.samples, m.first_contact_s);
      if (!m.touched_skin) std::printf("  the scalpel never touched the skin: nothing to measure\n");
    }
    if (rec.truncated_last_row)
      std::fprintf(stderr, "forcelink-analyze: note: the last row of %s is cut short (a crashed recording?); ignored\n",
                   run.c_str());
    return 0;
  });
}
