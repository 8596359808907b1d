#include "analysis/report.hpp"

#include <algorithm>
#include <cstdio>

namespace forcelink::analysis {

nlohmann::json to_json(const TrialMetrics& m) {
  return {{"mean_d_mm", m.mean_d_mm},
          {"std_d_mm", m.std_d_mm},
          {"mean_x_mm", m.mean_x_mm},
          {"std_x_mm", m.std_x_mm},
          {"time_s", m.time_s},
          {"errors", m.errors},
          {"mean_d_line_mm", m.mean_d_line_mm},
          {"std_d_line_mm", m.std_d_line_mm},
          {"max_d_mm", m.max_d_mm},
          {"samples", m.samples},
          {"touched_skin", m.touched_skin},
          {"first_contact_s", m.first_contact_s},
          {"in_skin_share", m.in_skin_share},
          {"mean_x_in_skin_mm", m.mean_x_in_skin_mm},
          {"mean_x_above_mm", m.mean_x_above_mm},
          {"x_in_skin_share", m.x_in_skin_share}};
}

std::string table_header() {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-12s %11s %11s %10s %10s %9s %6s", "trial", "mean d (mm)", "mean x (mm)",
                "std d (mm)", "std x (mm)", "time (s)", "error");
  return buf;
}

std::string table_row(const std::string& label, const TrialMetrics& m) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-12s %11.2f %11.2f %10.2f %10.2f %9.2f %6.3g", label.c_str(), m.mean_d_mm,
                m.mean_x_mm, m.std_d_mm, m.std_x_mm, m.time_s, m.errors);
  return buf;
}

LinkTraffic link_of(const ConditionResult& c) {
  LinkTraffic l;
  const double n = static_cast<double>(std::max<std::size_t>(1, c.trials.size()));
  l.energy_created_max_j = l.peak_created_max_j = c.trials.empty() ? 0 : -1e300;
  for (const auto& t : c.trials) {
    l.demands_per_s += t.demands_per_s / n;
    l.feedback_per_s += t.feedback_per_s / n;
    l.ticks_per_s += t.ticks_per_s / n;
    l.energy_created_mean_j += t.energy_created_j / n;
    l.energy_created_max_j = std::max(l.energy_created_max_j, t.energy_created_j);
    l.peak_created_max_j = std::max(l.peak_created_max_j, t.peak_created_j);
  }
  return l;
}

nlohmann::json to_json(const LinkTraffic& l) {
  return {{"demands_per_s", l.demands_per_s},
          {"feedback_per_s", l.feedback_per_s},
          {"ticks_per_s", l.ticks_per_s},
          {"demand_reduction", l.demand_reduction()},
          {"feedback_reduction", l.feedback_reduction()},
          {"energy_created_mean_j", l.energy_created_mean_j},
          {"energy_created_max_j", l.energy_created_max_j},
          {"peak_created_max_j", l.peak_created_max_j}};
}

namespace {

/// The paper's measures, in its tables' order.
struct Measure {
  const char* label;
  const char* key;
  double TrialMetrics::*field;
  double PaperValues::*paper;
};
constexpr Measure kMeasures[] = {
    {"mean d (mm)", "mean_d_mm", &TrialMetrics::mean_d_mm, &PaperValues::mean_d_mm},
    {"mean x (mm)", "mean_x_mm", &TrialMetrics::mean_x_mm, &PaperValues::mean_x_mm},
    {"std d (mm)", "std_d_mm", &TrialMetrics::std_d_mm, &PaperValues::std_d_mm},
    {"std x (mm)", "std_x_mm", &TrialMetrics::std_x_mm, &PaperValues::std_x_mm},
    {"time (s)", "time_s", &TrialMetrics::time_s, &PaperValues::time_s},
    {"error", "errors", &TrialMetrics::errors, &PaperValues::errors}};

}  // namespace

nlohmann::json to_json(const std::vector<ConditionResult>& study) {
  nlohmann::json conditions = nlohmann::json::array();
  for (const auto& c : study) {
    nlohmann::json trials = nlohmann::json::array();
    for (const auto& t : c.trials) {
      auto j = to_json(t.metrics);
      j["operator"] = t.operator_name;
      j["finished"] = t.finished;
      j["ended_by"] = t.ended_by;
      j["energy_created_j"] = t.energy_created_j;
      j["force_swing_n"] = t.force_swing_n;
      j["peak_created_j"] = t.peak_created_j;
      j["demands_per_s"] = t.demands_per_s;
      j["feedback_per_s"] = t.feedback_per_s;
      j["ticks_per_s"] = t.ticks_per_s;
      if (c.condition.mapping == master::MappingKind::kCoupling) j["coupling"] = to_json(t.coupling);
      trials.push_back(j);
    }
    auto avg = to_json(c.average);
    avg.erase("samples");
    avg.erase("touched_skin");
    avg.erase("first_contact_s");
    nlohmann::json paper = nullptr;
    if (c.condition.paper.given()) {
      paper = {{"source", c.condition.paper.source}};
      for (const auto& m : kMeasures) {
        const double p = c.condition.paper.*m.paper;
        paper[m.key] = p;
        paper[std::string(m.key) + "_ratio"] = p > 0 ? nlohmann::json(c.average.*m.field / p) : nullptr;
      }
    }
    conditions.push_back({{"name", c.condition.name},
                          {"paper", paper},
                          {"mapping", config::name_of(c.condition.mapping, master::kMappingNames)},
                          {"free_damping_nspm", c.condition.free_damping_nspm},
                          {"round_trip_ms", c.condition.round_trip_ms},
                          {"jitter_ms", c.condition.jitter_ms},
                          {"passivity", config::name_of(c.condition.passivity, kPassivityNames)},
                          {"deadband_k", c.condition.deadband_k},
                          {"link", to_json(link_of(c))},
                          {"trials", trials},
                          {"average", avg},
                          {"finished", c.finished}});
  }
  return {{"conditions", conditions}};
}

namespace {

std::string printf_string(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

std::string arms_table(const std::vector<ConditionResult>& arms) {
  // docs/DELAY.md: seed 001's arms (the coupling) under delay, one trial per condition.
  std::string out =
      printf_string("\nThe arms under delay (the coupling)\n%-28s %8s %5s %9s %11s %12s %10s %10s %9s %9s\n",
                    "condition", "RTT (ms)", "TDPA", "finished", "E (J)", "swing (N*m)", "track rms",
                    "track max", "peak F_e", "contact");
  for (const auto& c : arms) {
    double e = -1e300, swing = 0, rms = 0, max = 0, peak = 0, contact = -1;
    for (const auto& t : c.trials) {
      e = std::max(e, t.energy_created_j);
      swing = std::max(swing, t.force_swing_n);
      rms = std::max(rms, t.coupling.tracking_rms.norm());
      max = std::max(max, t.coupling.tracking_max.norm());
      peak = std::max(peak, t.coupling.peak_env_effort);
      contact = std::max(contact, t.coupling.first_contact_s);
    }
    out += printf_string("%-28s %8.0f %5s %6d/%-2zu %11.4f %12.4f %10.4f %10.4f %9.4f %9s\n",
                         c.condition.name.c_str(), c.condition.round_trip_ms,
                         c.condition.passivity == PassivityMode::kTdpa ? "yes" : "no", c.finished,
                         c.trials.size(), e, swing, rms, max, peak,
                         contact < 0 ? "never" : printf_string("%.2f s", contact).c_str());
  }
  return out +
         "(track: |q_m - q_s| while engaged [rad or m]; peak F_e: the environment's largest effort; contact: "
         "the first with it)\n";
}

std::string scalpel_tables(const std::vector<ConditionResult>& study);

}  // namespace

std::string study_tables(const std::vector<ConditionResult>& study) {
  std::vector<ConditionResult> scalpel, arms;
  for (const auto& c : study)
    (c.condition.mapping == master::MappingKind::kCoupling ? arms : scalpel).push_back(c);
  std::string out;
  if (!scalpel.empty()) out += scalpel_tables(scalpel);
  if (!arms.empty()) out += arms_table(arms);
  return out;
}

namespace {

/// Tables 1 to N: each condition's operators, one row each, and their average.
std::string condition_tables(const std::vector<ConditionResult>& study) {
  std::string out;
  int number = 1;
  for (const auto& c : study) {
    out += printf_string("\nTable %d analogue: %s (%zu operators, %d finished)\n", number++,
                         c.condition.name.c_str(), c.trials.size(), c.finished);
    out += table_header() + "\n";
    for (const auto& t : c.trials)
      out += table_row(t.operator_name + (t.finished ? "" : "*"), t.metrics) + "\n";
    out += table_row("Avg.", c.average) + "\n";
  }
  return out + "(* did not finish the task within its time limit)\n";
}

/// Table N+1: each measure's average under each condition, side by side.
std::string overall_table(const std::vector<ConditionResult>& study) {
  bool any_paper = false;
  for (const auto& c : study) any_paper |= c.condition.paper.given();
  // Numbered after the conditions' own tables.
  std::string out = printf_string("\nTable %zu analogue: overall averages\n%-14s", study.size() + 1, "");
  for (const auto& c : study) out += printf_string(any_paper ? " %29s" : " %20s", c.condition.name.c_str());
  out += "\n";
  // Beside each measure, when the study names them, the paper's value and the ratio to it: a finding either
  // way, never a target (docs/OPERATOR_MODEL.md).
  const auto cell = [&](const ConditionResult& c, const Measure& m) {
    const double v = c.average.*m.field;
    if (!any_paper) return printf_string(" %20.2f", v);
    if (!c.condition.paper.given()) return printf_string(" %29.2f", v);
    const double p = c.condition.paper.*m.paper;
    return p > 0 ? printf_string(" %8.2f (paper %6.2f, x%4.2f)", v, p, v / p)
                 : printf_string(" %8.2f (paper %6.2f)       ", v, p);
  };
  for (const auto& m : kMeasures) {
    out += printf_string("%-14s", m.label);
    for (const auto& c : study) out += cell(c, m);
    out += "\n";
  }
  out += printf_string("%-14s", "in skin (%)");
  for (const auto& c : study)
    out += printf_string(any_paper ? " %29.1f" : " %20.1f", 100 * c.average.in_skin_share);
  out += "\n";
  std::vector<std::string> sources;  // each named once
  for (const auto& c : study)
    if (c.condition.paper.given() &&
        std::find(sources.begin(), sources.end(), c.condition.paper.source) == sources.end())
      sources.push_back(c.condition.paper.source);
  for (const auto& source : sources)
    out += "(paper: " + source + "; x: this study's value over the paper's)\n";
  out += printf_string("%-14s", "finished");
  for (const auto& c : study)
    out += printf_string(any_paper ? " %26d/%zu" : " %17d/%zu", c.finished, c.trials.size());
  return out + "\n";
}

/// docs/DELAY.md: per condition, how many finished, the energy the link created (mean and largest over the
/// operators) and the largest contact-force swing, beside the paper's measures. Empty when no condition
/// delays the link or runs a passivity controller.
std::string delay_table(const std::vector<ConditionResult>& study) {
  bool delayed = false;
  for (const auto& c : study)
    delayed |= c.condition.round_trip_ms > 0 || c.condition.passivity != PassivityMode::kNone;
  if (!delayed) return "";
  std::string out = printf_string("\nThe link under delay\n%-28s %8s %5s %9s %11s %11s %10s %9s %9s %9s\n",
                                  "condition", "RTT (ms)", "TDPA", "finished", "E mean (J)", "E max (J)",
                                  "swing (N)", "d (mm)", "x (mm)", "time (s)");
  for (const auto& c : study) {
    double e_mean = 0, e_max = -1e300, swing = 0;
    for (const auto& t : c.trials) {
      e_mean += t.energy_created_j / static_cast<double>(c.trials.size());
      e_max = std::max(e_max, t.energy_created_j);
      swing = std::max(swing, t.force_swing_n);
    }
    out += printf_string(
        "%-28s %8.0f %5s %6d/%-2zu %11.4f %11.4f %10.2f %9.2f %9.2f %9.2f\n", c.condition.name.c_str(),
        c.condition.round_trip_ms, c.condition.passivity == PassivityMode::kTdpa ? "yes" : "no", c.finished,
        c.trials.size(), e_mean, e_max, swing, c.average.mean_d_mm, c.average.mean_x_mm, c.average.time_s);
  }
  return out;
}

/// The condition with k = 0 and otherwise the same link (mapping, B, delay, passivity): what a deadband's
/// condition is compared with. Null when the study has none.
const ConditionResult* full_rate_twin(const std::vector<ConditionResult>& study, const StudyCondition& c) {
  for (const auto& o : study)
    if (o.condition.deadband_k == 0 && o.condition.mapping == c.mapping &&
        o.condition.free_damping_nspm == c.free_damping_nspm && o.condition.round_trip_ms == c.round_trip_ms &&
        o.condition.jitter_ms == c.jitter_ms && o.condition.passivity == c.passivity)
      return &o;
  return nullptr;
}

/// docs/DATA_REDUCTION.md: per condition, the frames each way and their reduction, seed 000's measures and
/// their change from the same link at k = 0, and the link's energy. Empty when no condition deadbands.
std::string deadband_table(const std::vector<ConditionResult>& study) {
  if (std::none_of(study.begin(), study.end(), [](const auto& c) { return c.condition.deadband_k > 0; }))
    return "";
  std::string out = printf_string(
      "\nThe perceptual deadband (both ways; change from the same link at k = 0)\n%-22s %5s %5s %4s %8s %8s "
      "%6s %6s %7s %7s %7s %7s %7s %7s %6s %6s %10s %10s\n",
      "condition", "k (%)", "RTT", "TDPA", "F_s /s", "F_e /s", "red->", "red<-", "d (mm)", "d chg", "x (mm)",
      "x chg", "time", "t chg", "error", "e chg", "E end (J)", "E peak (J)");
  const auto change = [](double v, const ConditionResult* base, double TrialMetrics::*f) {
    if (!base || base->average.*f == 0) return std::string("      -");
    return printf_string(" %+6.1f%%", 100.0 * (v / (base->average.*f) - 1.0));
  };
  for (const auto& c : study) {
    const LinkTraffic l = link_of(c);
    const ConditionResult* base = full_rate_twin(study, c.condition);
    const TrialMetrics& m = c.average;
    out += printf_string("%-22s %5.1f %5.0f %4s %8.1f %8.1f %5.1f%% %5.1f%%", c.condition.name.c_str(),
                         100 * c.condition.deadband_k, c.condition.round_trip_ms,
                         c.condition.passivity == PassivityMode::kTdpa ? "yes" : "no", l.demands_per_s,
                         l.feedback_per_s, 100 * l.demand_reduction(), 100 * l.feedback_reduction());
    out += printf_string(" %7.2f", m.mean_d_mm) + change(m.mean_d_mm, base, &TrialMetrics::mean_d_mm);
    out += printf_string(" %7.2f", m.mean_x_mm) + change(m.mean_x_mm, base, &TrialMetrics::mean_x_mm);
    out += printf_string(" %7.2f", m.time_s) + change(m.time_s, base, &TrialMetrics::time_s);
    out += printf_string(" %6.2f %+6.2f", m.errors, base ? m.errors - base->average.errors : 0.0);
    out += printf_string(" %10.4f %10.4f\n", l.energy_created_max_j, l.peak_created_max_j);
  }
  return out + "(F_s /s, F_e /s: frames a second each way, keep-alives included; red: their reduction from one "
               "a tick; e chg: errors' difference; E end: the most energy any trial's link had created at its "
               "end, E peak: at any tick [J], <= 0 is passive)\n";
}

/// Each condition after the first against the first: which way each measure went.
std::string against_the_first(const std::vector<ConditionResult>& study) {
  std::string out;
  for (std::size_t i = 1; i < study.size(); ++i) {
    const auto& base = study.front();
    out += "\n" + study[i].condition.name + " against " + base.condition.name + ":";
    for (const auto& m : kMeasures) {
      const double a = study[i].average.*m.field, b = base.average.*m.field;
      out += printf_string(" %s %s;", m.label, a < b ? "lower" : a > b ? "higher" : "equal");
    }
    out += "\n";
  }
  return out;
}

std::string scalpel_tables(const std::vector<ConditionResult>& study) {
  return condition_tables(study) + overall_table(study) + delay_table(study) + deadband_table(study) +
         against_the_first(study);
}

}  // namespace
}  // namespace forcelink::analysis
