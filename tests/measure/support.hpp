#pragma once
// Test helpers for the measure area: analytic signals as Traces and the published CSVs.
#include <cmath>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fqcheck/core/trace.hpp"
#include "fqcheck/core/units.hpp"

namespace fqcheck::measure::test {

inline constexpr double kPi = 3.14159265358979323846;

// Uniformly sampled channels from functions of t.
struct Fn {
  std::string name;
  std::string unit;
  std::function<double(double)> f;
};
inline Trace make_trace(double t0, double t1, double rate_hz, const std::vector<Fn>& fns) {
  std::vector<double> t;
  const auto n = static_cast<std::size_t>(std::llround((t1 - t0) * rate_hz));
  for (std::size_t i = 0; i <= n; ++i) t.push_back(t0 + static_cast<double>(i) / rate_hz);
  std::vector<Channel> cs;
  for (const auto& fn : fns) {
    Channel c{fn.name, fn.unit, {}};
    for (double x : t) c.values.push_back(fn.f(x));
    cs.push_back(std::move(c));
  }
  return Trace(std::move(t), std::move(cs));
}

// x(t) = A e^{-zeta wn t} cos(wd t + phase), the free response of a second-order mode.
inline std::function<double(double)> damped_cosine(double zeta, double wn, double amplitude,
                                                   double phase_rad = 0.0, double t0 = 0.0) {
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return [=](double t) {
    return amplitude * std::exp(-zeta * wn * (t - t0)) * std::cos(wd * (t - t0) + phase_rad);
  };
}

// Published Appendix D CSV: one column as a Trace with a single channel, built from the
// rows whose *_ocr_damaged flag is 0 (flagged and empty rows dropped, not interpolated:
// the measurements handle uneven sampling; window ends are linearly interpolated).
inline Trace published_column(const std::string& file, const std::string& column,
                              const std::string& channel, const std::string& unit) {
  std::ifstream in(std::string(FQCHECK_TEST_DATA_DIR) + "/published/" + file);
  if (!in) throw std::runtime_error("cannot open " + file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) head.push_back(c);
  }
  std::size_t ic = head.size(), iflag = head.size();
  for (std::size_t i = 0; i < head.size(); ++i) {
    if (head[i] == column) ic = i;
    if (head[i] == column.substr(0, column.find('_')) + "_ocr_damaged") iflag = i;
  }
  if (ic == head.size() || iflag == head.size()) throw std::runtime_error("no column " + column);
  std::vector<double> t, v;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    while (cells.size() < head.size()) cells.emplace_back();
    if (cells[iflag] != "0" || cells[ic].empty()) continue;
    t.push_back(std::stod(cells[0]));
    v.push_back(std::stod(cells[ic]));
  }
  return Trace(std::move(t), {Channel{channel, unit, std::move(v)}});
}

}  // namespace fqcheck::measure::test
