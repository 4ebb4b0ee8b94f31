#!/usr/bin/env python3
"""Why grasps drop: classify the trials of `frogger-bench --simulate` runs by failure cause.

    /usr/bin/python3 tests/bench/table1/classify_failures.py run.jsonl [more.jsonl ...] [--per-trial]

Reads the JSON lines frogger-bench streams (one {"type": "trial"} line per trial, with the
simulation's diagnostics) and prints, for the shaky pickup: held / dropped over all trials and
over converged ones, each dropped grasp's primary cause (the first of the labels below that
applies, in this order), how often each label occurs among dropped and among held grasps (a
label as common among held grasps is not a cause), and the ROC AUC of candidate ranking scores
(m*l*, Ferrari-Canny eps, the edge-margin value) for separating held from dropped grasps.

Labels, from the fields frogger-bench writes (engine/sim/grasp_simulation.hpp):
  not converged                        the refiner found no grasp within the trial's limit
  unstable                             MuJoCo diverged
  tips sink > 1.5 mm at q*             initial_penetration_m: the tip spheres start inside
  non-fingertip link touches           other_links_in_contact > 0 after closing
  moved or lost contact at closing     fewer fingertips than planned touching after closing,
                                       or the object moved > 1 cm while the forces ramped in
  penetration > 2 mm after closing     penetration_m
  torque limits bind                   the QP's torque-limit excess > 1e-3 N m
  contact lost in lift/shake           min_fingertips_in_contact < planned (and dropped)
  tip within 4 mm of an edge           edge_margin_4mm > 1 mm at some contact
  failed in <phase>: rotation|drop     what the threshold saw
"""
import argparse
import collections
import json


def load(paths):
    trials = []
    for path in paths:
        with open(path) as f:
            for line in f:
                line = line.strip()
                if not line:
                    continue
                record = json.loads(line)
                if record.get("type") == "trial":
                    trials.append(record)
    return trials


def labels(t):
    if not t.get("converged"):
        return ["not converged"]
    sim = t.get("simulation")
    if not sim:
        return ["simulation error"]
    s = sim["shaky_pickup"]
    edges = t.get("edge_margin_4mm") or []
    nc = len(edges) if edges else 4
    out = []
    if s.get("failed_phase") == "unstable":
        out.append("unstable")
    if (sim.get("initial_penetration_m") or 0.0) > 1.5e-3:
        out.append("tips sink > 1.5 mm at q*")
    if (sim.get("other_links_in_contact") or 0) > 0:
        out.append("non-fingertip link touches")
    if sim.get("fingertips_in_contact", nc) < nc or (sim.get("squeeze_drift_m") or 0.0) > 0.01:
        out.append("moved or lost contact at closing")
    if (sim.get("penetration_m") or 0.0) > 2e-3:
        out.append("penetration > 2 mm after closing")
    if (s.get("max_torque_excess_n_m") or 0.0) > 1e-3:
        out.append("torque limits bind")
    if not s["success"] and s.get("min_fingertips_in_contact", nc) < nc:
        out.append("contact lost in lift/shake")
    if edges and max(edges) > 1e-3:
        out.append("tip within 4 mm of an edge")
    if not s["success"]:
        kind = "rotation" if (s.get("max_rotation_rad") or 0.0) >= 0.5 else "drop"
        out.append(f"failed in {s.get('failed_phase')}: {kind}")
    return out


def roc_auc(positive, negative):
    """P(score of a held grasp > score of a dropped one), ties counted half."""
    if not positive or not negative:
        return float("nan")
    wins = 0.0
    for p in positive:
        for n in negative:
            wins += 1.0 if p > n else (0.5 if p == n else 0.0)
    return wins / (len(positive) * len(negative))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("jsonl", nargs="+")
    parser.add_argument("--per-trial", action="store_true", help="one line per trial with its labels")
    args = parser.parse_args()
    trials = load(args.jsonl)
    held = [t for t in trials if t.get("simulation") and t["simulation"]["shaky_pickup"]["success"]]
    six = [t for t in trials if t.get("simulation") and t["simulation"]["gravity"]["success"]]
    converged = [t for t in trials if t.get("converged")]
    n, c = len(trials), len(converged)
    print(f"{n} trials, {c} converged; shaky pickup held {len(held)} ({100 * len(held) / max(n, 1):.1f} % of all, "
          f"{100 * len(held) / max(c, 1):.1f} % of converged); six-gravity {len(six)} ({100 * len(six) / max(n, 1):.1f} %)")
    primary = collections.Counter()
    among_dropped = collections.Counter()
    among_held = collections.Counter()
    for t in trials:
        ok = t in held
        found = labels(t)
        for label in found:
            (among_held if ok else among_dropped)[label] += 1
        if not ok:
            primary[found[0] if found else "?"] += 1
        if args.per_trial:
            sim = t.get("simulation") or {}
            s = sim.get("shaky_pickup", {})
            print(f"  {t['object']:>20} {t['method']:>7} trial {t['trial']:>2} {'held' if ok else 'DROP'} "
                  f"m*l* {t.get('l_norm') or 0:.2f} eps {1e3 * (t.get('eps') or 0):.2f}e-3 "
                  f"rot {s.get('max_rotation_rad', 0):.2f} tips {sim.get('fingertips_in_contact', '-')}/"
                  f"{s.get('min_fingertips_in_contact', '-')} sink {1e3 * (sim.get('initial_penetration_m') or 0):.2f} mm "
                  f"drift {1e3 * (sim.get('squeeze_drift_m') or 0):.1f} mm :: {'; '.join(found)}")
    print("\nprimary cause of each dropped grasp:")
    for label, count in primary.most_common():
        print(f"  {count:4d}  {label}")
    print("\nlabel: among dropped / among held")
    for label in sorted(set(among_dropped) | set(among_held)):
        print(f"  {among_dropped[label]:4d} / {among_held[label]:4d}  {label}")
    simulated = [t for t in trials if t.get("converged") and t.get("simulation")]
    scores = {
        "m*l*": lambda t: t.get("l_norm") or 0.0,
        "eps (Ferrari-Canny)": lambda t: t.get("eps") or 0.0,
        "-max edge margin (4 mm)": lambda t: -max(t.get("edge_margin_4mm") or [0.0]),
    }
    print("\nROC AUC of ranking scores over the simulated converged grasps (0.5: no better than chance)")
    for name, score in scores.items():
        for test in ("shaky_pickup", "gravity"):
            pos = [score(t) for t in simulated if t["simulation"][test]["success"]]
            neg = [score(t) for t in simulated if not t["simulation"][test]["success"]]
            print(f"  {name:24s} {test:12s} {roc_auc(pos, neg):.3f}  (held {len(pos)}, dropped {len(neg)})")


if __name__ == "__main__":
    main()
