#!/usr/bin/python3
"""Generate the recorded-data test corpus tests/data/recorded-corpus/ (issue 11, Acceptance).

Each corpus file is a flight-test-style recording of one published airplane's bare-airframe
lateral-directional response, simulated here INDEPENDENTLY of fqcheck (nothing of fqcheck is
run or imported): the state space is built in this script from the derivatives of the case files
tests/data/airplanes/*.toml (which cite table and page of NASA CR-2144 / CR-96008), integrated
by exact zero-order-hold discretisation, sampled on a jittered recorder clock with dropped
frames, and corrupted by sensor noise, constant biases and (two files) light turbulence.

Equations (small perturbations, level flight, primed dimensional derivatives, per rad; states
beta, p, r, phi in rad and rad/s; controls delta_a, delta_r in rad; U0 in ft/s, g in ft/s^2):

  beta' = (Y_beta beta + Y_p p + Y_r r + Y_da da + Y_dr dr) / U0  + k_p p - k_r r
          + g cos(theta0) / U0 phi
  p'    = L'_beta beta + L'_p p + L'_r r + L'_da da + L'_dr dr
  r'    = N'_beta beta + N'_p p + N'_r r + N'_da da + N'_dr dr
  phi'  = p + tan(theta0) r
  a_y   = Y_beta beta + Y_p p + Y_r r + Y_da da + Y_dr dr          (specific force at the c.g.)

  stability axes: k_p = 0,            k_r = 1,            theta0 = gamma0
  body axes:      k_p = sin(alpha0),  k_r = cos(alpha0),  theta0 = alpha0 + gamma0
  (docs/case-format.md "Derivatives"; CR-2144 Appendix A body-axis side equation.)

Turbulence: a Dryden lateral gust v_g (ft/s), H_v(s) = sigma_v sqrt(L_v/(pi U0))
(1 + sqrt(3) L_v/U0 s) / (1 + L_v/U0 s)^2 (MIL-F-8785C 3.7.2), driven by white noise and scaled
to the stated RMS; it acts as an aerodynamic sideslip beta_g = v_g / U0 on the beta, p, r
equations (the beta column of the aerodynamic derivatives) and is seen by the sideslip vane.

Discretisation: x[k+1] = Phi x[k] + Gamma u[k] with [Phi Gamma; 0 I] = expm([A B; 0 0] h),
expm by scaling and squaring with a diagonal (6,6) Pade approximant (written here; numpy only),
checked against the eigen-decomposition V exp(Lambda h) V^-1 at start-up. h = 1 ms; the recorder
samples are linear interpolations of the 1-ms states at the jittered sampling instants (error
below (omega h)^2/8 ~ 1e-6 of the amplitude).

Truth (one JSON per file): the eigenvalues of A and the modes they define (Dutch roll zeta_d,
omega_nd; roll tau_R = -1/lambda_R; spiral), checked against the modes the source publishes
(tests/data/airplanes/published_modes.toml, 2 %); per maneuver the readings to score and, where
the definition is the reading (MIL-F-8785C p_osc/p_av), its noise-free value computed here from
the noise-free simulated roll rate.

Usage: scripts/make-recorded-corpus.py [--out DIR] [--noise-free DIR] [--check]
  --out DIR         corpus directory (default tests/data/recorded-corpus)
  --noise-free DIR  also write the noise-free twins (same inputs and layout; no noise, bias,
                    turbulence, jitter or dropped frames) into DIR
  --check           regenerate into a temporary directory and compare with --out (exit 1 when
                    a file differs)
Needs python3 (>= 3.11, tomllib) and numpy (Debian python3-numpy). Deterministic: fixed seeds.
"""

import argparse
import filecmp
import json
import math
import os
import sys
import tempfile
import tomllib

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
AIRPLANES = os.path.join(ROOT, "tests", "data", "airplanes")
DEG = math.pi / 180.0
H_FINE = 0.001  # s, integration step (exact ZOH)
G0 = 32.174  # ft/s^2 per g (only for accelerometers recorded in g)

# ----------------------------------------------------------------------------------------------
# Matrix exponential (scaling and squaring, diagonal Pade (6,6))


def expm(m):
    m = np.asarray(m, dtype=float)
    n = m.shape[0]
    norm = np.linalg.norm(m, 1)
    s = max(0, int(math.ceil(math.log2(norm / 0.5))) if norm > 0.5 else 0)
    a = m / (2.0**s)
    q = 6
    c = 1.0
    x = np.eye(n)
    num = np.eye(n)
    den = np.eye(n)
    for k in range(1, q + 1):
        c = c * (q - k + 1) / (k * (2 * q - k + 1))
        x = a @ x
        num = num + c * x
        den = den + ((-1) ** k) * c * x
    e = np.linalg.solve(den, num)
    for _ in range(s):
        e = e @ e
    return e


def zoh(a, b, h):
    n, m = a.shape[0], b.shape[1]
    aug = np.zeros((n + m, n + m))
    aug[:n, :n] = a
    aug[:n, n:] = b
    e = expm(aug * h)
    return e[:n, :n], e[:n, n:]


def expm_eig(m):
    w, v = np.linalg.eig(m)
    return np.real(v @ np.diag(np.exp(w)) @ np.linalg.inv(v))


# ----------------------------------------------------------------------------------------------
# State space from a case file condition (independent implementation of docs/case-format.md)


def load_condition(case_file, condition_id):
    with open(os.path.join(AIRPLANES, case_file), "rb") as f:
        doc = tomllib.load(f)
    for c in doc["condition"]:
        if c["id"] == condition_id:
            return doc["aircraft"], c
    raise SystemExit(f"{case_file}: no condition {condition_id}")


def state_space(condition, control_override=None):
    d = dict(condition["derivatives"])
    if d.get("form") != "dimensional" or not d.get("primed", True):
        raise SystemExit("only primed dimensional derivatives are implemented here")
    if d.get("unit", "per_rad") != "per_rad":
        raise SystemExit("only per_rad derivatives are implemented here")
    if any(k.endswith("betadot") and d[k] != 0.0 for k in d):
        raise SystemExit("beta-dot derivatives are not implemented here")
    if d.get("side_force", "acceleration") != "acceleration":
        raise SystemExit("side_force = over_airspeed is not implemented here")
    if control_override:
        d.update(control_override)
    u0 = condition["true_airspeed_ft_s"]
    g = condition.get("gravity_ft_s2", 32.17)
    gamma0 = condition.get("flight_path_angle_deg", 0.0) * DEG
    alpha0 = condition.get("trim_alpha_deg", 0.0) * DEG
    if d.get("axes", "stability") == "body":
        kp, kr, theta0 = math.sin(alpha0), math.cos(alpha0), alpha0 + gamma0
    else:
        kp, kr, theta0 = 0.0, 1.0, gamma0
    a = np.array([
        [d["Y_beta"] / u0, d["Y_p"] / u0 + kp, d["Y_r"] / u0 - kr, g * math.cos(theta0) / u0],
        [d["L_beta"], d["L_p"], d["L_r"], 0.0],
        [d["N_beta"], d["N_p"], d["N_r"], 0.0],
        [0.0, 1.0, math.tan(theta0), 0.0],
    ])
    b = np.array([
        [d["Y_da"] / u0, d["Y_dr"] / u0],
        [d["L_da"], d["L_dr"]],
        [d["N_da"], d["N_dr"]],
        [0.0, 0.0],
    ])
    c_ay = np.array([d["Y_beta"], d["Y_p"], d["Y_r"], 0.0])
    d_ay = np.array([d["Y_da"], d["Y_dr"]])
    gust = np.array([a[0, 0], a[1, 0], a[2, 0], 0.0])  # per rad of beta_g
    return a, b, c_ay, d_ay, gust, u0


def modes(a):
    lam = np.linalg.eigvals(a)
    cplx = [l for l in lam if abs(l.imag) > 1e-9]
    real = sorted([l.real for l in lam if abs(l.imag) <= 1e-9])
    if len(cplx) != 2 or len(real) != 2:
        raise SystemExit(f"unexpected eigenstructure {lam}")
    dr = cplx[0] if cplx[0].imag > 0 else cplx[1]
    wn = abs(dr)
    zeta = -dr.real / wn
    roll, spiral = real[0], real[1]  # roll = the fast (most negative) real root
    out = {
        "eigenvalues": [{"re": float(l.real), "im": float(l.imag)} for l in sorted(lam, key=abs)],
        "dutch_roll": {
            "eigenvalue_re_per_s": float(dr.real),
            "eigenvalue_im_rad_s": float(dr.imag),
            "damping_ratio": float(zeta),
            "natural_frequency_rad_s": float(wn),
            "damped_frequency_rad_s": float(dr.imag),
            "period_s": float(2 * math.pi / dr.imag),
        },
        "roll": {"root_per_s": float(roll), "time_constant_s": float(-1.0 / roll)},
        "spiral": {"root_per_s": float(spiral), "time_constant_s": float(abs(1.0 / spiral))},
    }
    if spiral < 0:
        out["spiral"]["time_to_half_s"] = float(math.log(2) / -spiral)
    else:
        out["spiral"]["time_to_double_s"] = float(math.log(2) / spiral)
    return out


def published(case_file, condition_id):
    with open(os.path.join(AIRPLANES, "published_modes.toml"), "rb") as f:
        doc = tomllib.load(f)
    for m in doc["mode"]:
        if m["case"] == case_file and m["condition"] == condition_id:
            return m
    return None


# ----------------------------------------------------------------------------------------------
# Inputs: piecewise-linear control schedules (rise time of a pilot input) and a bank-hold pilot


def trapezoid(t, start, hold, amp, rise):
    """A pulse of amplitude amp: ramps up in `rise` from start, held, ramps down; 50 % points
    at start + rise/2 and start + rise/2 + hold."""
    up = np.clip((t - start) / rise, 0.0, 1.0)
    down = np.clip((t - (start + hold)) / rise, 0.0, 1.0)
    return amp * (up - down)


def build_inputs(t, maneuvers, rise):
    da = np.zeros_like(t)
    dr = np.zeros_like(t)
    for m in maneuvers:
        k = m["kind"]
        s, mag = m["start_s"], m.get("magnitude_deg", 0.0) * DEG
        if k == "rudder-doublet":
            h = m["hold_s"]
            dr += trapezoid(t, s, h, mag, rise) - trapezoid(t, s + h, h, mag, rise)
        elif k == "aileron-pulse":
            da += trapezoid(t, s, m["hold_s"], mag, rise)
        elif k == "aileron-step":
            da += trapezoid(t, s, m["hold_s"], mag, rise)
    return da, dr


def dryden_gust(n, h, u0, sigma, length, rng):
    """Dryden lateral gust v_g (ft/s) on the 1-ms grid, scaled to RMS sigma."""
    tau = length / u0
    # H(s) = (1 + sqrt3 tau s) / (1 + tau s)^2 in controllable form, x' = F x + G w, v = C x
    f = np.array([[0.0, 1.0], [-1.0 / tau**2, -2.0 / tau]])
    gm = np.array([[0.0], [1.0 / tau**2]])
    cm = np.array([1.0, math.sqrt(3.0) * tau])
    phi, gam = zoh(f, gm, h)
    w = rng.standard_normal(n) / math.sqrt(h)
    x = np.zeros(2)
    # settle the filter before the record starts (5 tau)
    for wk in rng.standard_normal(int(5 * tau / h) + 1) / math.sqrt(h):
        x = phi @ x + gam[:, 0] * wk
    v = np.empty(n)
    for k in range(n):
        v[k] = cm @ x
        x = phi @ x + gam[:, 0] * w[k]
    return v * (sigma / np.sqrt(np.mean(v**2)))


def simulate(a, b, gust_col, t, da_sched, dr_sched, beta_g, bank_holds, limits):
    """Exact ZOH recursion on the 1-ms grid. bank_holds: pilot phases [(t_on, t_release,
    phi_cmd_deg, k_phi, k_p)] during which delta_a = k_phi (phi_c - phi) - k_p p (clipped to
    limits[0]), rudder free (0); at t_release the controls return to neutral."""
    bb = np.column_stack([b, gust_col])
    phi_d, gam_d = zoh(a, bb, H_FINE)
    n = len(t)
    x = np.zeros(4)
    xs = np.empty((n, 4))
    da = da_sched.copy()
    dr = dr_sched.copy()
    for k in range(n):
        xs[k] = x
        tk = t[k]
        for (t_on, t_rel, phic, kphi, kp) in bank_holds:
            if t_on <= tk < t_rel:
                cmd = phic * DEG
                da[k] = np.clip(kphi * (cmd - x[3]) - kp * x[1], -limits[0], limits[0])
        u = np.array([da[k], dr[k], beta_g[k]])
        x = phi_d @ x + gam_d @ u
    return xs, da, dr


# ----------------------------------------------------------------------------------------------
# MIL-F-8785C p_osc/p_av of a step (3.3.2.2.1) from the noise-free roll rate


def p_osc_over_p_av(t, p, t_origin, t_end):
    """MIL-F-8785C 3.3.2.2.1 (thesis eq 3-4): (p1 - p2) / (p1 + p2) for zeta_d > 0.2 and
    (p1 + p3 - 2 p2) / (p1 + p3 + 2 p2) for zeta_d <= 0.2; p1, p2, p3 the roll rate (from the
    pre-input value 0) at the first peak, the following minimum and the following peak after
    the input, from the noise-free 1-ms trace (exact extrema). Both formulas are returned: the
    choice of zeta that selects one is an open point (measurement-methods, point 7)."""
    sel = (t > t_origin) & (t < t_end)
    pp = p[sel]
    dp = np.diff(pp)
    idx = [i + 1 for i in range(len(dp) - 1) if dp[i] * dp[i + 1] < 0]
    out = {}
    if len(idx) >= 2:
        p1, p2 = pp[idx[0]], pp[idx[1]]
        out["two_peak"] = float((p1 - p2) / (p1 + p2))
        out["p1_deg_s"], out["p2_deg_s"] = float(p1), float(p2)
    if len(idx) >= 3:
        p3 = pp[idx[2]]
        out["three_peak"] = float((p1 + p3 - 2 * p2) / (p1 + p3 + 2 * p2))
        out["p3_deg_s"] = float(p3)
    return out


# ----------------------------------------------------------------------------------------------
# The corpus: airplanes, conditions, maneuvers, recorder layouts

# Each column: (header text, signal, factor, offset, sign) with recorded = sign * factor *
# (signal in deg, deg/s, ft/s^2) + offset; signal names: beta p r phi ay da dr; extras: "time",
# "irig", "const:<value>", "event".
FILES = [
    {
        "name": "navion_fc1_50hz",
        "case": "navion.toml", "condition": "fc1_dimensional",
        "seed": 1101, "rate_hz": 50.0, "jitter_frac": 0.04, "drop_frac": 0.004,
        "noise": {"beta": 0.05, "p": 0.1, "r": 0.05, "phi": 0.05, "ay": 0.03, "da": 0.02,
                  "dr": 0.02},
        "bias": {"beta": 0.3, "p": 0.15, "r": -0.08, "phi": 0.0, "ay": 0.05, "da": 0.0,
                 "dr": 0.0},
        "turbulence": None, "trim": {},
        "length_s": 150.0,
        "maneuvers": [
            {"kind": "rudder-doublet", "start_s": 5.0, "hold_s": 1.3, "magnitude_deg": 4.0},
            {"kind": "aileron-pulse", "start_s": 30.0, "hold_s": 0.5, "magnitude_deg": 4.0},
            {"kind": "aileron-pulse", "start_s": 45.0, "hold_s": 0.5, "magnitude_deg": -4.0},
            {"kind": "aileron-step", "start_s": 60.0, "hold_s": 6.0, "magnitude_deg": 2.0},
            {"kind": "aileron-step", "start_s": 80.0, "hold_s": 6.0, "magnitude_deg": -2.0},
            {"kind": "bank-release", "start_s": 100.0, "release_s": 110.0, "bank_deg": 20.0},
        ],
        "layout": "das_time_cap",
    },
    {
        "name": "b747_fc2_approach_20hz",
        "case": "b747.toml", "condition": "fc2",
        "seed": 1202, "rate_hz": 20.0, "jitter_frac": 0.03, "drop_frac": 0.005,
        "noise": {"beta": 0.08, "p": 0.05, "r": 0.05, "phi": 0.05, "ay": 0.05, "da": 0.05,
                  "dr": 0.03},
        "bias": {"beta": -0.2, "p": 0.1, "r": 0.12, "phi": 0.3, "ay": -0.03, "da": 0.0,
                 "dr": 0.0},
        "turbulence": None,
        "trim": {"da": 2.0, "dr": 0.7, "beta": -0.4},  # trim offsets (deg) in the recorded data
        "length_s": 240.0,
        "maneuvers": [
            {"kind": "rudder-doublet", "start_s": 10.0, "hold_s": 4.2, "magnitude_deg": 8.0},
            {"kind": "aileron-pulse", "start_s": 90.0, "hold_s": 1.5, "magnitude_deg": 10.0},
            {"kind": "aileron-pulse", "start_s": 115.0, "hold_s": 1.5, "magnitude_deg": -10.0},
            {"kind": "bank-release", "start_s": 140.0, "release_s": 155.0, "bank_deg": 20.0},
        ],
        "layout": "canonical_reordered",
    },
    {
        "name": "b747_fc9_cruise40k_20hz_turb_rad",
        "case": "b747.toml", "condition": "fc9",
        "seed": 1309, "rate_hz": 20.0, "jitter_frac": 0.05, "drop_frac": 0.003,
        "noise": {"beta": 0.1, "p": 0.05, "r": 0.05, "phi": 0.05, "ay": 0.05, "da": 0.05,
                  "dr": 0.03},
        "bias": {"beta": 0.15, "p": -0.05, "r": 0.07, "phi": 0.0, "ay": 0.0, "da": 0.0,
                 "dr": 0.0},
        "turbulence": {"sigma_v_ft_s": 1.0, "scale_length_ft": 1750.0,
                       "note": "light, medium/high altitude (MIL-F-8785C 3.7.2: L_v = 1750 ft)"},
        "trim": {},
        "length_s": 200.0,
        "maneuvers": [
            {"kind": "rudder-doublet", "start_s": 10.0, "hold_s": 3.3, "magnitude_deg": 4.0},
            {"kind": "aileron-pulse", "start_s": 100.0, "hold_s": 2.0, "magnitude_deg": 10.0},
            {"kind": "aileron-pulse", "start_s": 130.0, "hold_s": 2.0, "magnitude_deg": -10.0},
        ],
        "layout": "radians_suffix",
    },
    {
        "name": "nt33a_fc1_100hz_trim_irig",
        "case": "nt33a.toml", "condition": "fc1_body",
        "seed": 1401, "rate_hz": 100.0, "jitter_frac": 0.05, "drop_frac": 0.01,
        "noise": {"beta": 0.07, "p": 0.2, "r": 0.1, "phi": 0.05, "ay": 0.05, "da": 0.03,
                  "dr": 0.03},
        "bias": {"beta": 0.4, "p": -0.2, "r": 0.1, "phi": 0.5, "ay": 0.05, "da": 0.0,
                 "dr": 0.0},
        "turbulence": None,
        "trim": {"da": 1.5, "dr": -0.8, "beta": 0.6},  # trim offsets (deg) in the recorded data
        "length_s": 130.0,
        "maneuvers": [
            {"kind": "rudder-doublet", "start_s": 6.0, "hold_s": 2.8, "magnitude_deg": 6.0},
            {"kind": "aileron-pulse", "start_s": 50.0, "hold_s": 1.0, "magnitude_deg": 3.0},
            {"kind": "aileron-step", "start_s": 65.0, "hold_s": 8.0, "magnitude_deg": 2.0},
            {"kind": "aileron-step", "start_s": 90.0, "hold_s": 8.0, "magnitude_deg": -2.0},
        ],
        "layout": "irig_elapsed",
    },
    {
        "name": "a7a_fc1_40hz_turb",
        "case": "a7a.toml", "condition": "fc1",
        "seed": 1501, "rate_hz": 40.0, "jitter_frac": 0.05, "drop_frac": 0.005,
        "noise": {"beta": 0.06, "p": 0.15, "r": 0.08, "phi": 0.05, "ay": 0.05, "da": 0.03,
                  "dr": 0.03},
        "bias": {"beta": -0.3, "p": 0.1, "r": -0.1, "phi": -0.4, "ay": 0.0, "da": 0.0,
                 "dr": 0.0},
        "turbulence": {"sigma_v_ft_s": 1.5, "scale_length_ft": 1000.0,
                       "note": "light, low altitude (about 1000 ft AGL: L_v ~ 1000 ft)"},
        "trim": {},
        "length_s": 120.0,
        "maneuvers": [
            {"kind": "rudder-doublet", "start_s": 8.0, "hold_s": 1.8, "magnitude_deg": 5.0},
            {"kind": "aileron-pulse", "start_s": 45.0, "hold_s": 1.0, "magnitude_deg": 5.0},
            {"kind": "aileron-pulse", "start_s": 60.0, "hold_s": 1.0, "magnitude_deg": -5.0},
            {"kind": "bank-release", "start_s": 75.0, "release_s": 85.0, "bank_deg": 25.0},
        ],
        "layout": "semicolon_unit_row_ms",
    },
    {
        "name": "c5a_fc6_25hz_segments",
        "case": "c5a.toml", "condition": "fc6",
        # CR-2144's C-5A control columns are not transcribed (placeholders 0 in c5a.toml); the
        # excitation uses the 747 FC6 control derivatives of Table IX-8 (similar transport,
        # M 0.65 at 20,000 ft; Y_dr from Y*_dr = 0.0142 1/s x 622 ft/s). They shape the input
        # response only; the modes (the truth) are the C-5A's own.
        "control_override": {"Y_da": 0.0, "Y_dr": 0.0142 * 622.0, "L_da": 0.21,
                             "L_dr": 0.211, "N_da": 0.0199, "N_dr": -0.616},
        "seed": 1606, "rate_hz": 25.0, "jitter_frac": 0.03, "drop_frac": 0.004,
        "noise": {"beta": 0.05, "p": 0.08, "r": 0.05, "phi": 0.05, "ay": 0.05, "da": 0.03,
                  "dr": 0.03},
        "bias": {"beta": 0.1, "p": 0.05, "r": -0.05, "phi": 0.2, "ay": 0.0, "da": 0.0,
                 "dr": 0.0},
        "turbulence": None, "trim": {},
        "length_s": 170.0,
        "maneuvers": [
            {"kind": "rudder-doublet", "start_s": 8.0, "hold_s": 3.1, "magnitude_deg": 5.0},
            {"kind": "aileron-pulse", "start_s": 70.0, "hold_s": 1.5, "magnitude_deg": 8.0},
            {"kind": "aileron-step", "start_s": 95.0, "hold_s": 12.0, "magnitude_deg": 3.0},
            {"kind": "aileron-step", "start_s": 130.0, "hold_s": 12.0, "magnitude_deg": -3.0},
        ],
        "describe_segments": True,
        "layout": "tab_plain",
    },
]

RISE_S = 0.15  # s, pilot input rise time (0 -> 100 %)

# Layouts: list of columns (header, signal, factor, sign, decimals) and description details.
LAYOUTS = {
    # A data-acquisition system export: 'Time' (capital T), bracketed units, own names.
    "das_time_cap": {
        "delimiter": ",",
        "columns": [
            ("Time [s]", "time", 1.0, 1, 4),
            ("Roll Rate [deg/s]", "p", 1.0, 1, 4),
            ("Yaw Rate [deg/s]", "r", 1.0, 1, 4),
            ("Sideslip [deg]", "beta", 1.0, 1, 4),
            ("Bank [deg]", "phi", 1.0, 1, 4),
            ("Ny [g]", "ay", 1.0 / G0, 1, 5),
            ("Aileron [deg]", "da", 1.0, 1, 3),
            ("Rudder [deg]", "dr", 1.0, 1, 3),
            ("KIAS [kt]", "const:104.2", 1.0, 1, 2),
        ],
        "time": "Time",
        "map": {"p": "Roll Rate", "r": "Yaw Rate", "beta": "Sideslip", "phi": "Bank",
                "ay": "Ny", "delta_a": "Aileron", "delta_r": "Rudder"},
        "comment": "# DAS export, Navion N4301K, test card 7, run 2",
    },
    # fqcheck-like names with unit suffixes, reordered, with extra recorder columns.
    "canonical_reordered": {
        "delimiter": ",",
        "columns": [
            ("time_s", "time", 1.0, 1, 3),
            ("alt_ft", "const:1500", 1.0, 1, 1),
            ("delta_r_deg", "dr", 1.0, 1, 3),
            ("delta_a_deg", "da", 1.0, 1, 3),
            ("phi_deg", "phi", 1.0, 1, 3),
            ("r_deg_s", "r", 1.0, 1, 4),
            ("p_deg_s", "p", 1.0, 1, 4),
            ("beta_deg", "beta", 1.0, 1, 4),
            ("ay_ft_s2", "ay", 1.0, 1, 4),
            ("event", "event", 1.0, 1, 0),
        ],
        "time": None,
        "map": {"beta": "beta_deg", "p": "p_deg_s", "r": "r_deg_s", "phi": "phi_deg",
                "ay": "ay_ft_s2", "delta_a": "delta_a_deg", "delta_r": "delta_r_deg"},
        "comment": None,
    },
    # Angles and rates in radians (suffix tokens), recorder names.
    "radians_suffix": {
        "delimiter": ",",
        "columns": [
            ("TIME_s", "time", 1.0, 1, 3),
            ("AOSS_rad", "beta", DEG, 1, 6),
            ("ROLL_RATE_rad_s", "p", DEG, 1, 6),
            ("YAW_RATE_rad_s", "r", DEG, 1, 6),
            ("ROLL_ANGLE_rad", "phi", DEG, 1, 6),
            ("NY_g", "ay", 1.0 / G0, 1, 5),
            ("AIL_deg", "da", 1.0, 1, 3),
            ("RUD_deg", "dr", 1.0, 1, 3),
            ("MACH", "const:0.80", 1.0, 1, 3),
        ],
        "time": "TIME",
        "map": {"beta": "AOSS", "p": "ROLL_RATE", "r": "YAW_RATE", "phi": "ROLL_ANGLE",
                "ay": "NY", "delta_a": "AIL", "delta_r": "RUD"},
        "comment": "# flight 1042 cruise FL400: angles and rates in radians",
    },
    # Elapsed time plus an IRIG day:hh:mm:ss.sss text column; vane mounted reversed.
    "irig_elapsed": {
        "delimiter": ",",
        "columns": [
            ("IRIG", "irig", 1.0, 1, 0),
            ("ET_S", "time", 1.0, 1, 4),
            ("BETA_VANE_deg", "beta", 1.0, -1, 4),
            ("P_deg_s", "p", 1.0, 1, 3),
            ("R_deg_s", "r", 1.0, 1, 3),
            ("PHI_deg", "phi", 1.0, 1, 3),
            ("AY_g", "ay", 1.0 / G0, 1, 5),
            ("DA_deg", "da", 1.0, 1, 3),
            ("DR_deg", "dr", 1.0, 1, 3),
        ],
        "time": "ET_S",
        "time_unit": "s",
        "map": {"beta": "BETA_VANE", "p": "P", "r": "R", "phi": "PHI", "ay": "AY",
                "delta_a": "DA", "delta_r": "DR"},
        "sign": {"beta": -1},
        "irig_start": (212, 13, 31, 50.000),
        "comment": "# NT-33A VSS, sortie 88, trimmed at 1.5 deg aileron / -0.8 deg rudder",
    },
    # Semicolon CSV with a unit row, time in ms, aileron in the standard convention.
    "semicolon_unit_row_ms": {
        "delimiter": ";",
        "columns": [
            ("TIME", "time_ms", 1000.0, 1, 0),
            ("DELTA_A", "da", 1.0, -1, 3),
            ("DELTA_R", "dr", 1.0, 1, 3),
            ("BETA", "beta", 1.0, 1, 4),
            ("P", "p", 1.0, 1, 3),
            ("R", "r", 1.0, 1, 3),
            ("PHI", "phi", 1.0, 1, 3),
            ("NY", "ay", 1.0 / G0, 1, 5),
        ],
        "units": ["ms", "deg", "deg", "deg", "deg/s", "deg/s", "deg", "g"],
        "time": "TIME",
        "map": {"beta": "BETA", "p": "P", "r": "R", "phi": "PHI", "ay": "NY",
                "delta_a": "DELTA_A", "delta_r": "DELTA_R"},
        "aileron_standard": True,
        "comment": None,
    },
    # Tab-delimited plain export.
    "tab_plain": {
        "delimiter": "\t",
        "columns": [
            ("t_s", "time", 1.0, 1, 3),
            ("beta_deg", "beta", 1.0, 1, 4),
            ("phi_deg", "phi", 1.0, 1, 3),
            ("p_deg_s", "p", 1.0, 1, 4),
            ("r_deg_s", "r", 1.0, 1, 4),
            ("ay_ft_s2", "ay", 1.0, 1, 4),
            ("da_deg", "da", 1.0, 1, 3),
            ("dr_deg", "dr", 1.0, 1, 3),
        ],
        "time": "t",
        "map": {"beta": "beta", "p": "p", "r": "r", "phi": "phi", "ay": "ay",
                "delta_a": "da", "delta_r": "dr"},
        "comment": None,
    },
}


def fmt(v, decimals):
    if decimals == 0:
        return str(int(round(v)))
    s = f"{v:.{decimals}f}"
    if s.startswith("-") and float(s) == 0.0:
        s = s[1:]
    return s


def irig(start, t):
    day, hh, mm, ss = start
    total = hh * 3600 + mm * 60 + ss + t
    day += int(total // 86400)
    total %= 86400
    hh = int(total // 3600)
    mm = int((total - hh * 3600) // 60)
    ss = total - hh * 3600 - mm * 60
    return f"{day:03d}:{hh:02d}:{mm:02d}:{ss:06.3f}"


def generate(spec, out_dir, noise_free=False):
    aircraft, cond = load_condition(spec["case"], spec["condition"])
    a, b, c_ay, d_ay, gust_col, u0 = state_space(cond, spec.get("control_override"))
    md = modes(a)
    pub = published(spec["case"], spec["condition"])
    pub_err = None
    if pub:
        pub_err = {
            "roll_root": md["roll"]["root_per_s"] / pub["roll_root_per_s"] - 1,
            "spiral_root": md["spiral"]["root_per_s"] / pub["spiral_root_per_s"] - 1,
            "dutch_roll_damping_ratio":
                md["dutch_roll"]["damping_ratio"] / pub["dutch_roll_damping_ratio"] - 1,
            "dutch_roll_natural_frequency":
                md["dutch_roll"]["natural_frequency_rad_s"]
                / pub["dutch_roll_natural_frequency_rad_s"] - 1,
        }
        worst = max(abs(v) for v in pub_err.values())
        if worst > 0.02:
            raise SystemExit(f"{spec['name']}: modes differ from the published ones by {worst}")

    rng = np.random.default_rng(spec["seed"])
    length = spec["length_s"]
    n_fine = int(round(length / H_FINE)) + 1
    t = np.arange(n_fine) * H_FINE
    da_s, dr_s = build_inputs(t, spec["maneuvers"], RISE_S)
    # bank-and-release: a pilot loop rolls in and holds the bank, then releases the controls
    holds = []
    l_da = b[1, 0]
    l_p = a[1, 1]
    for m in spec["maneuvers"]:
        if m["kind"] == "bank-release":
            w = 1.5  # rad/s, closed-loop bank bandwidth of the pilot
            kphi = w * w / l_da
            kp = max(0.0, (2 * 0.8 * w + l_p) / l_da)
            holds.append((m["start_s"], m["release_s"], m["bank_deg"], kphi, kp))
    turb = spec["turbulence"]
    if turb and not noise_free:
        v = dryden_gust(n_fine, H_FINE, u0, turb["sigma_v_ft_s"], turb["scale_length_ft"], rng)
        beta_g = v / u0
    else:
        beta_g = np.zeros(n_fine)
    xs, da, dr = simulate(a, b, gust_col, t, da_s, dr_s, beta_g, holds, (20 * DEG,))
    ay = xs @ c_ay + np.column_stack([da, dr]) @ d_ay + c_ay[0] * beta_g

    clean = {  # deg, deg/s, ft/s^2 at the 1-ms grid (vane sees the aerodynamic sideslip)
        "beta": (xs[:, 0] + beta_g) / DEG, "p": xs[:, 1] / DEG, "r": xs[:, 2] / DEG,
        "phi": xs[:, 3] / DEG, "ay": ay, "da": da / DEG, "dr": dr / DEG,
    }

    # recorder clock: nominal rate, jitter, dropped frames
    dt = 1.0 / spec["rate_hz"]
    n_rec = int(length / dt) - 1
    t_nom = 0.5 * dt + np.arange(n_rec) * dt
    rng_clock = np.random.default_rng(spec["seed"] + 7)
    if noise_free:
        t_s = t_nom.copy()
        keep = np.ones(n_rec, dtype=bool)
    else:
        jit = rng_clock.uniform(-1, 1, n_rec) * spec["jitter_frac"] * dt
        t_s = np.round((t_nom + jit) * 1e4) / 1e4  # 0.1 ms time stamp resolution
        keep = np.ones(n_rec, dtype=bool)
        n_drop = int(spec["drop_frac"] * n_rec)
        # single dropped frames only (interval 2 dt): two or more in a row give an interval
        # >= 3 dt, which fqcheck treats as a data gap that makes the maneuver window unusable
        # (docs/trace-format.md section 3) - a different test from the one this corpus makes
        cand = rng_clock.permutation(np.arange(2, n_rec - 2))
        dropped = 0
        for i in cand:
            if dropped >= n_drop:
                break
            if keep[i - 1] and keep[i + 1]:
                keep[i] = False
                dropped += 1
    t_s = t_s[keep]
    rec = {k: np.interp(t_s, t, v) for k, v in clean.items()}
    rng_noise = np.random.default_rng(spec["seed"] + 13)
    if not noise_free:
        for k in rec:
            rec[k] = rec[k] + spec["bias"].get(k, 0.0) \
                + rng_noise.standard_normal(len(t_s)) * spec["noise"].get(k, 0.0)
    for k, v in spec["trim"].items():
        rec[k] = rec[k] + v

    lay = LAYOUTS[spec["layout"]]
    name = spec["name"]
    csv_name = name + ".csv"
    event = np.zeros(len(t_s))
    for m in spec["maneuvers"]:
        event[(t_s >= m["start_s"] - 1.0) & (t_s < m["start_s"] - 0.5)] = 1
    lines = []
    if lay.get("comment"):
        lines.append(lay["comment"])
    delim = lay["delimiter"]
    lines.append(delim.join(c[0] for c in lay["columns"]))
    if "units" in lay:
        lines.append(delim.join(lay["units"]))
    cols = []
    for (hdr, sig, factor, sign, dec) in lay["columns"]:
        if sig == "time":
            cols.append([fmt(x, dec) for x in t_s])
        elif sig == "time_ms":
            cols.append([fmt(x * factor, dec) for x in t_s])
        elif sig == "irig":
            cols.append([irig(lay["irig_start"], x) for x in t_s])
        elif sig == "event":
            cols.append([fmt(x, 0) for x in event])
        elif sig.startswith("const:"):
            c0 = float(sig[6:])
            nz = 0.0 if noise_free else 0.002 * abs(c0)
            cols.append([fmt(c0 + nz * z, dec) for z in rng_noise.standard_normal(len(t_s))])
        else:
            cols.append([fmt(sign * factor * x, dec) for x in rec[sig]])
    for i in range(len(t_s)):
        lines.append(delim.join(c[i] for c in cols))
    with open(os.path.join(out_dir, csv_name), "w", newline="\n") as f:
        f.write("\n".join(lines) + "\n")

    # trace description
    d = ["# fqcheck trace description (docs/trace-format.md), generated by",
         "# scripts/make-recorded-corpus.py: " + name,
         f'file = "{csv_name}"', ""]
    if lay.get("time"):
        d += ["[time]", f'column = "{lay["time"]}"']
        if lay.get("time_unit"):
            d.append(f'unit = "{lay["time_unit"]}"')
        d.append("")
    if lay.get("aileron_standard"):
        d += ["[conventions]", 'aileron = "standard"   # recorder: + = right aileron trailing '
              'edge down', ""]
    for ch in ["beta", "p", "r", "phi", "ay", "delta_a", "delta_r"]:
        d += [f"[channels.{ch}]", f'column = "{lay["map"][ch]}"']
        s = lay.get("sign", {}).get(ch)
        if s:
            d.append(f"sign = {s}                  # vane mounted reversed")
        d.append("")
    truth_maneuvers = []
    for i, m in enumerate(spec["maneuvers"]):
        mm = dict(m)
        mm["id"] = f"m{i + 1}"
        if m["kind"] == "bank-release":
            mm["input_start_s"] = m["start_s"]
            mm["release_s"] = m["release_s"]
        else:
            mm["input_start_s"] = m["start_s"] + RISE_S / 2
            hold = m["hold_s"] * (2 if m["kind"] == "rudder-doublet" else 1)
            mm["input_end_s"] = mm["input_start_s"] + hold
        truth_maneuvers.append(mm)
    if spec.get("describe_segments"):
        for i, m in enumerate(truth_maneuvers):
            nxt = truth_maneuvers[i + 1]["start_s"] - 2.0 if i + 1 < len(truth_maneuvers) \
                else length
            d += ["[[segments]]", f'id = "{m["id"]}"', f'kind = "{m["kind"]}"',
                  f"start_s = {m['start_s'] - 2.0:.1f}",
                  f"end_s = {nxt:.1f}"]
            if "magnitude_deg" in m:
                d.append(f"magnitude_deg = {m['magnitude_deg']:.1f}")
            d.append("")
    # The flight condition as a flight-test engineer logs it: what the equivalent-system fit
    # of analyze needs (docs/equivalent-system.md).
    axes_name = cond["derivatives"].get("axes", "stability")
    gamma0_deg = cond.get("flight_path_angle_deg", 0.0)
    alpha0_deg = cond.get("trim_alpha_deg", 0.0)
    theta0_deg = gamma0_deg + (alpha0_deg if axes_name == "body" else 0.0)
    d += ["[metadata]", f'airplane = "{aircraft["name"]}"',
          f'condition = "{spec["condition"]}"',
          f'true_airspeed_ft_s = "{u0:.6g}"', f'theta0_deg = "{theta0_deg:.6g}"',
          f'axes = "{axes_name}"', f'trim_alpha_deg = "{alpha0_deg:.6g}"',
          f'gravity_ft_s2 = "{cond.get("gravity_ft_s2", 32.17):.6g}"',
          'source = "tests/data/airplanes/' + spec["case"] + ' (see its header for tables and '
          'pages)"', ""]
    with open(os.path.join(out_dir, name + ".toml"), "w") as f:
        f.write("\n".join(d))

    # truth
    zeta = md["dutch_roll"]["damping_ratio"]
    for m in truth_maneuvers:
        r = {}
        nf = {}
        if m["kind"] == "rudder-doublet":
            r["dutch_roll_damping_ratio"] = {
                "truth": zeta, "tolerance_rel": 0.10, "basis": "eigenvalue of A (Dutch roll)"}
            r["dutch_roll_natural_frequency"] = {
                "truth": md["dutch_roll"]["natural_frequency_rad_s"], "tolerance_rel": 0.03,
                "basis": "eigenvalue of A (Dutch roll)"}
        elif m["kind"] == "aileron-pulse":
            r["roll_mode_time_constant"] = {
                "truth": md["roll"]["time_constant_s"], "tolerance_rel": 0.10,
                "basis": "eigenvalue of A (roll mode)"}
        elif m["kind"] == "aileron-step":
            v = p_osc_over_p_av(t, clean["p"], m["input_start_s"], m["input_end_s"])
            formula = "three_peak" if zeta <= 0.2 else "two_peak"
            if formula in v:
                nf["roll_rate_oscillation_ratio"] = dict(v, value=v[formula], formula=formula,
                    basis="MIL-F-8785C 3.3.2.2.1 definition on the noise-free 1-ms roll rate "
                    "(p1, p2, p3 = first peak, following minimum, following peak after the "
                    "input, from 0), formula selected by the eigenvalue zeta_d")
        elif m["kind"] == "bank-release":
            key = "spiral_time_to_half" if "time_to_half_s" in md["spiral"] \
                else "spiral_time_to_double"
            nf_val = md["spiral"].get("time_to_half_s", md["spiral"].get("time_to_double_s"))
            r[key] = {"truth": nf_val, "tolerance_rel": None,
                      "basis": "eigenvalue of A (spiral); reported, not scored (the issue sets "
                      "no tolerance)"}
            i0 = int(round(m["release_s"] / H_FINE))
            m["bank_at_release_deg"] = float(clean["phi"][i0])
            m["roll_rate_at_release_deg_s"] = float(clean["p"][i0])
        m["readings"] = r
        if nf:
            m["noise_free_readings"] = nf
    truth = {
        "schema": "fqcheck-recorded-corpus-truth/1",
        "file": csv_name,
        "description": name + ".toml",
        "airplane": aircraft["name"],
        "case": "tests/data/airplanes/" + spec["case"],
        "condition": spec["condition"],
        "condition_name": cond.get("name", ""),
        "source": cond.get("source", ""),
        "control_derivatives_override": spec.get("control_override"),
        "true_airspeed_ft_s": u0,
        "state_space": {
            "states": ["beta_rad", "p_rad_s", "r_rad_s", "phi_rad"],
            "inputs": ["delta_a_rad", "delta_r_rad"],
            "A": a.tolist(), "B": b.tolist(),
        },
        "modes": md,
        "published_modes": pub,
        "computed_vs_published_relative_error": pub_err,
        "recording": {
            "noise_free_twin": noise_free,
            "seed": spec["seed"], "rate_hz": spec["rate_hz"],
            "clock_jitter_fraction_of_dt": 0.0 if noise_free else spec["jitter_frac"],
            "dropped_frame_fraction": 0.0 if noise_free else spec["drop_frac"],
            "samples": int(len(t_s)),
            "noise_rms": {} if noise_free else spec["noise"],
            "bias": {} if noise_free else spec["bias"],
            "trim_offsets_deg": spec["trim"],
            "turbulence": None if noise_free else turb,
            "units_of_noise_and_bias": "deg, deg/s, ft/s^2 (ay)",
            "layout": spec["layout"],
            "pilot_input_rise_s": RISE_S,
        },
        "maneuvers": truth_maneuvers,
    }
    with open(os.path.join(out_dir, name + ".truth.json"), "w") as f:
        json.dump(truth, f, indent=1, sort_keys=True)
        f.write("\n")
    return truth


def self_check():
    m = np.array([[-0.3, 2.0, 0.1], [-2.0, -0.3, 0.4], [0.0, 0.5, -5.0]]) * 0.7
    e1, e2 = expm(m), expm_eig(m)
    if np.max(np.abs(e1 - e2)) > 1e-12:
        raise SystemExit(f"expm self-check failed: {np.max(np.abs(e1 - e2))}")
    big = m * 40
    if np.max(np.abs(expm(big) - expm_eig(big))) > 1e-9 * max(1.0, np.max(np.abs(expm_eig(big)))):
        raise SystemExit("expm self-check (scaled) failed")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(ROOT, "tests", "data", "recorded-corpus"))
    ap.add_argument("--noise-free", default=None)
    ap.add_argument("--check", action="store_true")
    args = ap.parse_args()
    self_check()
    if args.check:
        with tempfile.TemporaryDirectory() as tmp:
            for s in FILES:
                generate(s, tmp)
            bad = [n for n in sorted(os.listdir(tmp))
                   if not os.path.exists(os.path.join(args.out, n))
                   or not filecmp.cmp(os.path.join(tmp, n), os.path.join(args.out, n), False)]
            for n in bad:
                print(f"differs: {n}")
            return 1 if bad else 0
    os.makedirs(args.out, exist_ok=True)
    for s in FILES:
        tr = generate(s, args.out)
        md = tr["modes"]
        print(f"{s['name']}: zeta_d {md['dutch_roll']['damping_ratio']:.4f} omega_nd "
              f"{md['dutch_roll']['natural_frequency_rad_s']:.4f} tau_R "
              f"{md['roll']['time_constant_s']:.4f} spiral {md['spiral']['root_per_s']:.5f}; "
              f"{tr['recording']['samples']} samples")
    if args.noise_free:
        os.makedirs(args.noise_free, exist_ok=True)
        for s in FILES:
            generate(s, args.noise_free, noise_free=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
