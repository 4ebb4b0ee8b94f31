#!/usr/bin/python3
"""Benchmark report from a frogger-bench JSON (--json, ideally with --simulate).

Writes two figures like the FRoGGeR paper's:
  <out>_lnorm_hist.png   histogram of m*l* of converged grasps, pick successes vs failures
                         (shaky pickup; --protocol gravity for the six-gravity test), per method;
  <out>_time_cdf.png     empirical CDF of the total time per trial, one curve per method.
and prints the pick success per method and protocol.

    /usr/bin/python3 tests/bench/table1/plot_table1.py table1.json --out report/table1

Needs python3-matplotlib (Debian). Non-interactive backend: no display needed.
"""

import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path, encoding="utf-8") as stream:
        document = json.load(stream)
    if "trials" not in document or "methods" not in document:
        sys.exit(f"{path}: not a frogger-bench JSON (no 'trials' / 'methods')")
    return document


def picked(trial, protocol):
    simulation = trial.get("simulation")
    if simulation is None:
        return None
    if protocol == "gravity":
        return bool(simulation["gravity"]["success"])
    return bool(simulation["shaky_pickup"]["success"])


def lnorm_histogram(document, protocol, path):
    methods = document["methods"]
    figure, axes = plt.subplots(1, len(methods), figsize=(5 * len(methods), 3.6), squeeze=False)
    bins = [i / 20 for i in range(21)]
    for axis, method in zip(axes[0], methods):
        success, failure = [], []
        for trial in document["trials"]:
            if trial["method"] != method or not trial["converged"] or trial.get("l_norm") is None:
                continue
            outcome = picked(trial, protocol)
            if outcome is None:
                continue
            (success if outcome else failure).append(trial["l_norm"])
        axis.hist([success, failure], bins=bins, label=[f"success ({len(success)})", f"failure ({len(failure)})"],
                  color=["tab:green", "tab:red"], stacked=False)
        axis.set_title(f"{method}: m·l* of converged grasps ({protocol})")
        axis.set_xlabel("m·l*")
        axis.set_ylabel("grasps")
        axis.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def time_cdf(document, path):
    figure, axis = plt.subplots(figsize=(5.5, 3.6))
    for method in document["methods"]:
        times = sorted(t["total_time_s"] for t in document["trials"]
                       if t["method"] == method and t.get("total_time_s") is not None)
        if not times:
            continue
        fractions = [(i + 1) / len(times) for i in range(len(times))]
        axis.step(times, fractions, where="post", label=f"{method} ({len(times)} trials)")
    axis.set_xscale("log")
    axis.set_xlabel("total time per trial (s)")
    axis.set_ylabel("fraction of trials")
    axis.set_title("time to a feasible grasp (or the limit)")
    axis.grid(True, which="both", alpha=0.3)
    axis.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def print_pick_success(document):
    """Pick success over all trials (non-converged = failed) and over converged trials (the
    paper's Table I percentages); trials whose simulation failed are in neither denominator."""
    for method in document["methods"]:
        trials = [t for t in document["trials"] if t["method"] == method and "simulation_error" not in t]
        simulated = [t for t in trials if t.get("simulation") is not None]
        errors = sum(1 for t in document["trials"] if t["method"] == method and "simulation_error" in t)
        if not simulated:
            print(f"{method}: pick success not measured (run frogger-bench --simulate)")
            continue
        shaky = sum(picked(t, "shaky") for t in simulated)
        gravity = sum(picked(t, "gravity") for t in simulated)
        n, c = len(trials), len(simulated)
        print(f"{method}: pick success shaky pickup {shaky}/{n} ({100 * shaky / n:.1f}%), "
              f"six-gravity {gravity}/{n} ({100 * gravity / n:.1f}%) of all trials; "
              f"{shaky}/{c} ({100 * shaky / c:.1f}%) and {gravity}/{c} ({100 * gravity / c:.1f}%) of the "
              f"{c} converged grasps simulated" + (f"; {errors} simulation error(s)" if errors else ""))
    failures = document.get("failures", [])
    if failures:
        print(f"{len(failures)} failure(s) recorded by the run:")
        for f in failures:
            where = f["object"] + (f" / {f['method']}" if "method" in f else "") + \
                (f" trial {f['trial']}" if "trial" in f else "")
            print(f"  {where} ({f['stage']}): {f['reason']}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("bench_json", help="JSON written by frogger-bench --json")
    parser.add_argument("--out", default="table1", help="prefix of the PNG files (default: table1)")
    parser.add_argument("--protocol", choices=["shaky", "gravity"], default="shaky",
                        help="pick-success test for the histogram (default: shaky)")
    args = parser.parse_args()
    document = load(args.bench_json)
    # The prefix may name a folder that does not exist yet (report/table1).
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    lnorm_histogram(document, args.protocol, f"{args.out}_lnorm_hist.png")
    time_cdf(document, f"{args.out}_time_cdf.png")
    print_pick_success(document)
    print(f"wrote {args.out}_lnorm_hist.png, {args.out}_time_cdf.png")


if __name__ == "__main__":
    main()
