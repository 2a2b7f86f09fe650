#pragma once
// Segmentation of a recorded trace into maneuvers: where each control input starts and ends,
// what kind it is, and which stretch of data belongs to it.
//
// Control signals (deg): aileron = delta_a; pilot rudder = delta_r_pilot, else delta_r -
// delta_r_sas, else delta_r (with a note: augmentation motion then looks like pilot input).
//
// Rules (all thresholds in SegmentationOptions; none is given by the thesis or 8785C):
//  * Activity: |u - baseline| > threshold_deg (0.5 deg). The baseline is the median of u over
//    the first baseline_window_s (1 s) of the record, then over the first second of each quiet
//    stretch. An activity ends when u stays within the threshold for merge_gap_s (0.5 s);
//    shorter returns (the zero crossing of a doublet) do not end it. An activity still on at
//    the end of the record is "held to the end".
//  * Lobes: maximal same-sign runs of d = u - baseline with |d| > threshold. The commanded
//    level of a lobe is the median of d over its samples with |d| >= half its peak (the
//    plateau of a ramped or overshooting input).
//  * Time zero, MIL-F-8785C [C-p81] ("t_n beta" definition; measurement-methods.md section 2):
//    for a step or doublet the instant the control passes 50 % of the commanded amplitude
//    (linear interpolation between samples), for a pulse the middle of the pulse (midway
//    between its 50 % rise and 50 % fall). input_start_s is always the 50 % rise,
//    input_end_s the 50 % fall of the last lobe (the removal), or the last sample when held.
//  * Kind: two lobes of opposite sign -> doublet (magnitude = first lobe, signed); one lobe
//    held to the end of the record -> step; one lobe removed, with hold T = 50 %-to-50 %
//    duration -> step or pulse by three criteria, each a ratio r to its threshold; step when
//    any r > 1, else pulse:
//      - hold:  r = T / pulse_max_hold_s (2.5 s; the thesis's roll-mode pulse is "1 or 2
//        sec", its steps are held longer or to a 90-deg bank change);
//      - bank (aileron only): r = |phi(T_fall) - phi(T_rise)| / step_min_bank_change_deg
//        (30 deg). A pulse leaves the bank where the roll mode takes it in the pulse
//        duration: for the first-order roll mode p = p_ss (1 - e^{-t/tau_R}) the bank change
//        during the hold is p_ss (T - tau_R (1 - e^{-T/tau_R})), a few degrees for the small,
//        short pulse of the roll-mode test. An input held until the bank has changed by 30
//        deg (the smallest roll-performance bank change of 8785C 3.3.4, Tables IXa-IXf, and
//        the thesis's K = phi(2 s) / 30 deg) has done what a roll-performance step is flown
//        for;
//      - steady roll rate (aileron only): r = (T / tau_fit) / steady_roll_rate_time_constants
//        (3). tau_fit: least-squares fit of p(t) = p_pre + A (1 - e^{-(t - T_rise)/tau}) to
//        the roll rate over the hold, p_pre = p at the activity start (A linear, tau by a
//        log-spaced grid of 0.02-50 s and golden-section refinement; the first-order
//        response to a ramped input extrapolates to p_pre at the 50 % instant within
//        (2 tau / T_ramp) sinh(T_ramp / 2 tau) - 1: 0.8 % for a 0.2-s ramp, tau 0.46 s).
//        T > 3 tau: p within 5 % of its steady value (1 - e^{-3} = 0.95), the step response
//        has developed. So a 2-s input on an airplane with tau_R < 0.67 s is a step (the
//        thesis's 1-2-s pulses were for tau_R ~ 1.1 s). The fit sees the Dutch roll in p as
//        well (tau within 5 % in the tests, with a Dutch roll of 1.5-3 % of p_ss in p);
//        with T < 2 tau it sees only the start of the rise and tau is poorly determined (the
//        criterion then still reads "not steady").
//    The bank and steady criteria need phi and p: without them, with fewer than 5 samples in
//    the hold, or with |A| < 0.5 deg/s (no roll response), the criterion is skipped (note).
//    A rudder input is decided by the hold alone (its roll response is the Dutch roll's).
//    Margin: classification_margin = max(r, 1/r) of the deciding criterion (largest r); a
//    close call when it is below close_call_factor (1.2: within 20 % of the threshold, as a
//    factor): close_call = true and a note with every criterion's value and threshold.
//  * Unclassified: any other shape (three or more lobes), or no lobe level -> kind unset,
//    usable = false, reason with the lobes and times; the segment is kept (reported, with
//    every reading indeterminate downstream), never dropped.
//  * Both axes: activities are merged in time order; an activity that starts while another
//    is on is attached to it as a note (e.g. rudder coordination or augmentation) and is not
//    a separate maneuver.
//  * Bank-and-release (spiral, thesis Ch. III: "rolled to a bank angle of twenty degrees and
//    then the controls are released"): a quiet stretch (no activity on either axis) of at
//    least bank_release_min_quiet_s (8 s) with the bank established: |phi| >= 10 deg at its
//    first sample or bank_release_settle_s (2 s, a few roll-mode time constants) later,
//    whatever the roll rate at the first sample. A release with |p| > 2 deg/s there (a
//    roll-in with residual roll rate: the bank keeps changing by about p tau_R while the roll
//    mode subsides) is noted; the spiral fit carries the roll subsidence. The release is the
//    first sample of the stretch (the record start when the record begins quiet and banked).
//    The input that ends right before it is the roll-in (release notes, roll_in_inputs); a
//    classified roll-in (a step, pulse or rudder doublet in its own right, e.g. a rudder
//    doublet that leaves the bank to the spiral) stays a maneuver too, with a note; an
//    aileron doublet (the usual roll-in: roll, then stop the roll) or an unclassified input
//    (a roll-in with corrections) is not a maneuver. A banked quiet stretch of
//    at least half the minimum that is too short is noted in the result's notes.
//  * Windows: a segment's analysis window runs from its activity start to the next activity
//    start (or the end of data). Its trim window is the quiet control data before it: [max(end
//    of the previous activity, start - 5.5 s), start - 0.5 s]. When that is shorter than
//    trim_min_length_s (0.5 s) what there is is used: [earliest quiet sample, last sample
//    before the activity], with a note. No sample before the activity (the record starts
//    inside the input): trim NaN, usable = false ("no pre-input data").
//  * Described windows ([[segments]], segments_from_description): the baseline is found
//    inside the window, not taken from its first second: b0 = median of the first
//    described_probe_s (0.2 s, at least 3 samples); the onset = first sample beyond the
//    threshold from b0; the baseline = median of the quiet data before the onset (without
//    the last trim_margin_s when enough remains). Then, in this order:
//      - a window that starts inside an input found on the whole record (one that began at
//        or before the window's first sample and is removed later) takes that input and its
//        baseline from before the window (note); no data before it: "no pre-input data";
//      - a window whose first 0.2 s are not quiet, or differ from the quiet 0.5 s just
//        before the window by more than the threshold: baseline and trim from those 0.5 s
//        (note);
//      - a window whose first 0.2 s are not quiet with no quiet data just before it: the
//        quiet samples at its start before the control first moves (at least 2; 1 at the
//        record's start, taken as trim as segment_maneuvers does), with a note; fewer:
//        refused ("no pre-input data").
//    Close calls are not noted (close_call false): the description names the kind.
//  * Gaps (conditioning.hpp): a segment whose window overlaps a data gap, or whose control
//    channel has NaN samples inside the input, is not usable (usable = false, reason).
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "fqcheck/core/maneuver.hpp"
#include "fqcheck/core/trace.hpp"
#include "fqcheck/flighttest/conditioning.hpp"
#include "fqcheck/io/trace_description.hpp"

namespace fqcheck::flighttest {

struct InputLobe {
  double level_deg = 0.0;  // signed commanded deviation from the baseline
  double rise_50_s = 0.0;  // 50 % crossing into the lobe
  double fall_50_s = 0.0;  // 50 % crossing out of it (last sample when held)
};

struct Segment {
  std::string id;                    // "1", "2", ... in time order
  std::optional<ManeuverKind> kind;  // unset = unclassified input
  ControlAxis axis = ControlAxis::none;
  std::string control_channel;  // "delta_a", "delta_r_pilot", "delta_r - delta_r_sas"
  double magnitude_deg = std::numeric_limits<double>::quiet_NaN();  // signed; NaN for release
  double baseline_deg = std::numeric_limits<double>::quiet_NaN();   // control trim
  std::vector<InputLobe> lobes;
  double activity_start_s = std::numeric_limits<double>::quiet_NaN();  // first sample > threshold
  double input_start_s = std::numeric_limits<double>::quiet_NaN();     // 50 % rise
  double input_end_s = std::numeric_limits<double>::quiet_NaN();       // 50 % fall / last sample
  bool held_to_end = false;
  double time_origin_s = std::numeric_limits<double>::quiet_NaN();  // 8785C time zero
  double window_end_s = std::numeric_limits<double>::quiet_NaN();   // next input / end of data
  double trim_start_s = std::numeric_limits<double>::quiet_NaN();
  double trim_end_s = std::numeric_limits<double>::quiet_NaN();
  double initial_bank_deg = std::numeric_limits<double>::quiet_NaN();  // phi at input start
  // Step vs pulse (one removed lobe): the criteria's values (NaN when not evaluated).
  double hold_s = std::numeric_limits<double>::quiet_NaN();                       // 50 % to 50 %
  double bank_change_during_hold_deg = std::numeric_limits<double>::quiet_NaN();  // |dphi|
  double roll_time_constant_fit_s = std::numeric_limits<double>::quiet_NaN();     // tau_fit
  // max(r, 1/r) of the deciding criterion; NaN for kinds not decided by a threshold.
  double classification_margin = std::numeric_limits<double>::quiet_NaN();
  bool close_call = false;  // classification_margin < close_call_factor (noted)
  bool usable = true;
  std::string reason;  // why not usable
  std::vector<std::string> notes;
};

struct SegmentationOptions {
  double threshold_deg = 0.5;
  double baseline_window_s = 1.0;
  double merge_gap_s = 0.5;
  double pulse_max_hold_s = 2.5;
  double step_min_bank_change_deg = 30.0;
  double steady_roll_rate_time_constants = 3.0;
  double close_call_factor = 1.2;
  double bank_release_min_quiet_s = 8.0;
  double bank_release_min_bank_deg = 10.0;
  double bank_release_settle_s = 2.0;
  double bank_release_max_roll_rate_deg_s = 2.0;  // above it: released with residual p (note)
  double trim_length_s = 5.0;
  double trim_margin_s = 0.5;
  double trim_min_length_s = 0.5;  // shorter: what there is, with a note
  double described_probe_s = 0.2;
  std::vector<DataGap> gaps;  // from ConditioningReport::sampling.gaps
};

struct SegmentationResult {
  std::vector<Segment> segments;        // maneuvers in time order
  std::vector<Segment> roll_in_inputs;  // inputs that set up a bank-and-release
  std::vector<std::string> notes;
};

// Never throws on bad data: a trace without control channels, with < 2 samples or with a
// non-increasing time base gives no segments and a note.
SegmentationResult segment_maneuvers(const Trace& trace, const SegmentationOptions& options = {});

// Segments for maneuvers named in a trace description ([[segments]]): the input of the named
// kind's axis is located inside [start_s, end_s] with the same rules (50 % times, lobes),
// from the window's own trim baseline (see "Described windows" above); kind and window come
// from the description (a different kind in the data is noted). No input found, no pre-input
// data (or, for a bank-and-release, controls not quiet) -> usable = false with the reason.
std::vector<Segment> segments_from_description(const Trace& trace,
                                               const std::vector<io::DescribedSegment>& described,
                                               const SegmentationOptions& options = {});

// One line per segment: id, kind, magnitude, time zero, input end, window, bank, status;
// then the segment's notes, the roll-in inputs and the result's notes.
std::string segmentation_summary(const SegmentationResult& result);

// The segment as a ManeuverSpec relative to its time origin (start_s = 0 at time zero, hold_s
// from the lobes); for measurement code that expects simulated-maneuver timing.
ManeuverSpec to_maneuver_spec(const Segment& segment);

}  // namespace fqcheck::flighttest
