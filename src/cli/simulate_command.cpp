#include <fmt/format.h>

#include <iostream>
#include <limits>

#include "fqcheck/cli/commands.hpp"
#include "fqcheck/cli/outputs.hpp"
#include "fqcheck/criteria/locate.hpp"
#include "fqcheck/evaluation/check_case.hpp"
#include "fqcheck/io/case_file.hpp"
#include "fqcheck/modal/modal_analysis.hpp"
#include "fqcheck/report/trace_output.hpp"
#include "fqcheck/sim/simulate.hpp"

#ifndef FQCHECK_VERSION
#define FQCHECK_VERSION "unknown"
#endif

namespace fqcheck::cli {

// `fqcheck simulate`: one maneuver of one configuration, written as CSV
// (report/trace_output.hpp): --csv FILE gets a plain CSV (header first, units in the column
// names) and its metadata in FILE.json beside it, both published atomically, the CSV streamed
// to disk; without --csv the plain CSV goes to standard output and the metadata nowhere.
int run_simulate(const SimulateArgs& a) {
  // Where the metadata goes (docs/results-format.md section 5).
  const auto mode = report::parse_trace_metadata(a.metadata);
  if (!mode) {
    throw InputError(
        {"", 0, 0, "--metadata"},
        fmt::format("unknown metadata mode '{}' (sidecar, comments or none)", a.metadata));
  }
  const report::TraceMetadata metadata = *mode;
  const auto c = load_case(criteria::locate_case(a.case_file));
  const ParameterSet overrides = parameter_overrides(a.parameters, {&c});
  const auto sys = build_system(c, a.condition, a.configuration, overrides);
  if (a.csv) {  // links, FIFOs, two names for one file: refused up front
    std::vector<FileTarget> targets{{"--csv", *a.csv}};
    if (metadata == report::TraceMetadata::sidecar) {
      targets.push_back({"--csv (metadata sidecar)", report::trace_sidecar_path(*a.csv)});
    }
    check_output_targets({}, targets);
  }
  // A test-plan id (the default plan or the case's own) or the short KIND:MAGNITUDE form.
  std::optional<ManeuverSpec> m;
  for (const auto& x : c.test_plan ? *c.test_plan : default_test_plan()) {
    if (x.id == a.maneuver) m = x;
  }
  if (!m) m = parse_maneuver_spec(a.maneuver);
  // A plan entry sized to the airplane (travel, tau_R, T_d) is resolved as check resolves it;
  // a spiral record is extended to two spiral time constants.
  if (m->sized_to_airplane() || m->purpose == ManeuverPurpose::spiral) {
    const auto modes = modal::analyze_modes(sys.linear());
    m = evaluation::record_for_modes(
        evaluation::size_for_airplane(*m, modes, c, a.condition, a.configuration), modes);
  }
  if (!(a.sample_rate_hz > 0.0) || !std::isfinite(a.sample_rate_hz)) {
    throw InputError(
        {"", 0, 0, "--rate"},
        fmt::format("the sample rate must be a positive number of Hz, got {}", a.sample_rate_hz));
  }
  if (!(a.max_values > 0.0) || !std::isfinite(a.max_values)) {
    throw InputError({"", 0, 0, "--max-values"},
                     fmt::format("the budget must be a positive number, got {}", a.max_values));
  }
  if (a.duration_s && (!(*a.duration_s > 0.0) || !std::isfinite(*a.duration_s))) {
    throw InputError(
        {"", 0, 0, "--duration"},
        fmt::format("the duration must be a positive number of seconds, got {}", *a.duration_s));
  }
  if (a.duration_s) m->duration_s = *a.duration_s;
  if (a.start_s) {
    if (!(*a.start_s >= 0.0) || !std::isfinite(*a.start_s)) {
      throw InputError({"", 0, 0, "--start"}, "the input start must be a time >= 0 s");
    }
    m->start_s = *a.start_s;
    if (!a.duration_s) m->duration_s += *a.start_s;
  }
  SimulationOptions o;
  o.sample_rate_hz = a.sample_rate_hz;
  o.max_recorded_values = a.max_values;
  {
    const double values =
        (m->duration_s * o.sample_rate_hz + 1.0) * static_cast<double>(sys.linear().C.rows());
    if (!(values <= o.max_recorded_values)) {
      throw InputError(
          {"", 0, 0, "--rate"},
          fmt::format("{} s at {} Hz would record {:.3g} values ({} channels), more than the "
                      "budget of {:.3g}; lower --rate or --duration, or raise --max-values",
                      m->duration_s, o.sample_rate_hz, values, sys.linear().C.rows(),
                      o.max_recorded_values));
    }
  }
  if (a.integrator == "exact") {
    o.integrator = Integrator::exact_piecewise_linear;
  } else if (a.integrator != "odeint") {
    throw InputError({"", 0, 0, "--integrator"},
                     fmt::format("unknown integrator '{}' (odeint or exact)", a.integrator));
  }
  const auto r = simulate(sys, *m, o);
  // A divergent configuration can overflow within the duration asked for: the user's to
  // shorten, named (the CSV cannot carry the infinite samples).
  double first_overflow_s = std::numeric_limits<double>::infinity();
  std::string overflowing;
  for (const auto& ch : r.trace.channels()) {
    for (std::size_t i = 0; i < ch.values.size(); ++i) {
      if (std::isfinite(ch.values[i])) continue;
      if (r.trace.time()[i] < first_overflow_s) {
        first_overflow_s = r.trace.time()[i];
        overflowing = ch.name;
      }
      break;
    }
  }
  if (!overflowing.empty()) {
    throw InputError(
        {"", 0, 0, "--duration"},
        fmt::format("the response diverges: {} overflows at t = {:.4g} s of the {:.4g} s asked "
                    "for; shorten --duration below {:.4g} s",
                    overflowing, first_overflow_s, m->duration_s, first_overflow_s));
  }
  // The provenance goes with the trace's own metadata, without copying the trace.
  report::TraceOutputOptions out;
  out.metadata = metadata;
  out.tool_version = FQCHECK_VERSION;
  out.extra_metadata = {
      {"case", c.path}, {"condition", a.condition}, {"configuration", a.configuration}};
  for (const auto& [name, value] : overrides) {  // --set: a study stays traceable
    out.extra_metadata["parameter_override." + name] = fmt::format("{}", value);
  }
  if (a.csv) {
    for (const auto& p : report::write_trace_files(r.trace, *a.csv, out)) {
      std::cout << "wrote " << p.string() << "\n";
    }
  } else {
    report::write_trace_stream(r.trace, std::cout, out);
  }
  for (const auto& iv : r.clipped) {
    std::cerr << fmt::format("note: {} clipped at its {} limit from {:.4f} s to {:.4f} s\n",
                             iv.saturation, iv.side > 0 ? "upper" : "lower", iv.start_s, iv.end_s);
  }
  if (std::isfinite(r.input_removed_s)) {
    std::cerr << fmt::format("note: input removed at {:.4f} s (bank change {} deg)\n",
                             r.input_removed_s, m->stop_bank_change_deg);
  }
  return 0;
}

}  // namespace fqcheck::cli
