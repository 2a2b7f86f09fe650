#pragma once
// Conditioning of recorded traces before measurement. Each step is a free function that
// returns its result and what it did; condition_trace runs them in order and collects a
// ConditioningReport for provenance. Choices (none are given by the thesis, whose traces were
// analog-computer paper records, nor by MIL-F-8785C):
//
// 1. Sampling (sampling_summary, find_gaps). dt_i = t_i+1 - t_i; the nominal interval is the
//    median dt. A gap is dt_i > gap_factor x median (default 3). Jitter = max |dt_i - median|
//    over non-gap intervals, relative to the median.
// 2. Resampling (resample_uniform): linear interpolation onto t_k = t_0 + k dt, dt = median
//    dt (or a requested dt), done when the relative jitter exceeds 1e-6 (or always when a dt is
//    requested). Linear interpolation's error for a sinusoid of frequency w is at most
//    (w dt)^2 / 8 of its amplitude: 2e-5 for the 1.4-rad/s Dutch roll at 100 Hz. Grid points
//    inside a gap (strictly between the two samples bounding it) are NaN: never interpolated
//    across. A maneuver window that touches a gap is therefore indeterminate (window_has_gap).
//    Budget: the grid size, span / dt + 1, is computed in floating point before anything is
//    allocated and refused (InputError, located at the trace's "source" metadata when it has
//    one) when the span is not finite, dt is not finite, not > 0 or subnormal, or the count
//    exceeds ConditioningOptions::max_samples (default 5e7 samples per channel, about 139 h
//    at 100 Hz; the same limit `fqcheck simulate` applies). A recorded file whose time stamps
//    jump (e.g. a last stamp of 1e12 s after 0.01-s steps) is bad input, not a reason to
//    allocate terabytes. A subnormal median dt is refused the same way even when no
//    resampling is needed (every later step divides by it).
// 3. Spike rejection (hampel_filter): a sample is a spike when it deviates from the median of
//    the 2k+1 samples centred on it (default k = 3) by more than n_sigma (default 3.5) x
//    1.4826 x MAD of that window AND by more than an absolute floor (default 0.05 in the
//    channel's unit: deg, deg/s, ft/s^2; below sensor resolution a deviation is not called a
//    spike, which also keeps quantised flat data untouched). Spikes are replaced by the
//    window median. A step edge is preserved (the median follows it); pulses shorter than
//    k + 1 samples are removed, so control channels are despiked with the same k but a
//    pulse of 1 s at >= 4 Hz is kept. NaN samples are skipped (not counted in windows).
// 4. Trim reference (remove_trim): the mean of each listed channel over a quiet window before
//    the first input is subtracted. Default channels: beta, p, r, ay, delta_a, delta_r,
//    delta_r_pilot, delta_r_sas; bank and heading are NOT trimmed (an initial bank is a
//    state, e.g. bank-and-release, not a bias; the large steps use changes from the initial
//    value, measurement-methods.md section 3 item 12). Default window: from the first sample
//    to 0.5 s before the first control activity (|control - its median over the first 1 s| >
//    0.25 deg), at most 10 s long; with no quiet data (< 0.5 s) nothing is removed and a note
//    says so.
// 5. Low-pass (lowpass_zero_phase): 2nd-order Butterworth (bilinear transform, pre-warped),
//    run forward then backward (zero phase, magnitude |H|^2 = 1/(1 + (f/fc)^4), i.e. -6 dB at
//    fc), with odd reflection padding of 3/(fc dt) samples and steady-state initial
//    conditions to suppress edge transients. Applied to the response channels (beta, p, r,
//    phi, psi, ay) only; control channels are not low-passed (their edges define the time
//    origin). NaN-separated runs are filtered separately; runs shorter than the padding are
//    left as they are (noted).
//    Cut-off: fc = cutoff_to_mode_ratio (M = 10) x the frequency of the fastest mode a
//    reading needs, f_fast = max(f_R, f_n), f_R = 1/(2 pi tau_R) the roll-mode corner,
//    f_n = omega_n / 2 pi the Dutch roll's:
//    * Error bound (derived from the response): the forward-backward filter is
//      H(s) = 1/(1 + (s/omega_c)^4) (the analogue prototype |H(j w)|^2 with j w -> s; the
//      bilinear design attenuates less below fc, tan(pi f dt)/tan(pi fc dt) <= f/fc). A mode
//      e^{s t} comes out as H(s) e^{s t}: the same mode, its complex amplitude changed by
//      |H(s) - 1| <= r^4 / (1 - r^4), r = |s|/omega_c = 1/M: 1e-4 in amplitude and 1e-4 rad
//      in phase at M = 10; the group delay is zero (zero phase). A first-order roll response
//      keeps its tau_R exactly (only its amplitude scales), a damped sinusoid its zeta and
//      omega_n.
//    * What limits M is the corner an input edge puts into the response (a slope change
//      Delta at the input): the filter rounds it by 0.35 Delta / omega_c at the edge,
//      decaying as e^{-omega_c |t| / sqrt 2}. For an ideal step or pulse into a first-order
//      roll response this moves tau_R (63.2 % rise from p at the input; 36.8 % decay from the
//      peak after the removal) by about +0.35/M (M >= 5): +3.5 % at 10 (+7 % at 5, +15 % at 3;
//      measured, tests/evaluation/test_conditioned_readings.cpp). M = 10 keeps it inside the 5 %
//      the readings are asked for; real inputs, ramped over 0.1-0.3 s, have rounder corners.
//    * tau_R: given, else estimated (estimate_roll_mode_time_constant_s: equation-error least
//      squares of the roll equation p-dot = L_p p + L_beta beta + L_r r + L_a delta_a +
//      L_dr delta_r + c in integral form, p(t) - p(t0) = L_p int p + ... + c t + d, over the
//      whole record; tau_R = -1/L_p, the roll-mode approximation; M also absorbs its error:
//      at 30 % the bound above is still 3e-4). Without an estimate,
//      fallback_roll_mode_time_constant_s (0.2 s: a fast roll mode) is assumed (noted).
//    * omega_n: the Dutch-roll frequency given, else estimated as the periodogram peak of
//      differenced sideslip, or yaw rate (estimate_oscillation_frequency_rad_s, works on a
//      20-s record); omega_n ~ omega_d is used (the difference, (1 - zeta^2)^-1/2, is inside
//      the margin for zeta < 0.5).
//    No filter on a channel whose noise does not call for one: sigma = the white-noise
//    estimate 1.4826 median|d4 x| / sqrt 70 (d4 = fourth difference; a smooth signal
//    contributes (omega dt)^4 of its amplitude), amplitude A = half the range between the
//    0.5 % and 99.5 % quantiles; filtered only when sigma > noise_to_signal_threshold
//    (1e-3) x A. Not applied when fc >= 0.4 x Nyquist (too little bandwidth: noted). The
//    report records fc, the modes and their sources, the reason (which mode set fc), and per
//    channel sigma, A, the decision and why. The conditioned trace's metadata carries
//    "lowpass_cutoff_hz" and "lowpass_channels" (comma-separated), so that a measurement can
//    tell that a trace was low-passed (measure/oscillation_ratio.hpp: pre-input value).
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fqcheck/core/trace.hpp"

namespace fqcheck::flighttest {

struct DataGap {
  double start_s = 0.0;  // last sample before the gap
  double end_s = 0.0;    // first sample after it
  double length_s() const noexcept { return end_s - start_s; }
};

struct SamplingSummary {
  std::size_t samples = 0;
  double median_dt_s = std::numeric_limits<double>::quiet_NaN();
  double min_dt_s = std::numeric_limits<double>::quiet_NaN();
  double max_dt_s = std::numeric_limits<double>::quiet_NaN();
  double relative_jitter = 0.0;  // max |dt - median| / median over non-gap intervals
  std::vector<DataGap> gaps;
};

// Needs >= 2 samples with increasing time; otherwise median_dt_s is NaN.
SamplingSummary sampling_summary(const std::vector<double>& time_s, double gap_factor = 3.0);

// True when [t0, t1] overlaps a gap (the gap's interior).
bool window_has_gap(const std::vector<DataGap>& gaps, double t0_s, double t1_s);

// Default resampling budget (ConditioningOptions::max_samples): samples per channel.
inline constexpr double kDefaultMaxResampledSamples = 5e7;

// Number of grid points t0 + k dt in [t0, t1] (floor(span / dt) + 1), computed in floating
// point and checked before any allocation: throws InputError (file = `source`, key "time")
// naming the sample count, the span, the spacing and the limit when the span or dt is not
// finite, dt is not > 0 or is subnormal, or the count exceeds max_samples. `input_samples` is
// only used in the message; `dt_label` says where dt came from ("median", "requested").
std::size_t resampled_sample_count(double t0_s, double t1_s, double dt_s, std::size_t input_samples,
                                   double max_samples, const std::string& source,
                                   const std::string& dt_label = "median");

// Linear interpolation of every channel onto t0 + k dt; NaN inside gaps. A dt_s that is not
// > 0 returns the trace unchanged; a grid beyond max_samples (see resampled_sample_count)
// throws InputError.
Trace resample_uniform(const Trace& trace, double dt_s, const std::vector<DataGap>& gaps,
                       double max_samples = kDefaultMaxResampledSamples);

struct SpikeReport {
  std::string channel;
  std::size_t replaced = 0;
  std::vector<double> times_s;  // the first 20 replaced samples
};
// Returns the number of samples replaced (and their times, first 20).
SpikeReport hampel_filter(std::vector<double>& values, const std::vector<double>& time_s,
                          std::size_t half_width = 3, double n_sigma = 3.5,
                          double min_deviation = 0.05);

struct ChannelBias {
  std::string channel;
  std::string unit;
  double bias = 0.0;
  std::size_t samples = 0;
};
struct TrimResult {
  Trace trace;
  double window_start_s = std::numeric_limits<double>::quiet_NaN();
  double window_end_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<ChannelBias> biases;
};
// Subtracts the mean over [t0, t1] (finite samples only) from each listed channel present.
TrimResult remove_trim(const Trace& trace, double t0_s, double t1_s,
                       const std::vector<std::string>& channel_names);
std::vector<std::string> default_trim_channels();

// The quiet window before the first control activity (see 4 above); nullopt when shorter
// than 0.5 s or when the trace has no control channel.
struct QuietWindow {
  double start_s;
  double end_s;
};
std::optional<QuietWindow> initial_quiet_window(const Trace& trace, double threshold_deg = 0.25,
                                                double max_length_s = 10.0);

// Zero-phase 2nd-order Butterworth low-pass of a uniformly sampled signal (see 5 above).
// Returns false (values untouched) when cutoff_hz >= 0.4 x Nyquist or the inputs are invalid.
bool lowpass_zero_phase(std::vector<double>& values, double dt_s, double cutoff_hz);

// Periodogram peak (600 frequencies in [max(f_min, 1.5 / T), f_max] Hz, parabolic
// refinement) of the first differences of the signal block-averaged to <= 5 Hz (differencing
// whitens steps and ramps so that the oscillation stands out), in rad/s; T = the record
// length. Needs 1.5 cycles of the peak frequency in the record (a 20-s record: down to
// 0.075 Hz, 0.47 rad/s); nullopt when the signal is flat, shorter than 1.5 / f_max, f_max
// is above the decimated Nyquist, or the peak lies on the band edge.
std::optional<double> estimate_oscillation_frequency_rad_s(const std::vector<double>& values,
                                                           double dt_s, double f_min_hz = 0.05,
                                                           double f_max_hz = 1.5);

// White-noise standard deviation of a uniformly sampled signal from its fourth differences
// (see 5 above): 1.4826 median |d4| / sqrt(70); NaN with fewer than 5 finite runs of 5.
double estimate_noise_sigma(const std::vector<double>& values);

// Roll-mode time constant tau_R = -1/L_p (s) from the roll equation fitted by equation-error
// least squares in integral form (see 5 above; trapezoidal integrals, which carry little of
// the sensors' noise, so that the regressors' noise does not bias L_p); regressors p and
// whichever of beta, r, delta_a, delta_r (canonical units) the trace has, over its longest
// run of finite samples. nullopt when p is missing, the fit is singular, L_p >= 0, or the
// standard error of L_p exceeds 25 % of |L_p| (not enough roll excitation).
std::optional<double> estimate_roll_mode_time_constant_s(const Trace& trace);

struct ConditioningOptions {
  double gap_factor = 3.0;
  std::optional<double> resample_dt_s;  // force this dt
  double jitter_tolerance = 1e-6;       // relative; above -> resample at median dt
  bool despike = true;
  std::size_t hampel_half_width = 3;
  double hampel_n_sigma = 3.5;
  double hampel_min_deviation = 0.05;  // in the channel's unit
  bool remove_trim = true;
  std::optional<QuietWindow> trim_window;  // default: initial_quiet_window
  std::vector<std::string> trim_channels = default_trim_channels();
  bool lowpass = true;
  std::optional<double> dutch_roll_frequency_rad_s;  // given; else estimated
  std::optional<double> roll_mode_time_constant_s;   // given; else estimated
  double fallback_roll_mode_time_constant_s = 0.2;   // no estimate: a fast roll mode
  double cutoff_to_mode_ratio = 10.0;                // M: fc = M x the fastest mode's frequency
  double noise_to_signal_threshold = 1e-3;           // filter a channel when sigma > this x A
  std::vector<std::string> lowpass_channels = {"beta", "p", "r", "phi", "psi", "ay"};
  // Resampling budget: the largest resampled grid (samples per channel) condition_trace
  // builds; beyond it the trace is refused with an InputError (see 2 above). Must be finite
  // and >= 2 (std::invalid_argument otherwise).
  double max_samples = kDefaultMaxResampledSamples;
};

// The low-pass decision for one response channel (see 5 above).
struct ChannelNoise {
  std::string channel;
  std::string unit;
  double noise_sigma = std::numeric_limits<double>::quiet_NaN();  // in the channel's unit
  double amplitude = std::numeric_limits<double>::quiet_NaN();    // half the 0.5-99.5 % range
  bool filtered = false;
  std::string reason;
};

struct ConditioningReport {
  SamplingSummary sampling;  // of the input
  bool resampled = false;
  double resampled_from_dt_s = std::numeric_limits<double>::quiet_NaN();  // median input dt
  double resampled_to_dt_s = std::numeric_limits<double>::quiet_NaN();
  std::string resampling_method;    // "linear interpolation, NaN inside gaps"
  std::vector<SpikeReport> spikes;  // channels with replacements only
  std::optional<QuietWindow> trim_window;
  std::vector<ChannelBias> biases;
  bool filtered = false;
  double filter_cutoff_hz = std::numeric_limits<double>::quiet_NaN();
  double dutch_roll_frequency_rad_s = std::numeric_limits<double>::quiet_NaN();
  std::string dutch_roll_frequency_source;  // "given", "estimated from beta", "none"
  double roll_mode_time_constant_s = std::numeric_limits<double>::quiet_NaN();
  std::string roll_mode_source;  // "given", "estimated (roll equation)", "assumed (fallback)"
  std::string cutoff_reason;     // which mode set fc, and the margin
  std::vector<ChannelNoise> channel_noise;  // every low-pass channel present
  std::string filter;                       // description
  std::vector<std::string> filtered_channels;
  std::vector<std::string> notes;
};

struct ConditionedTrace {
  Trace trace;
  ConditioningReport report;
};

// Resample (if needed) -> despike -> trim -> low-pass. A trace with < 2 samples or
// non-increasing time is returned unchanged with a note. Throws InputError (located at the
// trace's "source" metadata, key "time") when its time stamps are absurd: a resampled grid
// beyond options.max_samples, a non-finite span or a subnormal median dt (see 2 above);
// std::invalid_argument for invalid options (max_samples, resample_dt_s).
ConditionedTrace condition_trace(const Trace& trace, const ConditioningOptions& options = {});

}  // namespace fqcheck::flighttest
