#include "fqcheck/report/junit.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <set>
#include <vector>

#include "fqcheck/report/json_results.hpp"

namespace fqcheck::report {

namespace {

namespace ev = fqcheck::evaluation;
namespace cr = fqcheck::criteria;

// Decodes one UTF-8 sequence at s[i]; returns the code point and advances i, or returns
// U+FFFD and advances one byte for an invalid sequence (overlong, surrogate, > U+10FFFF).
char32_t decode_utf8(std::string_view s, std::size_t& i) {
  const auto b0 = static_cast<unsigned char>(s[i]);
  if (b0 < 0x80) {
    ++i;
    return b0;
  }
  int n = 0;
  char32_t cp = 0;
  if ((b0 & 0xE0) == 0xC0) {
    n = 1;
    cp = b0 & 0x1F;
  } else if ((b0 & 0xF0) == 0xE0) {
    n = 2;
    cp = b0 & 0x0F;
  } else if ((b0 & 0xF8) == 0xF0) {
    n = 3;
    cp = b0 & 0x07;
  } else {
    ++i;
    return 0xFFFD;
  }
  if (i + static_cast<std::size_t>(n) >= s.size()) {  // truncated sequence
    ++i;
    return 0xFFFD;
  }
  for (int k = 1; k <= n; ++k) {
    const auto b = static_cast<unsigned char>(s[i + k]);
    if ((b & 0xC0) != 0x80) {
      ++i;
      return 0xFFFD;
    }
    cp = (cp << 6) | (b & 0x3F);
  }
  static constexpr char32_t min_for_length[] = {0, 0x80, 0x800, 0x10000};
  if (cp < min_for_length[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
    ++i;
    return 0xFFFD;
  }
  i += static_cast<std::size_t>(n) + 1;
  return cp;
}

void append_utf8(std::string& out, char32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// XML 1.0 Char: #x9 | #xA | #xD | [#x20-#xD7FF] | [#xE000-#xFFFD] | [#x10000-#x10FFFF]
bool xml_char(char32_t c) {
  return c == 0x9 || c == 0xA || c == 0xD || (c >= 0x20 && c <= 0xD7FF) ||
         (c >= 0xE000 && c <= 0xFFFD) || (c >= 0x10000 && c <= 0x10FFFF);
}

std::string num(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return fmt::format("{:.6g}", x);
}

std::string case_label(const CaseFile& c) {
  const std::string stem = std::filesystem::path(c.path).stem().string();
  if (!stem.empty()) return stem;
  return c.aircraft_name.empty() ? std::string("case") : c.aircraft_name;
}

// One part of a classname: [A-Za-z0-9_-] kept, every other byte (dots included) '_'.
std::string classname_part(std::string_view s) {
  std::string out;
  for (char ch : s) {
    const bool keep = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') ||
                      (ch >= '0' && ch <= '9') || ch == '_' || ch == '-';
    out += keep ? ch : '_';
  }
  return out.empty() ? std::string("_") : out;
}

// "cruise1 (Cruise 1)", or the id alone when the name adds nothing.
std::string labelled(const std::string& id, const std::string& name) {
  return name.empty() || name == id ? id : id + " (" + name + ")";
}

struct Counts {
  int tests = 0, failures = 0, errors = 0, skipped = 0;
  void add(const Counts& o) {
    tests += o.tests;
    failures += o.failures;
    errors += o.errors;
    skipped += o.skipped;
  }
  std::string attributes() const {
    return fmt::format(R"(tests="{}" failures="{}" errors="{}" skipped="{}")", tests, failures,
                       errors, skipped);
  }
};

std::string attr(std::string_view s) {
  return xml_escape(s, true);
}
std::string text(std::string_view s) {
  return xml_escape(s, false);
}

std::string property(std::string_view name, std::string_view value) {
  return fmt::format("      <property name=\"{}\" value=\"{}\"/>\n", attr(name), attr(value));
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& x : items) out += (out.empty() ? "" : ",") + x;
  return out;
}

// A unit after a number: none for dimensionless ("" or "1") values.
std::string unit_suffix(const std::string& unit) {
  return (unit.empty() || unit == "1") ? std::string() : " " + unit;
}

// Where a testcase belongs, for messages: "condition cruise1 (Cruise 1), configuration sas (SAS)".
struct Place {
  std::string condition, configuration;
  std::string text() const {
    return fmt::format("condition {}, configuration {}", condition, configuration);
  }
};

// One line: requirement, place, value, comparator, limit, margin, Level, Class, Category and
// the maneuver of the worst verdict.
std::string outcome_line(const cr::Verdict& v, const std::string& maneuver, const Place& at) {
  const std::string u = unit_suffix(v.unit);
  std::string s =
      fmt::format("{} {} at {}: {} = {}{}, required {} {}{}, margin {}{}", v.spec, v.paragraph,
                  at.text(), v.metric, num(v.value), u, cr::comparator_symbol(v.comparator),
                  num(v.limit), u, num(v.margin), u);
  s += fmt::format("; Level {} evaluated", v.level_evaluated);
  s += v.level_achieved ? fmt::format(", Level {} achieved", *v.level_achieved)
                        : std::string(", no Level achieved");
  s += fmt::format("; Class {}, Category {}", aircraft_class_name(v.aircraft_class),
                   category_name(v.category));
  if (!maneuver.empty()) s += "; maneuver " + maneuver;
  return s;
}

std::string waiver_text(const Waiver& w) {
  std::string s = fmt::format("waiver: requirement {}, configuration {}, condition {}\n",
                              w.requirement, w.configuration.empty() ? "(every)" : w.configuration,
                              w.condition.empty() ? "(every)" : w.condition);
  s += "waiver reason: " + w.reason + "\n";
  s += "waiver reference: " + w.reference + "\n";
  if (!w.where.file.empty()) {
    s += fmt::format("waiver declared at {}:{}:{}\n", w.where.file, w.where.line, w.where.column);
  }
  return s;
}

std::string details(const cr::Verdict& v, const std::string& maneuver, const Place& at) {
  std::string s = outcome_line(v, maneuver, at) + "\n";
  s += "basis: " + v.basis + (v.model_disagreement ? " (a reading disagrees with the model)" : "") +
       "\n";
  if (!v.limit_description.empty()) s += "limit: " + v.limit_description + "\n";
  for (const auto& c : v.checks) {
    s += fmt::format("check {}: {} {}{} {} {} (margin {}) {}{}\n", c.name, c.metric, num(c.value),
                     unit_suffix(c.unit), cr::comparator_symbol(c.comparator), num(c.limit),
                     num(c.margin), c.passed ? "passed" : "failed",
                     c.decides ? "" : " (information)");
    if (std::isfinite(c.uncertainty)) {
      s += fmt::format("  uncertainty +-{}{}\n", num(c.uncertainty),
                       c.within_uncertainty ? ": within uncertainty of the limit" : "");
    }
  }
  for (const auto& n : v.notes) s += "note: " + n + "\n";
  if (!v.reason.empty()) s += "reason: " + v.reason + "\n";
  if (v.waiver) s += waiver_text(*v.waiver);
  return s;
}

// Testcase name: "<spec> <paragraph> <title>" (the requirement id for an untitled one), with
// " (<requirement id>)" appended when two requirements of the configuration would share it.
// Dots stay: consumers split classnames at dots, not names.
std::string base_name(const cr::Verdict& v) {
  std::string s = v.spec;
  if (!v.paragraph.empty()) s += (s.empty() ? "" : " ") + v.paragraph;
  s += (s.empty() ? "" : " ") + (v.title.empty() ? v.requirement_id : v.title);
  return s;
}

std::string testcase_name(const ev::ConfigurationResult& cfg, const cr::Verdict& v) {
  for (const auto& o : cfg.verdicts) {
    if (o.aggregate && o.requirement_id != v.requirement_id && base_name(o) == base_name(v)) {
      return base_name(v) + " (" + v.requirement_id + ")";
    }
  }
  return base_name(v);
}

std::string element(std::string_view tag, std::string_view attributes, std::string_view body) {
  return fmt::format(">\n      <{} {}>{}</{}>\n    </testcase>\n", tag, attributes, text(body),
                     tag);
}

std::string testcase(const ev::ConfigurationResult& cfg, const cr::Verdict& v,
                     const std::string& classname, const std::string& name, const Place& at,
                     Counts& counts) {
  ++counts.tests;
  const std::string maneuver = v.aggregate ? governing_maneuver_id(cfg, v) : v.maneuver_id;
  std::string out =
      fmt::format("    <testcase classname=\"{}\" name=\"{}\"", attr(classname), attr(name));
  const std::string status(cr::verdict_status_name(v.status));
  if (v.waiver) {
    // Shown, counted apart (skipped), never a pass: the body keeps the verdict's own status.
    ++counts.skipped;
    const std::string body = "status: " + status + " (waived" +
                             (cfg.gated ? "" : "; configuration not gated") + ")\n" +
                             details(v, maneuver, at);
    return out + element("skipped",
                         fmt::format("message=\"{}\"", attr("waived: " + v.waiver->reason + " (" +
                                                            v.waiver->reference + ")")),
                         body);
  }
  if (!cfg.gated) {
    ++counts.skipped;
    return out + element("skipped",
                         fmt::format("message=\"{}\"",
                                     attr("not gated: status " + status + " at " + at.text())),
                         "status if gated: " + status + "\n" + details(v, maneuver, at));
  }
  switch (v.status) {
    case cr::VerdictStatus::pass:
      // a pass whose reading disagrees with the model says so (CI servers show system-out)
      if (!v.model_disagreement) return out + "/>\n";
      return out + fmt::format(">\n      <system-out>{}</system-out>\n    </testcase>\n",
                               text("model cross-check disagrees\n" + details(v, maneuver, at)));
    case cr::VerdictStatus::fail:
      ++counts.failures;
      return out + element("failure",
                           fmt::format("type=\"fail\" message=\"{}\"",
                                       attr(outcome_line(v, maneuver, at))),
                           details(v, maneuver, at));
    case cr::VerdictStatus::indeterminate:
      ++counts.errors;
      return out + element("error",
                           fmt::format("type=\"indeterminate\" message=\"{}\"",
                                       attr("indeterminate at " + at.text() + ": " + v.reason)),
                           details(v, maneuver, at));
    case cr::VerdictStatus::not_applicable:
      ++counts.skipped;
      return out + element("skipped",
                           fmt::format("message=\"{}\"",
                                       attr("not applicable at " + at.text() + ": " + v.reason)),
                           details(v, maneuver, at));
  }
  return out + "/>\n";
}

}  // namespace

std::string xml_escape(std::string_view s, bool attribute) {
  std::string out;
  out.reserve(s.size());
  std::size_t i = 0;
  while (i < s.size()) {
    const char32_t c = decode_utf8(s, i);
    switch (c) {
      case '&':
        out += "&amp;";
        continue;
      case '<':
        out += "&lt;";
        continue;
      case '>':
        out += "&gt;";
        continue;
      case '"':
        out += "&quot;";
        continue;
      case '\'':
        out += "&apos;";
        continue;
      case '\t':
        out += attribute ? "&#9;" : "\t";
        continue;
      case '\n':
        out += attribute ? "&#10;" : "\n";
        continue;
      case '\r':
        out += "&#13;";
        continue;  // a literal CR would be normalised away
      default:
        break;
    }
    if (xml_char(c)) {
      append_utf8(out, c);
    } else {
      out += fmt::format("\\u{:04X}", static_cast<std::uint32_t>(c));
    }
  }
  return out;
}

std::string junit_classname(std::string_view case_label, std::string_view condition_id,
                            std::string_view configuration_id) {
  return "fqcheck." + classname_part(case_label) + "." + classname_part(condition_id) + "." +
         classname_part(configuration_id);
}

std::string check_result_to_junit(const ev::CheckResult& r) {
  Counts total;
  std::string suites;
  std::set<std::string> classnames;  // unique over the document
  for (const auto& c : r.cases) {
    const std::string label = case_label(c.case_file);
    for (const auto& cond : c.conditions) {
      for (const auto& cfg : cond.configurations) {
        // Two suites that would share a classname (one case file given twice, stems that
        // differ only in characters replaced by '_') get "-2", "-3", ... in input order.
        const std::string base = junit_classname(label, cond.condition.id, cfg.id);
        std::string classname = base;
        for (int n = 2; classnames.count(classname); ++n) classname = fmt::format("{}-{}", base, n);
        classnames.insert(classname);
        const Place at{labelled(cond.condition.id, cond.condition.name),
                       labelled(cfg.id, cfg.name)};
        Counts counts;
        std::string cases;
        std::set<std::string> names;
        for (const auto& v : cfg.verdicts) {
          if (!v.aggregate) continue;
          std::string name = testcase_name(cfg, v);
          for (int n = 2; names.count(name); ++n)
            name = fmt::format("{} #{}", testcase_name(cfg, v), n);
          names.insert(name);
          cases += testcase(cfg, v, classname, name, at, counts);
        }
        std::string props = "    <properties>\n";
        props += property("criteria", r.criteria_file);
        props += property("spec", r.criteria_spec);
        props += property("level", std::to_string(r.level));
        props += property("case", c.case_file.path);
        props += property("class", aircraft_class_name(c.case_file.aircraft_class));
        props += property("category", category_name(cond.condition.category));
        props += property("condition", cond.condition.name);
        props += property("condition_id", cond.condition.id);
        props += property("configuration", cfg.name);
        props += property("configuration_id", cfg.id);
        props += property("gated", cfg.gated ? "true" : "false");
        for (const auto& [name, value] : r.parameter_overrides) {
          props += property("parameter_override." + name, fmt::format("{}", value));
        }
        if (!r.condition_scope.empty())
          props += property("condition_scope", join(r.condition_scope));
        if (!r.configuration_scope.empty()) {
          props += property("configuration_scope", join(r.configuration_scope));
        }
        props += "    </properties>\n";
        suites += fmt::format("  <testsuite name=\"{}\" {}>\n{}{}  </testsuite>\n",
                              attr(label + "/" + cond.condition.id + "/" + cfg.id),
                              counts.attributes(), props, cases);
        total.add(counts);
      }
    }
  }
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += fmt::format(
      "<testsuites name=\"{}\" {}>\n",
      attr(r.criteria_spec.empty() ? std::string("fqcheck") : "fqcheck " + r.criteria_spec),
      total.attributes());
  out += suites;
  out += "</testsuites>\n";
  return out;
}

}  // namespace fqcheck::report
