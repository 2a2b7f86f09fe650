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
//  * Kind: one lobe -> pulse when its 50 %-to-50 % duration <= pulse_max_hold_s (2.5 s: the
//    thesis's roll-mode pulse is "1 or 2 sec", its steps are held for longer or to the end),
//    else step; two lobes of opposite sign -> doublet (magnitude = first lobe, signed); any
//    other shape -> unclassified (kind unset, reported).
//  * Both axes: activities are merged in time order; an activity that starts while another
//    is on is attached to it as a note (e.g. rudder coordination or augmentation) and is not
//    a separate maneuver.
//  * Bank-and-release (spiral, thesis Ch. III: "rolled to a bank angle of twenty degrees and
//    then the controls are released"): a quiet stretch (no activity on either axis) of at
//    least bank_release_min_quiet_s (8 s) whose first sample has |phi| >= 10 deg and |p| <=
//    2 deg/s (a steady bank when the controls are released). The release is the first sample
//    of the stretch (the record start when the record begins quiet and banked). The input
//    that ends right before it is the roll-in: it is listed in the release's notes and in
//    roll_in_inputs, not as a maneuver.
//  * Windows: a segment's analysis window runs from its activity start to the next activity
//    start (or the end of data). Its trim window is the quiet control data before it: [max(end
//    of the previous activity, start - 5.5 s), start - 0.5 s], NaN when shorter than 0.5 s.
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
  bool usable = true;
  std::string reason;  // why not usable
  std::vector<std::string> notes;
};

struct SegmentationOptions {
  double threshold_deg = 0.5;
  double baseline_window_s = 1.0;
  double merge_gap_s = 0.5;
  double pulse_max_hold_s = 2.5;
  double bank_release_min_quiet_s = 8.0;
  double bank_release_min_bank_deg = 10.0;
  double bank_release_max_roll_rate_deg_s = 2.0;
  double trim_length_s = 5.0;
  double trim_margin_s = 0.5;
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
// kind's axis is located inside [start_s, end_s] with the same rules (50 % times, lobes);
// kind and window come from the description. No input found (or, for a bank-and-release,
// controls not quiet) -> usable = false with the reason.
std::vector<Segment> segments_from_description(const Trace& trace,
                                               const std::vector<io::DescribedSegment>& described,
                                               const SegmentationOptions& options = {});

// One line per segment: id, kind, magnitude, time zero, input end, window, bank, status.
std::string segmentation_summary(const SegmentationResult& result);

// The segment as a ManeuverSpec relative to its time origin (start_s = 0 at time zero, hold_s
// from the lobes); for measurement code that expects simulated-maneuver timing.
ManeuverSpec to_maneuver_spec(const Segment& segment);

}  // namespace fqcheck::flighttest
