#include "fqcheck/report/verdict_counts.hpp"

namespace fqcheck::report {

void VerdictCounts::add(const criteria::Verdict& v) {
  if (!v.aggregate) return;
  if (v.waiver) {
    ++waived;
    return;
  }
  switch (v.status) {
    case criteria::VerdictStatus::pass:
      ++pass;
      break;
    case criteria::VerdictStatus::fail:
      ++fail;
      break;
    case criteria::VerdictStatus::indeterminate:
      ++indeterminate;
      break;
    case criteria::VerdictStatus::not_applicable:
      ++not_applicable;
      break;
  }
}

void VerdictCounts::add(const VerdictCounts& o) {
  pass += o.pass;
  fail += o.fail;
  indeterminate += o.indeterminate;
  not_applicable += o.not_applicable;
  waived += o.waived;
}

VerdictCounts count_verdicts(const evaluation::ConfigurationResult& cfg) {
  VerdictCounts n;
  for (const auto& v : cfg.verdicts) n.add(v);
  return n;
}

ConfigurationStatus configuration_status(const VerdictCounts& counts) {
  if (counts.fail > 0) return ConfigurationStatus::fail;
  if (counts.indeterminate > 0) return ConfigurationStatus::indeterminate;
  return ConfigurationStatus::pass;
}

std::string_view configuration_status_name(ConfigurationStatus s) {
  switch (s) {
    case ConfigurationStatus::pass:
      return "pass";
    case ConfigurationStatus::fail:
      return "fail";
    case ConfigurationStatus::indeterminate:
      return "indeterminate";
  }
  return "fail";
}

}  // namespace fqcheck::report
