#!/usr/bin/env python3
"""How well a confidence rule separates failed maps from good ones, over experiments already run.

Reads every evaluation artifact (*.eval.h5) under the given experiment folders whose map carries a
confidence, takes the map's stored parts (the fraction of sample pairs agreeing and the orientation score)
and the evaluation's true share of points within 0.05, and reports, for the thresholds given, how many of
the failed maps (plain within 0.05 below --failed-below) the rule flags and how many of the others. A map
evaluated twice (the unsupervised maps an experiment shares between its runs, or a file hard-linked from one
experiment's folder into another's) counts once.

The rule is the one the stages apply (docs/confidence.md):
    value = ramp(pair agreement; agreement_bad, agreement_good) x ramp(orientation; orientation_bad, orientation_good)
flagged when value < warn_below. Run it to choose the thresholds; the stages' own flags are in the summaries.

    scripts/confidence_thresholds.py OUT/tosca OUT/faust_r OUT/kids ... [--agreement-bad 0.75]
"""
import argparse
import glob
import json
import os
import sys

try:
    import h5py
except ImportError:
    sys.exit("confidence_thresholds.py: needs h5py (apt install python3-h5py)")


def ramp(x, bad, good):
    if good <= bad:
        return 1.0
    return min(1.0, max(0.0, (x - bad) / (good - bad)))


def maps_of(folder):
    """(method, map path, plain within 0.05, pair agreement, orientation) per evaluated map with a confidence."""
    for path in sorted(glob.glob(os.path.join(folder, "**", "*.eval.h5"), recursive=True)):
        with h5py.File(path, "r") as ev:
            if "map_confidence" not in ev.attrs:
                continue
            within = float(ev.attrs["within_005"])
            inputs = json.loads(ev.attrs["inputs"])
            method = str(ev.attrs["label"]).split("/")[-1]
        map_path = inputs[0]["path"]
        if not os.path.exists(map_path):
            print(f"{path}: its map {map_path} is gone; skipped", file=sys.stderr)
            continue
        with h5py.File(map_path, "r") as m:
            if "confidence_pair_agreement" not in m.attrs:
                continue
            yield method, map_path, within, float(m.attrs["confidence_pair_agreement"]), float(m.attrs["confidence_orientation"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folders", nargs="+", help="experiment output folders (as given to rfcorr-plan --out)")
    ap.add_argument("--agreement-bad", type=float, default=0.75)
    ap.add_argument("--agreement-good", type=float, default=1.0)
    ap.add_argument("--orientation-bad", type=float, default=-0.1)
    ap.add_argument("--orientation-good", type=float, default=0.3)
    ap.add_argument("--warn-below", type=float, default=0.7)
    ap.add_argument("--failed-below", type=float, default=0.5, help="plain within 0.05 below which a map failed")
    a = ap.parse_args()
    seen = set()
    total = [0, 0, 0, 0]  # failed, failed flagged, good, good flagged
    by_method = {}
    print("| experiment | maps | failed | failed and flagged | good | good and flagged |")
    print("|---|---:|---:|---:|---:|---:|")
    for folder in a.folders:
        if not os.path.isdir(folder):
            sys.exit(f"confidence_thresholds.py: {folder}: not a folder")
        row = [0, 0, 0, 0]
        for method, map_path, within, agreement, orientation in maps_of(folder):
            stat = os.stat(map_path)
            identity = (stat.st_dev, stat.st_ino)
            if identity in seen:
                continue
            seen.add(identity)
            counts = by_method.setdefault(method, [0, 0, 0, 0])
            value = ramp(agreement, a.agreement_bad, a.agreement_good) * ramp(orientation, a.orientation_bad, a.orientation_good)
            flagged = value < a.warn_below
            failed = within < a.failed_below
            for r in (row, counts):
                r[0 if failed else 2] += 1
                r[1 if failed else 3] += flagged
        total = [t + r for t, r in zip(total, row)]
        print(f"| {os.path.basename(os.path.normpath(folder))} | {row[0] + row[2]} | {row[0]} | {row[1]} | {row[2]} | {row[3]} |")
    print(f"| all | {total[0] + total[2]} | {total[0]} | {total[1]} | {total[2]} | {total[3]} |")
    print("\n| method | maps | failed | failed and flagged | good | good and flagged |")
    print("|---|---:|---:|---:|---:|---:|")
    for method, r in sorted(by_method.items()):
        print(f"| {method} | {r[0] + r[2]} | {r[0]} | {r[1]} | {r[2]} | {r[3]} |")


if __name__ == "__main__":
    main()
