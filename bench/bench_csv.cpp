// Benchmark: a 1-hour, 100-Hz, 12-channel recorded trace (about 45 MB of CSV) written to /tmp,
// then read (streaming CSV reader), conditioned (sampling check, Hampel, trim, zero-phase
// low-pass) and segmented. Prints MB/s per phase and end to end, and the peak resident set
// (getrusage). Targets: >= 100 MB/s end to end, peak memory <= 3 x the file size.
//   bench_csv [seconds_of_data=3600] [path=/tmp/fqcheck_bench_1h.csv]
#include <sys/resource.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "fqcheck/flighttest/conditioning.hpp"
#include "fqcheck/flighttest/segmentation.hpp"
#include "fqcheck/io/csv.hpp"

namespace {

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void append(std::string& out, double v, int precision) {
  char buf[32];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision);
  out.append(buf, p);
}

// Streams the file row by row: a maneuver every 60 s, alternating rudder doublets (5 deg) and
// aileron steps (4 deg, held 5 s), with plausible analytic responses and sensor noise.
void write_record(const std::string& path, double duration_s) {
  std::ofstream out(path, std::ios::binary);
  std::string buf;
  buf.reserve(1 << 20);
  buf += "# synthetic 1-hour flight-test record (bench_csv)\n";
  buf +=
      "time_s,beta_deg,p_deg_s,r_deg_s,phi_deg,psi_deg,ay_ft_s2,delta_a_deg,delta_r_deg,"
      "delta_r_sas_deg,theta_deg,q_deg_s,nz_g\n";
  const double dt = 0.01;
  const auto n = static_cast<long>(duration_s / dt);
  unsigned noise_state = 12345;
  auto noise = [&] {
    noise_state = noise_state * 1664525u + 1013904223u;
    return (static_cast<double>(noise_state >> 8) / 16777216.0 - 0.5) * 0.02;
  };
  for (long i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    const double cycle = std::fmod(t, 120.0);
    const bool rudder_cycle = cycle < 60.0;
    const double tm = std::fmod(t, 60.0) - 10.0;  // input at 10 s into each minute
    double da = 0.0, dr = 0.0, beta = 0.0, p = 0.0, r = 0.0, phi = 0.0;
    if (rudder_cycle) {
      dr = tm >= 0 && tm < 1 ? 5.0 : tm >= 1 && tm < 2 ? -5.0 : 0.0;
      if (tm > 0) {
        const double e = std::exp(-0.2 * tm);
        beta = 2.0 * e * std::sin(1.3 * tm);
        r = -1.6 * e * std::sin(1.3 * tm + 0.4);
        p = 1.0 * e * std::sin(1.3 * tm + 1.2);
        phi = 1.5 * e * std::sin(1.3 * tm - 0.5);
      }
    } else {
      da = tm >= 0 && tm < 5 ? 4.0 : 0.0;
      if (tm > 0) {
        const double on = std::min(tm, 5.0);
        p = 6.0 * (1 - std::exp(-on / 0.8)) * (tm > 5 ? std::exp(-(tm - 5) / 0.8) : 1.0);
        phi = 6.0 * (on - 0.8 * (1 - std::exp(-on / 0.8))) * std::exp(-std::max(0.0, tm - 5) / 20);
        beta = 0.4 * std::exp(-0.2 * tm) * std::sin(1.3 * tm);
      }
    }
    const double sas = 0.8 * std::sin(1.3 * t) * std::exp(-0.001 * std::fmod(t, 60.0));
    append(buf, t, 9);
    for (double v : {beta + noise(), p + noise(), r + noise(), phi + noise(), 0.1 * t + noise(),
                     0.5 * beta + noise(), da + noise(), dr + sas + noise(), sas, 2.0 + noise(),
                     noise(), 1.0 + 0.1 * noise()}) {
      buf += ',';
      append(buf, v, 6);
    }
    buf += '\n';
    if (buf.size() > (1 << 20) - 512) {
      out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
      buf.clear();
    }
  }
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

}  // namespace

int main(int argc, char** argv) {
  const double duration = argc > 1 ? std::atof(argv[1]) : 3600.0;
  const std::string path = argc > 2 ? argv[2] : "/tmp/fqcheck_bench_1h.csv";
  auto t0 = std::chrono::steady_clock::now();
  write_record(path, duration);
  const double gen_s = seconds_since(t0);
  const double mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  const double rss_before = peak_rss_mb();
  std::printf("file: %s, %.1f MB, %.0f s of data at 100 Hz, 12 channels (written in %.2f s)\n",
              path.c_str(), mb, duration, gen_s);

  t0 = std::chrono::steady_clock::now();
  const auto start = t0;
  const fqcheck::Trace trace = fqcheck::io::read_trace_csv_file(path);
  const double read_s = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  const auto conditioned = fqcheck::flighttest::condition_trace(trace);
  const double cond_s = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  fqcheck::flighttest::SegmentationOptions options;
  options.gaps = conditioned.report.sampling.gaps;
  const auto segments = fqcheck::flighttest::segment_maneuvers(conditioned.trace, options);
  const double seg_s = seconds_since(t0);
  const double total_s = seconds_since(start);

  std::size_t spikes = 0;
  for (const auto& s : conditioned.report.spikes) spikes += s.replaced;
  std::printf("read:      %7.3f s  %7.1f MB/s  (%zu rows)\n", read_s, mb / read_s, trace.size());
  std::printf("condition: %7.3f s  %7.1f MB/s  (fc %.3f Hz, %zu spikes replaced, resampled %s)\n",
              cond_s, mb / cond_s, conditioned.report.filter_cutoff_hz, spikes,
              conditioned.report.resampled ? "yes" : "no");
  std::printf("segment:   %7.3f s  %7.1f MB/s  (%zu maneuvers)\n", seg_s, mb / seg_s,
              segments.segments.size());
  std::printf("end to end: %6.3f s  %7.1f MB/s   (target >= 100 MB/s)\n", total_s, mb / total_s);
  std::printf("peak RSS: %.1f MB (%.1f MB before reading) = %.2f x file size (target <= 3)\n",
              peak_rss_mb(), rss_before, peak_rss_mb() / mb);
  if (!std::getenv("FQCHECK_BENCH_KEEP")) std::filesystem::remove(path);
  return 0;
}
