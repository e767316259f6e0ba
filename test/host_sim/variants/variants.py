#!/usr/bin/env python3
"""The variant suite: each paper task (tasks/paper/*.toml) run with nearby values of its defining
parameters (gcmsc-sim --set), at 10 ms and 1 ms Cartesian periods, each run asserting the outcome
the change implies (a door opened by another angle still stops on endAngErr at that angle; another
posThreshold stops at the new value; another force setpoint holds it; another maxForceVel caps the
force-control rate at it). The ranges it covers are documented per scene in host_sim/envs/*.md.

  variants.py [--subset] [-j N] [--bin GCMSC_SIM] [--out DIR] [--list] [--only SUBSTRING]

--subset runs the representative variants marked for make test; without it, all of them
(make variants). Prints one line per run and "N passed, M failed" last; exit 1 on any failure.
Run from the repository root.
"""
import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import tempfile

# The task-file keys the variants change, in one place (a key renamed in the task-file schema is
# a one-line change here).
K = {
    "dest": "trajectory.trTnDestRelative",
    "door_start": "scene.door_open_deg",
    "card_start": "scene.card_travel_mm",
    "oru_start": "scene.oru_travel_mm",
    "bolt_start": "scene.bolt_angle_deg",
    "socket_turn": "scene.socket_turn_deg",
    "lug_offset": "scene.lug_offset_mm",
    "lug_tilt": "scene.lug_tilt_deg",
    "lug_gap": "scene.lug_gap_mm",
    "pad_tilt": "scene.pad_tilt_deg",
    "setpoints": "sensor.force.forceSetpoints",
    "max_force_vel": "sensor.force.maxForceVel",
    "pos_threshold": "monitor.posThreshold",
    "orient_threshold": "monitor.orientThreshold",
    "end_ang_err": "monitor.endAngErr",
}


def relative_rotation(deg):
    """trTnDestRelative as the door tasks write it: NOM rotated by deg about its z (the hinge)."""
    return "{ translation_mm = [0, 0, 0], rpy_deg = [0, 0, %g] }" % deg


def vec(v):
    return "[" + ", ".join("%g" % x for x in v) + "]"


# --- expectations: each takes result.json (a dict) and returns "" or what failed -------------


def result_is(*codes):
    def check(r):
        return "" if r["result"] in codes else "result %s, expected %s" % (r["result"], "/".join(codes))

    return check


def near(field, value, tol):
    def check(r):
        v = r[field]
        return "" if abs(v - value) <= tol else "%s %.3f, expected %.3f +- %g" % (field, v, value, tol)

    return check


def below(field, value):
    def check(r):
        return "" if r[field] < value else "%s %.3f, expected < %g" % (field, r[field], value)

    return check


def above(field, value):
    def check(r):
        return "" if r[field] > value else "%s %.3f, expected > %g" % (field, r[field], value)

    return check


def rate_capped_at(cap):
    """The force-driven speed runs at the maxForceVel cap and no faster. max_force_vel_mm_s is
    the norm of trDel's translation rate (all three axes, and the lever of FORCE's rotation),
    while the cap holds each FORCE axis: it may exceed the capped axis by 3 % plus 0.2 mm/s of
    the others."""

    def check(r):
        v = r["max_force_vel_mm_s"]
        ok = 0.9 * cap <= v <= 1.03 * cap + 0.2
        return "" if ok else "max_force_vel_mm_s %.3f, expected at the cap %g" % (v, cap)

    return check


def monitor_below(field, value):
    def check(r):
        v = r["monitors"][field]
        return "" if v < value else "monitors.%s %.4f, expected < %g" % (field, v, value)

    return check


# --- the variants, per scene ------------------------------------------------------------------
# (task, {key: value}, [expectations], in_subset). The paper's own value of each varied
# parameter is in a comment; the outcome each expectation encodes is the one the paper reports
# for the paper's value, moved to the new value.

V = []


def variant(task, sets, checks, subset=False):
    V.append((task, sets, checks, subset))


# Door (figs 11-15). door_open_auto: opens by the commanded angle and stops on endAngErr
# (paper: 30 deg, endAngErr 0.1 deg), from any start angle within the arm's reach.
for a in (5, 10, 20, 40, 45, 50):
    variant("door_open_auto", {K["dest"]: relative_rotation(a)},
            [result_is("end_conditions_met"), near("env_final", a, 0.3),
             monitor_below("trdel_angle_deg", 0.1)], subset=a == 20)
for s in (5, 10, 20):
    variant("door_open_auto", {K["door_start"]: s},
            [result_is("end_conditions_met"), near("env_final", s + 30, 0.3)], subset=s == 10)
# endAngErr (paper 0.1 deg): met down to the door's resting deflection (about 0.06 deg at
# 30 deg, host_sim/envs/door.md), the door within it of 30 deg.
for e in (0.08, 0.2):
    variant("door_open_auto", {K["end_ang_err"]: e},
            [result_is("end_conditions_met"), near("env_final", 30, 0.3)])
# door_open_auto_nosprings: without springs the door lags well short of the commanded angle and
# never meets endAngErr (paper: 21.6 of 30 deg, endTime); it sags after the nominal segment.
for a in (20, 40):
    variant("door_open_auto_nosprings", {K["dest"]: relative_rotation(a)},
            [result_is("end_time"), below("env_max", a - 3.0), above("env_max", 0.5 * a)],
            subset=a == 40)
# door_close: closing by the start angle plus 2 deg (the paper's extra 2 deg) closes the door
# onto its seal and stops on endTransVel and endAngVel (paper: from 30 deg by -32).
for s in (10, 20, 40):
    variant("door_close", {K["door_start"]: s, K["dest"]: relative_rotation(-(s + 2))},
            [result_is("end_conditions_met"), below("env_final", 0.5), above("env_min", -4.0)],
            subset=s == 20)

# ORU (figs 2, 3). oru_removal: pulls the ORU out under force control until trDel reaches
# posThreshold (paper: 160 mm): the stop follows the threshold.
for p in (100, 130, 190):
    variant("oru_removal", {K["pos_threshold"]: p},
            [result_is("pos_threshold"), near("env_final", p, 3.0)], subset=p == 130)
for fz in (10, 20):  # forceSetpoints z (paper 15 N): the pull still ends on posThreshold
    variant("oru_removal", {K["setpoints"]: vec([0, 0, fz, 0, 0, 0])},
            [result_is("pos_threshold"), near("env_final", 160, 3.0)])
for mv in (15, 25):  # maxForceVel translation (paper file 30 mm/s): caps the pull's rate
    variant("oru_removal", {K["max_force_vel"]: vec([mv, mv, mv, 5, 5, 5])},
            [result_is("pos_threshold"), rate_capped_at(mv)], subset=mv == 15)
# oru_insertion: pushes the ORU home from its start travel and holds the force setpoint on the
# seated connector (paper: -15 N, endTime).
for s in (20, 60):
    variant("oru_insertion", {K["oru_start"]: s},
            [result_is("end_time"), near("env_final", 0.0, 0.5)], subset=s == 60)
for fz in (-10, -20):
    variant("oru_insertion", {K["setpoints"]: vec([0, 0, fz, 0, 0, 0])},
            [result_is("end_time"), near("env_final", 0.0, 0.5), near("final_force_z_n", fz, 2.0)])

# Card (figs 4, 6, 7, 8). card_slide: slides the card from its start until the pins touch the
# connector (94 mm) and stops on endForceErr and endTransVel (paper: -15 N).
for s in (30, 70):
    variant("card_slide", {K["card_start"]: s},
            [result_is("end_conditions_met"), near("env_final", 94.0, 0.5)], subset=s == 30)
for fz in (-10, -20, -25):  # up to the pins' 25 N break-away (host_sim/envs/card.md)
    variant("card_slide", {K["setpoints"]: vec([0, 0, fz, 0, 0, 0])},
            [result_is("end_conditions_met"), near("env_final", 94.0, 0.5),
             near("final_force_z_n", fz, 2.0)])
# card_seat: seats the card (100 mm) and stops on endForceErr and endTransVel holding the
# setpoint (paper: -60 N). Seating takes 55.8 N (the detent, host_sim/envs/card.md): a smaller
# push holds its force on the detent, short of the backplane.
for fz in (-58, -70):
    variant("card_seat", {K["setpoints"]: vec([0, 0, fz, 0, 0, 0])},
            [result_is("end_conditions_met"), near("env_final", 100.0, 0.5),
             near("final_force_z_n", fz, 5.0)], subset=fz == -70)
variant("card_seat", {K["setpoints"]: vec([0, 0, -50, 0, 0, 0])},
        [result_is("end_conditions_met"), below("env_final", 99.5), above("env_final", 94.0),
         near("final_force_z_n", -50, 5.0)])
# card_unseat: pulls the card out of its connector until trDel reaches posThreshold (paper:
# 20 mm, card at 80 mm).
for p in (10, 15, 30):
    variant("card_unseat", {K["pos_threshold"]: p},
            [result_is("pos_threshold"), near("env_final", 100.0 - p, 1.0)], subset=p == 30)
for mv in (1.5, 4.0):  # maxForceVel translation (paper 2.5 mm/s): caps the pull's rate
    variant("card_unseat", {K["max_force_vel"]: vec([mv, mv, mv, 3, 3, 3])},
            [result_is("pos_threshold"), rate_capped_at(mv), near("env_final", 80.0, 1.0)])
# card_insertion (teleoperated): the operator's 60 mm push takes the card in part-way from its
# start, short of the connector, with force control nulling the guide friction.
for s in (0, 20):
    variant("card_insertion", {K["card_start"]: s},
            [result_is("end_time"), above("env_final", s + 20.0), below("env_final", 94.0)])

# Bolt. bolt_unscrew: turns the bolt out until trDel's rotation reaches orientThreshold (paper
# file: 90 deg).
for o in (45, 60, 120):
    variant("bolt_unscrew", {K["orient_threshold"]: o},
            [result_is("orient_threshold"), near("env_final", o, 3.0)], subset=o == 60)
# Torque setpoint about z (paper file 6000 N-mm): above the tight bolt's 4.5 N m break-away
# (host_sim/envs/bolt.md) it turns out to orientThreshold; below it the bolt holds.
for tz in (5500, 8000):
    variant("bolt_unscrew", {K["setpoints"]: vec([0, 0, -5, 0, 0, tz])},
            [result_is("orient_threshold"), near("env_final", 90, 3.0)])
variant("bolt_unscrew", {K["setpoints"]: vec([0, 0, -5, 0, 0, 4000])},
        [result_is("end_time"), below("env_final", 1.0)])
# bolt_screw: turns the bolt in from its start angle until it is tight (env 0) and holds there
# until endTime (paper file: from 60 deg); from further out than orientThreshold (90 deg) less
# the hex's wind-up, trDel's rotation reaches the threshold first and stops the turn.
for s in (30, 75):
    variant("bolt_screw", {K["bolt_start"]: s},
            [result_is("end_time"), below("env_final", 0.5), above("env_final", -5.0)],
            subset=s == 30)
variant("bolt_screw", {K["bolt_start"]: 90},
        [result_is("orient_threshold"), above("env_final", 0.5), below("env_final", 5.0)])
# bolt_seating (teleoperated): the socket seats on the hex from another start turn.
for t in (-20, -5, 5, 20):
    variant("bolt_seating", {K["socket_turn"]: t},
            [result_is("end_time"), near("env_final", 0.0, 0.5)], subset=t == 5)

# Grapple lug. compliant_grasp: closing the fingers on an offset, tilted lug centres the
# gripper on it and stops on endForceErr and endTransVel (paper: -10 N).
for off in (-5, 0, 5):
    variant("compliant_grasp", {K["lug_offset"]: off},
            [result_is("end_conditions_met"), near("env_final", 0.0, 0.5)], subset=off == -5)
for tilt in (-2, 4):
    variant("compliant_grasp", {K["lug_tilt"]: tilt},
            [result_is("end_conditions_met"), near("env_final", 0.0, 0.5)])
for fz in (-5, -15):
    variant("compliant_grasp", {K["setpoints"]: vec([0, 0, fz, 0, 0, 0])},
            [result_is("end_conditions_met"), near("env_final", 0.0, 0.5),
             near("final_force_z_n", fz, 2.0)])
# compliant_ungrasp: opening the fingers frees the arm and it stops on the same conditions.
for g in (0.5, 2.0):
    variant("compliant_ungrasp", {K["lug_gap"]: g},
            [result_is("end_conditions_met"), below("env_final", 1.0)], subset=g == 2.0)

# Dome (fig 9). dome_cleaning: the pad, started tilted, aligns with the local surface normal
# under force control and holds the normal force (paper: -20 N).
for t in (-5, -3, 0, 3, 5):  # pad_tilt_deg (paper file 5 deg)
    variant("dome_cleaning", {K["pad_tilt"]: t},
            [result_is("end_time"), below("env_final", 2.0)], subset=t == -5)
for fz in (-10, -30):
    variant("dome_cleaning", {K["setpoints"]: vec([0, 0, fz, 0, 0, 0])},
            [result_is("end_time"), below("env_final", 2.0), near("final_force_z_n", fz, 3.0)])


PERIODS_MS = (10, 1)


def run_one(sim, out_root, index, task, sets, checks, period):
    out = os.path.join(out_root, "%03d_%s_%dms" % (index, task, period))
    cmd = [sim, "tasks/paper/%s.toml" % task, "--cartesian-period-ms", str(period), "--out", out]
    for k, v in sets.items():
        cmd += ["--set", "%s=%s" % (k, v)]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    label = "%s @%d ms %s" % (task, period, " ".join("%s=%s" % kv for kv in sets.items()))
    if p.returncode != 0:
        return label, "exit %d: %s" % (p.returncode, p.stderr.strip().splitlines()[-1:]), None
    try:
        with open(os.path.join(out, "result.json")) as f:
            r = json.load(f)
    except (OSError, ValueError) as e:
        return label, "no result.json: %s" % e, None
    why = [w for w in (c(r) for c in checks) if w]
    summary = "%s t=%.1f s env_final=%.3f" % (r["result"], r["t_end_s"], r["env_final"])
    return label, "; ".join(why), summary


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--subset", action="store_true", help="only the variants make test runs")
    ap.add_argument("-j", type=int, default=os.cpu_count() or 2, help="parallel runs (default: cores)")
    ap.add_argument("--bin", default=os.environ.get("GCMSC_SIM", "build/host/bin/gcmsc-sim"),
                    help="the gcmsc-sim binary (default build/host/bin/gcmsc-sim or $GCMSC_SIM)")
    ap.add_argument("--out", default="", help="keep each run's log.csv and result.json here")
    ap.add_argument("--only", default="", help="only the variants of tasks containing this text")
    ap.add_argument("--list", action="store_true", help="list the variants and exit")
    a = ap.parse_args()
    jobs = [(i, t, s, c, p) for i, (t, s, c, sub) in enumerate(V) for p in PERIODS_MS
            if (sub or not a.subset) and a.only in t]
    if a.list:
        for i, t, s, c, p in jobs:
            print("%s @%d ms %s" % (t, p, s))
        return 0
    out_root = a.out or tempfile.mkdtemp(prefix="gcmsc_variants_")
    passed = failed = 0
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.j)) as ex:
        futs = [ex.submit(run_one, a.bin, out_root, *job) for job in jobs]
        for f in futs:
            label, why, summary = f.result()
            if why:
                failed += 1
                print("FAIL %s: %s (%s)" % (label, why, summary))
            else:
                passed += 1
                print("ok   %s: %s" % (label, summary))
    print("%d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
