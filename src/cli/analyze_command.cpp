#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "fqcheck/cli/app.hpp"
#include "fqcheck/cli/commands.hpp"
#include "fqcheck/cli/outputs.hpp"
#include "fqcheck/core/error.hpp"
#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/criteria/locate.hpp"
#include "fqcheck/evaluation/recorded.hpp"
#include "fqcheck/io/csv.hpp"
#include "fqcheck/io/trace_description.hpp"
#include "fqcheck/report/json_results.hpp"
#include "fqcheck/report/junit.hpp"
#include "fqcheck/report/markdown_report.hpp"

#ifndef FQCHECK_VERSION
#define FQCHECK_VERSION "unknown"
#endif

namespace fqcheck::cli {

int run_analyze(const AnalyzeArgs& a) {
  namespace fs = std::filesystem;
  // Inputs first: nothing is written unless everything loads.
  io::TraceDescription desc = a.describe_file ? io::read_trace_description_file(*a.describe_file)
                                              : io::default_trace_description();
  std::vector<io::ChannelMapOverride> maps;
  for (const auto& m : a.maps) maps.push_back(io::parse_channel_map_override(m));
  io::apply_channel_map_overrides(desc, maps);
  const Trace trace = io::read_described_trace(desc, fs::path(a.trace_file));

  evaluation::RecordedOptions opt;
  if (a.maneuver) {
    ManeuverKind k;
    if (!parse_maneuver_kind(*a.maneuver, k)) {
      throw InputError({"", 0, 0, "--maneuver"},
                       fmt::format("unknown maneuver kind '{}'", *a.maneuver));
    }
    opt.whole_trace_kind = k;
  }
  opt.described_segments = desc.segments;
  std::optional<criteria::Criteria> cr;
  if (a.criteria_file) {
    if (!a.aircraft_class || !a.category) {
      throw InputError({"", 0, 0, "--criteria"},
                       "grading a recorded trace needs --class and --category");
    }
    cr = criteria::load_criteria(criteria::locate_criteria(*a.criteria_file));
  }
  if (a.aircraft_class) {
    auto c = parse_aircraft_class(*a.aircraft_class);
    if (!c)
      throw InputError({"", 0, 0, "--class"}, fmt::format("unknown Class '{}'", *a.aircraft_class));
    opt.aircraft_class = *c;
  }
  if (a.category) {
    auto c = parse_category(*a.category);
    if (!c)
      throw InputError({"", 0, 0, "--category"}, fmt::format("unknown Category '{}'", *a.category));
    opt.category = *c;
  }
  opt.level = a.level.value_or(1);
  // Where everything goes, checked before the analysis: links and special files are refused.
  std::vector<ReportFolderTarget> folders;
  if (a.out_dir) folders.push_back(report_folder_target(*a.out_dir, a.trace_file));
  std::vector<FileTarget> file_targets;
  if (a.json_file) file_targets.push_back({"--json", *a.json_file});
  if (a.junit_file) file_targets.push_back({"--junit", *a.junit_file});
  check_output_targets(folders, file_targets);
  if (cr && std::find(cr->levels.begin(), cr->levels.end(), opt.level) == cr->levels.end()) {
    throw InputError({*a.criteria_file, 0, 0, "--level"},
                     fmt::format("Level {} is not defined by these criteria", opt.level));
  }

  auto analysis = evaluation::analyze_recorded(trace, a.trace_file, cr ? &*cr : nullptr, opt);
  evaluation::CheckResult result;
  result.criteria_file = a.criteria_file.value_or("(none: measurements only)");
  result.criteria_spec = cr ? cr->spec : "none";
  result.criteria_title = cr ? cr->title : "measurements only";
  result.fqcheck_version = FQCHECK_VERSION;
  result.level = opt.level;
  result.cases.push_back(analysis.result);

  std::vector<ReportFolder> reports;
  if (a.out_dir) {
    reports.push_back(
        {folders.front(), report::markdown_report(result, result.cases.front()).files});
  }
  std::vector<FileOutput> files;
  if (a.json_file) files.push_back({file_targets[0], report::check_result_to_json_text(result, 1)});
  if (a.junit_file) {
    files.push_back({file_targets[a.json_file ? 1 : 0], report::check_result_to_junit(result)});
  }
  std::vector<fs::path> written;
  try {
    written = write_outputs(reports, files);
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    // io/atomic_file.hpp: the writers' std::runtime_error is an I/O failure that names the
    // path (permission, disk full, read-only file system): the user's to fix, exit 2.
    throw IoError(e.what());
  }

  // What reading the file skipped or assumed (text columns, time stamps): io notes.
  std::vector<std::string> reading_notes;
  for (const auto& [key, value] : trace.metadata()) {
    if (key.starts_with("note.")) reading_notes.push_back(value);
  }
  const auto& maneuvers = result.cases.front().conditions.front().configurations.front().maneuvers;
  const std::size_t usable = static_cast<std::size_t>(
      std::count_if(analysis.segmentation.segments.begin(), analysis.segmentation.segments.end(),
                    [](const flighttest::Segment& s) { return s.usable && s.kind.has_value(); }));

  if (!a.quiet) {
    const auto& rep = analysis.conditioning;
    std::cout << fmt::format(
        "conditioning: {} samples, median dt {:.4g} s{}; {}\n", trace.size(),
        rep.sampling.median_dt_s,
        rep.resampled ? fmt::format(", resampled to {:.4g} s", rep.resampled_to_dt_s)
                      : std::string(),
        rep.filtered ? fmt::format("low-pass {:.3g} Hz ({})", rep.filter_cutoff_hz,
                                   rep.dutch_roll_frequency_source)
                     : std::string("not filtered"));
    for (const auto& n : reading_notes) std::cout << "  note: " << n << "\n";
    for (const auto& n : rep.notes) std::cout << "  note: " << n << "\n";
    std::cout << flighttest::segmentation_summary(analysis.segmentation);
    const auto& cfg = result.cases.front().conditions.front().configurations.front();
    for (const auto& m : cfg.maneuvers) {
      std::cout << fmt::format("{} ({}, {}):", m.spec.id, maneuver_kind_name(m.spec.kind),
                               maneuver_purpose_name(m.spec.purpose));
      for (const auto& x : m.measurements) {
        std::cout << (x.ok() ? fmt::format(" {}={:.4g}", x.metric, x.value)
                             : fmt::format(" {}=indeterminate", x.metric));
      }
      std::cout << "\n";
    }
    for (const auto& v : cfg.verdicts) {
      if (v.aggregate) {
        std::cout << fmt::format("{} {}: {}\n", v.paragraph, v.title,
                                 criteria::verdict_status_name(v.status));
      }
    }
    for (const auto& path : written) std::cout << "wrote " << path.string() << "\n";
  }
  // An empty analysis is not a success: nothing was measured (exit 1, with the reason).
  if (maneuvers.empty() || usable == 0) {
    std::string why;
    if (maneuvers.empty()) {
      why = fmt::format(
          "no maneuver found in {}: no control input beyond {} deg on the aileron (delta_a) or "
          "the rudder (delta_r), and no bank-and-release; name the maneuvers in a trace "
          "description ([[segments]]) or give --maneuver KIND for the whole trace",
          a.trace_file, opt.segmentation.threshold_deg);
    } else {
      std::string reasons;
      for (const auto& s : analysis.segmentation.segments) {
        reasons += fmt::format("{}segment {}: {}", reasons.empty() ? "" : "; ", s.id,
                               s.reason.empty() ? std::string("unclassified input") : s.reason);
      }
      why = fmt::format("no usable maneuver in {}: {} found, none usable ({})", a.trace_file,
                        maneuvers.size(), reasons);
    }
    std::cerr << "fqcheck: " << why << "\n";
    return static_cast<int>(ExitStatus::gate_failed);
  }
  if (!cr) return static_cast<int>(ExitStatus::pass);
  return static_cast<int>(result.gated_pass() ? ExitStatus::pass : ExitStatus::gate_failed);
}

}  // namespace fqcheck::cli
