#!/usr/bin/env python3
"""Score fqcheck's readings on the recorded-data corpus (issue 11, Acceptance).

For every tests/data/recorded-corpus/*.truth.json (written by scripts/make-recorded-corpus.py)
this runs

    fqcheck analyze FILE.csv --describe FILE.toml --json WORK/FILE.json

and compares every scored reading with the truth of that file: the airplane's modes from the
eigenvalues of its state space (docs/recorded-corpus.md). Tolerances (the issue's flight-test
engineer's tolerances):

    dutch_roll_damping_ratio      zeta_d     10 %
    dutch_roll_natural_frequency  omega_nd    3 %
    roll_mode_time_constant       tau_R      10 %

Every reading fqcheck produces for these metrics is scored, on any segment it found (a roll-in
or recovery that fqcheck takes for an aileron pulse gives a tau_R reading like any other);
a planned maneuver of the truth for which no reading of a scored metric appears is "missing".
Each reading is classified

    ok        measured, within tolerance
    flagged   outside tolerance or indeterminate, and the output says so (rules below)
    silent    outside tolerance and nothing in the output warns: WRONG WITHOUT WARNING
    missing   expected but not produced (analysis error, maneuver not found or merged)

A reading outside tolerance counts as flagged when any of these holds (the rule that fired is
printed, so that every classification can be audited):

    indeterminate   status "indeterminate" (with its reason)
    cross-check     a cross_checks[] entry of the maneuver for the metric with outcome
                    "disagree" (docs/results-format.md); "not_comparable" is no warning (the
                    reading is unverified, not said to be wrong)
    flag            a non-empty flags[] / warnings[] list in the measurement or its provenance
    uncertainty     a stated uncertainty whose band contains the truth: a +- half width
                    (measurement "uncertainty" as a number or {plus_minus|half_width|value}, or
                    {low, high}), or a provenance parameter named *uncertainty* / *_plus_minus*
                    (half width in the metric's unit); a band that excludes the truth is no
                    warning
    note            a provenance or maneuver note with a warning word: unreliable, not reliable,
                    low confidence, poorly determined, questionable, suspect, caution, warning,
                    disagree, not trusted, untrusted, do not use
    grading         a verdict using the measurement with model_disagreement true or a
                    "within uncertainty" note (only when the run grades: not by default)

Other readings with a truth (spiral from the eigenvalue, p_osc/p_av as the noise-free MIL-F-8785C
definition) are listed for information, not scored: the issue sets them no tolerance.

Exit status: 0; 1 when --max-silent N is given and more than N readings are wrong without
warning (or when --max-missing M is given and more than M are missing); 2 on usage errors.
Standard library only (no numpy), so that CTest can run it with any python3 >= 3.8.
"""

import argparse
import glob
import json
import math
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCORED = {
    "dutch_roll_damping_ratio": ("zeta_d", 0.10, ("dutch_roll", "damping_ratio")),
    "dutch_roll_natural_frequency": ("omega_nd", 0.03, ("dutch_roll", "natural_frequency_rad_s")),
    "roll_mode_time_constant": ("tau_R", 0.10, ("roll", "time_constant_s")),
}
INFO = ("spiral_time_to_half", "spiral_time_to_double", "roll_rate_oscillation_ratio")
WARNING_WORDS = ("unreliable", "not reliable", "low confidence", "poorly determined",
                 "questionable", "suspect", "caution", "warning", "disagree", "not trusted",
                 "untrusted", "do not use")
KIND_FAMILY = {"rudder-doublet": "rudder", "rudder-pulse": "rudder", "rudder-step": "rudder",
               "aileron-pulse": "aileron", "aileron-step": "aileron",
               "aileron-doublet": "aileron", "bank-release": "bank"}
TABLE_ROW = re.compile(r"^(\S+)\s+((?:rudder|aileron)-(?:step|pulse|doublet)|bank-release|"
                       r"unclassified\S*)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)-(\S+)\s+(\S+)\s+(.*)$")


def num(x):
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def segment_table(stdout):
    """Absolute times of the segments from analyze's summary table: id -> (kind, t0_s)."""
    rows = {}
    for line in stdout.splitlines():
        m = TABLE_ROW.match(line.strip())
        if m:
            rows[m.group(1)] = (m.group(2), num(m.group(4)))
    return rows


def absolute_origin(maneuver, table):
    """The maneuver's time origin in the file's time base: from the JSON when it says (any
    object of the maneuver holding 'time_origin_s' beside a key naming the record/file), else
    from the summary table printed by analyze."""
    for key, val in maneuver.items():
        if isinstance(val, dict) and any(w in key for w in ("segment", "record", "absolute")):
            for k in ("time_origin_s", "origin_s", "t0_s"):
                if num(val.get(k)) is not None:
                    return num(val.get(k))
    mid = maneuver.get("id", "")
    for cand in (mid, mid[len("segment_"):] if mid.startswith("segment_") else None):
        if cand and cand in table:
            return table[cand][1]
    return None


def match_truth(kind, t0, truth_maneuvers, used):
    fam = KIND_FAMILY.get(kind)
    best, best_d = None, None
    for tm in truth_maneuvers:
        if KIND_FAMILY.get(tm["kind"]) != fam or t0 is None:
            continue
        lo = tm.get("input_start_s", tm["start_s"]) - 2.0
        hi = tm.get("input_end_s", tm.get("release_s", tm["start_s"])) + 2.0
        if lo <= t0 <= hi:
            d = abs(t0 - tm.get("input_start_s", tm["start_s"]))
            if best is None or d < best_d:
                best, best_d = tm, d
    if best is not None:
        used.add(best["id"])
    return best


def half_widths(meas):
    """Stated +- half widths or bands of a measurement: [(kind, lo, hi)] in the value's unit."""
    out = []
    v = num(meas.get("value"))
    u = meas.get("uncertainty")
    if isinstance(u, (int, float)) and num(u) is not None and v is not None:
        out.append((v - abs(u), v + abs(u)))
    elif isinstance(u, dict):
        lo, hi = num(u.get("low")), num(u.get("high"))
        if lo is not None and hi is not None:
            out.append((lo, hi))
        for k in ("plus_minus", "half_width", "value", "bound"):
            w = num(u.get(k))
            if w is not None and v is not None:
                out.append((v - abs(w), v + abs(w)))
    for k in ("value_low", "low"):
        lo, hi = num(meas.get(k)), num(meas.get(k.replace("low", "high")))
        if lo is not None and hi is not None:
            out.append((lo, hi))
    prov = meas.get("provenance", {})
    for p in prov.get("parameters", []):
        name = p.get("name", "")
        w = num(p.get("value"))
        if w is None or v is None:
            continue
        if ("uncertainty" in name or name.endswith("_plus_minus")) and "fraction" not in name:
            out.append((v - abs(w), v + abs(w)))
    return out


def warnings_for(meas, maneuver, verdicts, truth_value):
    rules = []
    if meas.get("status") != "measured":
        rules.append("indeterminate: " + (meas.get("reason") or "")[:80])
    for cc in maneuver.get("cross_checks", []) or []:
        if cc.get("metric") == meas.get("metric") and cc.get("outcome") == "disagree":
            rules.append(f"cross-check {cc.get('outcome')} (model {cc.get('model')})")
    prov = meas.get("provenance", {})
    for holder in (meas, prov):
        for k in ("flags", "warnings"):
            if holder.get(k):
                rules.append(f"{k}: {json.dumps(holder[k])[:80]}")
    for lo, hi in half_widths(meas):
        if lo <= truth_value <= hi:
            rules.append(f"uncertainty band [{lo:.4g}, {hi:.4g}] contains the truth")
            break
    notes = list(prov.get("notes", []) or []) + [maneuver.get("note", "") or ""]
    for n in notes:
        low = n.lower()
        if any(w in low for w in WARNING_WORDS):
            rules.append("note: " + n[:100])
            break
    for vd in verdicts:
        if meas.get("id") in (vd.get("measurement_ids") or []):
            if vd.get("model_disagreement"):
                rules.append(f"verdict {vd.get('requirement_id')}: model disagrees")
            if any("within uncertainty" in (x or "").lower() or "within the uncertainty"
                   in (x or "").lower() for x in vd.get("notes", []) or []):
                rules.append(f"verdict {vd.get('requirement_id')}: within uncertainty")
    return rules


def configurations(doc):
    for c in doc.get("cases", []):
        for cond in c.get("conditions", []):
            for cf in cond.get("configurations", []):
                yield cf


def score_file(truth_path, fqcheck, work, extra_args):
    with open(truth_path) as f:
        truth = json.load(f)
    corpus = os.path.dirname(truth_path)
    csv = os.path.join(corpus, truth["file"])
    desc = os.path.join(corpus, truth["description"])
    stem = os.path.splitext(truth["file"])[0]
    out_json = os.path.join(work, stem + ".json")
    if os.path.exists(out_json):
        os.remove(out_json)
    cmd = [fqcheck, "analyze", csv, "--describe", desc, "--json", out_json] + extra_args
    proc = subprocess.run(cmd, capture_output=True, text=True)
    rows, info = [], []
    modes = truth["modes"]
    expected = []  # (truth maneuver id, metric)
    for tm in truth["maneuvers"]:
        for metric in tm.get("readings", {}):
            if metric in SCORED:
                expected.append((tm, metric))
    base = {"file": stem, "airplane": truth["airplane"], "condition": truth["condition"]}
    if proc.returncode not in (0, 1) or not os.path.exists(out_json):
        err = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        for tm, metric in expected:
            rows.append(dict(base, segment="-", t0=None, planned=tm["id"], metric=metric,
                             truth=None, value=None, err=None, cls="missing",
                             why=f"analyze exit {proc.returncode}: {err[:120]}"))
        return rows, info, proc
    with open(out_json) as f:
        doc = json.load(f)
    table = segment_table(proc.stdout)
    seen = set()
    used = set()
    for cf in configurations(doc):
        verdicts = cf.get("verdicts", [])
        for man in cf.get("maneuvers", []):
            t0 = absolute_origin(man, table)
            tm = match_truth(man.get("kind", ""), t0, truth["maneuvers"], used)
            planned = tm["id"] + " " + tm["kind"] if tm else "(unplanned segment)"
            for meas in man.get("measurements", []):
                metric = meas.get("metric")
                if metric in SCORED:
                    _, tol, path = SCORED[metric]
                    tv = modes[path[0]][path[1]]
                    v = num(meas.get("value")) if meas.get("status") == "measured" else None
                    err = (v / tv - 1.0) if v is not None else None
                    if err is not None and abs(err) <= tol:
                        cls, why = "ok", ""
                    else:
                        rules = warnings_for(meas, man, verdicts, tv)
                        cls = "flagged" if rules else "silent"
                        why = "; ".join(rules) if rules else "no warning in the output"
                    rows.append(dict(base, segment=man.get("id"), kind=man.get("kind"), t0=t0,
                                     planned=planned, metric=metric, truth=tv, value=v,
                                     err=err, cls=cls, why=why))
                    if tm:
                        seen.add((tm["id"], metric))
                elif metric in INFO and tm:
                    ref = None
                    if metric in tm.get("readings", {}):
                        ref = tm["readings"][metric]["truth"]
                    elif metric in tm.get("noise_free_readings", {}):
                        ref = tm["noise_free_readings"][metric]["value"]
                    if ref is not None:
                        v = num(meas.get("value"))
                        txt = meas.get("value_text") or ""
                        info.append(dict(base, segment=man.get("id"), planned=planned,
                                         metric=metric, truth=ref, value=v,
                                         text=txt if v is None else "",
                                         status=meas.get("status")))
    for tm, metric in expected:
        if (tm["id"], metric) not in seen:
            rows.append(dict(base, segment="-", t0=None, planned=tm["id"] + " " + tm["kind"],
                             metric=metric, truth=modes[SCORED[metric][2][0]][
                                 SCORED[metric][2][1]], value=None, err=None, cls="missing",
                             why="no segment of fqcheck's matches this maneuver"))
    return rows, info, proc


def fmtv(x, nd=4):
    return "-" if x is None else f"{x:.{nd}g}"


def main():
    ap = argparse.ArgumentParser(description="score fqcheck analyze on the recorded corpus")
    ap.add_argument("--fqcheck", default=os.path.join(ROOT, "build", "fqcheck"),
                    help="fqcheck binary (default build/fqcheck)")
    ap.add_argument("--corpus", default=os.path.join(ROOT, "tests", "data", "recorded-corpus"))
    ap.add_argument("--work", default=None, help="directory for the JSON results "
                    "(default: a 'score' folder beside the binary)")
    ap.add_argument("--max-silent", type=int, default=None,
                    help="exit 1 when more than N readings are wrong without warning")
    ap.add_argument("--max-missing", type=int, default=None,
                    help="exit 1 when more than N expected readings are missing")
    ap.add_argument("--json-summary", default=None, help="write every row as JSON here")
    ap.add_argument("--analyze-arg", action="append", default=[],
                    help="extra argument for fqcheck analyze (repeatable)")
    ap.add_argument("--quiet", action="store_true", help="totals only")
    args = ap.parse_args()
    if not os.access(args.fqcheck, os.X_OK):
        print(f"score-recorded-corpus: no executable fqcheck at {args.fqcheck}", file=sys.stderr)
        return 2
    truths = sorted(glob.glob(os.path.join(args.corpus, "*.truth.json")))
    if not truths:
        print(f"score-recorded-corpus: no *.truth.json in {args.corpus}", file=sys.stderr)
        return 2
    work = args.work or os.path.join(os.path.dirname(os.path.abspath(args.fqcheck)),
                                     "recorded-corpus-score")
    os.makedirs(work, exist_ok=True)
    all_rows, all_info = [], []
    for tp in truths:
        rows, info, proc = score_file(tp, args.fqcheck, work, args.analyze_arg)
        all_rows += rows
        all_info += info
    if not args.quiet:
        hdr = (f"{'file':34} {'segment':12} {'t0_s':>7} {'planned':22} {'reading':8} "
               f"{'truth':>8} {'fqcheck':>8} {'err%':>7}  class    why")
        print(hdr)
        print("-" * len(hdr))
        for r in all_rows:
            sym = SCORED[r["metric"]][0]
            e = "-" if r["err"] is None else f"{100 * r['err']:+.1f}"
            t0 = "-" if r.get("t0") is None else f"{r['t0']:.2f}"
            print(f"{r['file'][:34]:34} {str(r['segment'])[:12]:12} {t0:>7} "
                  f"{r['planned'][:22]:22} {sym:8} {fmtv(r['truth']):>8} "
                  f"{fmtv(r['value']):>8} {e:>7}  {r['cls']:8} {r['why']}")
        if all_info:
            print("\nfor information (not scored: no tolerance set):")
            for r in all_info:
                val = fmtv(r["value"]) if r["value"] is not None else (r["text"] or "-")
                print(f"  {r['file'][:34]:34} {str(r['segment'])[:12]:12} {r['metric']:28} "
                      f"truth {fmtv(r['truth'])} fqcheck {val} ({r['status']})")
    counts = {c: sum(1 for r in all_rows if r["cls"] == c)
              for c in ("ok", "flagged", "silent", "missing")}
    total = len(all_rows)
    print(f"\nrecorded corpus: {total} readings: {counts['ok']} within tolerance, "
          f"{counts['flagged']} outside tolerance but flagged, {counts['silent']} wrong without "
          f"warning, {counts['missing']} missing")
    for label, sel in (("planned maneuvers", lambda r: not r["planned"].startswith("(")),
                       ("unplanned segments", lambda r: r["planned"].startswith("("))):
        c = {k: sum(1 for r in all_rows if sel(r) and r["cls"] == k) for k in counts}
        print(f"  on {label}: {sum(c.values())} readings: ok {c['ok']}, flagged "
              f"{c['flagged']}, silent {c['silent']}, missing {c['missing']}")
    per = {}
    for r in all_rows:
        per.setdefault(r["metric"], {"ok": 0, "flagged": 0, "silent": 0, "missing": 0})
        per[r["metric"]][r["cls"]] += 1
    for m, c in per.items():
        print(f"  {SCORED[m][0]:8} ({SCORED[m][1] * 100:.0f} %): ok {c['ok']}, flagged "
              f"{c['flagged']}, silent {c['silent']}, missing {c['missing']}")
    if args.json_summary:
        with open(args.json_summary, "w") as f:
            json.dump({"counts": counts, "rows": all_rows, "info": all_info}, f, indent=1)
    rc = 0
    if args.max_silent is not None and counts["silent"] > args.max_silent:
        print(f"FAIL: {counts['silent']} readings wrong without warning > --max-silent "
              f"{args.max_silent}")
        rc = 1
    if args.max_missing is not None and counts["missing"] > args.max_missing:
        print(f"FAIL: {counts['missing']} readings missing > --max-missing {args.max_missing}")
        rc = 1
    return rc


if __name__ == "__main__":
    sys.exit(main())
