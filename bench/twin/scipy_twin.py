#!/usr/bin/python3
"""The bearing twin's 5-DoF model in Python, integrated by scipy.integrate.solve_ivp: the
baseline the issue quotes ("scipy takes ~11 s per simulated second").

Same model as src/twin/components/bearing.cc (Sawalhi–Randall 5-DoF: shaft x/y, pedestal x/y,
resonator y, plus the shaft angle), same parameters: they are read from the JSON that
`twin_bench --dump-params FILE` writes (DefaultTwinParameters("6205") with an outer-race defect,
and the Hertz K_b and internal-rate multiple the C++ twin computes). Supported subset, checked
below: constant speed, constant load, no slip/unbalance/misalignment/modulation, race defects.

Output like Simulate(): the sensor DoFs' accelerations sampled at the internal rate M·fs,
anti-alias low-passed and decimated to fs. Only the integration and this post-processing are
timed; the equilibrium solve is not (the C++ benchmark includes it, but it is ~1 ms).

  /usr/bin/python3 bench/twin/scipy_twin.py PARAMS.json [--span 0.1] [--rtol 1e-4]
"""
import argparse
import json
import math
import sys
import time

import numpy as np
from scipy import optimize, signal
from scipy.integrate import solve_ivp


def load_model(path):
    with open(path) as f:
        p = json.load(f)
    op, fx, df = p["operating"], p["effects"], p["defect"]
    if op["speed_profile"] != "constant" or op["load_ramp_s"] != 0:
        sys.exit("scipy_twin: only constant speed and load are mirrored")
    for key in ("slip_std_fraction", "unbalance_kg_m", "misalignment_force_n",
                "load_modulation_index", "speed_fluctuation_fraction",
                "contact_angle_shift_rad"):
        if fx[key] != 0:
            sys.exit(f"scipy_twin: effects.{key} != 0 is not mirrored")
    if df["location"] not in ("none", "outer", "inner"):
        sys.exit("scipy_twin: only race defects are mirrored")
    s, g, c = p["structure"], p["geometry"], p["contact"]
    m = dict(
        ms=s["shaft_mass_kg"], ks=s["shaft_stiffness_n_per_m"], rs=s["shaft_damping_n_s_per_m"],
        mp=s["pedestal_mass_kg"], kp=s["pedestal_stiffness_n_per_m"],
        rp=s["pedestal_damping_n_s_per_m"], mr=s["resonator_mass_kg"], g=s["gravity_m_per_s2"])
    wr = 2 * math.pi * s["resonator_frequency_hz"]
    m["kr"] = m["mr"] * wr * wr
    m["rr"] = 2 * s["resonator_damping_ratio"] * math.sqrt(m["kr"] * m["mr"])
    d, dp, n = g["ball_diameter_m"], g["pitch_diameter_m"], g["num_balls"]
    r = d * math.cos(g["contact_angle_rad"]) / dp
    m.update(n=n, kb=p["_bench"]["ball_stiffness_n_per_m1_5"], clearance=c["radial_clearance_m"],
             cage_ratio=0.5 * (1 - r), f0=op["shaft_speed_hz"], load=op["radial_load_n"],
             location=df["location"], ramp=df["ramp_fraction"],
             rectangular=df["profile"] == "rectangular")
    # Defect span and felt depth (bearing.cc): chord on the race's contact diameter, and the
    # sagitta of the ball in a gap of the spall's width.
    w, h = df["width_m"], df["depth_m"]
    race_d = dp + d if df["location"] == "outer" else dp - d
    m["span"] = 2 * math.asin(min(1.0, w / race_d))
    rb, b = 0.5 * d, 0.5 * min(w, d)
    m["depth"] = min(h, rb - math.sqrt(rb * rb - b * b))
    m["lead"] = df["angle_rad"] - 0.5 * m["span"]
    m["fs"] = p["_bench"]["fs_hz"]
    m["decimation"] = p["_bench"]["decimation"]
    m["aa_cutoff"] = p["sensor"]["anti_alias_cutoff_fraction"]
    m["sensor_dofs"] = (p["sensor"]["horizontal_dof"], p["sensor"]["vertical_dof"])
    return m


def make_rhs(m):
    n, kb, cl = m["n"], m["kb"], m["clearance"]
    ms, ks, rs, mp, kp, rp = m["ms"], m["ks"], m["rs"], m["mp"], m["kp"], m["rp"]
    mr, kr, rr, g0 = m["mr"], m["kr"], m["rr"], m["g"]
    offsets = 2 * math.pi * np.arange(n) / n
    omega = 2 * math.pi * m["f0"]
    load = m["load"]
    two_pi = 2 * math.pi
    race = m["location"] in ("outer", "inner")
    inner = m["location"] == "inner"
    span, depth, ramp, lead0 = m["span"], m["depth"], m["ramp"], m["lead"]

    def profile(u):
        if m["rectangular"]:
            return np.ones_like(u)
        out = np.ones_like(u)
        lo, hi = u < ramp, u > 1 - ramp
        out[lo] = 0.5 - 0.5 * np.cos(np.pi * u[lo] / ramp)
        out[hi] = 0.5 - 0.5 * np.cos(np.pi * (1 - u[hi]) / ramp)
        return out

    def rhs(t, x):
        xs, ys, xp, yp, yr, vxs, vys, vxp, vyp, vyr, theta = x
        phi = m["cage_ratio"] * theta + offsets
        cj, sj = np.cos(phi), np.sin(phi)
        delta = (xs - xp) * cj + (ys - yp) * sj - cl
        if race:
            lead = lead0 + (theta if inner else 0.0)
            rel = np.mod(phi - lead, two_pi)
            hit = rel < span
            if hit.any():
                delta[hit] -= depth * profile(rel[hit] / span)
        q = kb * np.where(delta > 0, delta, 0.0) ** 1.5
        fx, fy = np.dot(q, cj), np.dot(q, sj)
        return np.array([
            vxs, vys, vxp, vyp, vyr,
            (-rs * vxs - ks * xs - fx) / ms,
            (-rs * vys - ks * ys - fy - load - ms * g0) / ms,
            (-rp * vxp - kp * xp + fx) / mp,
            (-(rp + rr) * vyp - (kp + kr) * yp + rr * vyr + kr * yr + fy) / mp - g0,
            (-rr * (vyr - vyp) - kr * (yr - yp)) / mr - g0,
            omega,
        ])

    return rhs


def equilibrium(m, rhs):
    """Static equilibrium (velocities 0), from the same starting guess as Bearing."""
    w = m["load"] + m["ms"] * m["g"]
    delta0 = (max(5 * w / m["n"], 1e-6) / m["kb"]) ** (2.0 / 3.0)
    x0 = np.zeros(11)
    x0[3] = -(w + (m["mp"] + m["mr"]) * m["g"]) / (m["ks"] + m["kp"])
    x0[1] = x0[3] - delta0 - m["clearance"]
    x0[4] = x0[3] - m["mr"] * m["g"] / m["kr"]
    masses = np.array([m["ms"], m["ms"], m["mp"], m["mp"], m["mr"]])

    def residual(q):
        x = x0.copy()
        x[:5] = q
        return masses * rhs(0.0, x)[5:10]

    q, info, ier, msg = optimize.fsolve(residual, x0[:5], xtol=1e-13, full_output=True)
    if ier != 1:
        sys.exit(f"scipy_twin: no static equilibrium: {msg}")
    x0[:5] = q
    return x0


DOF_INDEX = {"shaft_x": 5, "shaft_y": 6, "pedestal_x": 7, "pedestal_y": 8, "resonator_y": 9}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("params", help="JSON from `twin_bench --dump-params FILE`")
    ap.add_argument("--span", type=float, default=0.1, help="simulated seconds (default 0.1)")
    ap.add_argument("--rtol", type=float, default=1e-4)
    ap.add_argument("--atol", type=float, default=1e-10)
    ap.add_argument("--method", default="RK45")
    args = ap.parse_args()

    m = load_model(args.params)
    rhs = make_rhs(m)
    x0 = equilibrium(m, rhs)
    rate = m["fs"] * m["decimation"]
    t_eval = np.arange(int(round(args.span * rate)) + 1) / rate

    wall0, cpu0 = time.perf_counter(), time.process_time()
    sol = solve_ivp(rhs, (0.0, t_eval[-1]), x0, method=args.method, t_eval=t_eval,
                    rtol=args.rtol, atol=args.atol)
    if not sol.success:
        sys.exit(f"scipy_twin: solve_ivp failed: {sol.message}")
    # Sensor accelerations [g] at the internal rate, then anti-alias FIR and decimation to fs.
    acc = np.array([rhs(t, x) for t, x in zip(sol.t, sol.y.T)])
    taps = signal.firwin(8 * m["decimation"] * 4 + 1, m["aa_cutoff"] / (0.5 * m["decimation"]))
    channels = []
    for dof in m["sensor_dofs"]:
        a = acc[:, DOF_INDEX[dof]] / 9.80665
        channels.append(signal.filtfilt(taps, [1.0], a)[:: m["decimation"]])
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0

    rms = [float(np.sqrt(np.mean(ch * ch))) for ch in channels]
    print(json.dumps({
        "method": args.method, "rtol": args.rtol, "atol": args.atol, "span_s": args.span,
        "wall_s": wall, "cpu_s": cpu, "wall_s_per_sim_s": wall / args.span,
        "cpu_s_per_sim_s": cpu / args.span, "rhs_evals": int(sol.nfev),
        "rhs_evals_per_sim_s": sol.nfev / args.span,
        "rms_g": dict(zip(("horizontal", "vertical"), rms)),
    }))


if __name__ == "__main__":
    main()
