#!/usr/bin/env python3
"""A per_class experiment (pipelines/tosca-quick.json, tosca.json's form) run through the one-call Python path
instead of the staged pipeline: per class, rfcorr.Forest.train on its first train_count shapes (natural order,
as rfcorr-plan sorts them), rfcorr.match of every other shape to the first with its symmetry map computed by
match itself, rfcorr.evaluate of each method's map, with the pipeline's config overrides. It writes a table
in the form of the pipeline's table.csv (pooled over every evaluated vertex) and, given the pipeline's own
table.csv, the difference per method and error kind, exiting 1 when one exceeds --tolerance (in points).

    PYTHONPATH=build/python python3 experiments/onecall/onecall.py --pipeline pipelines/tosca-quick.json \\
        --data DATA/tosca --out results/tosca-quick-onecall --compare results/tosca-quick/table.csv
"""
import argparse
import csv
import json
import os
import re
import sys
import time

import numpy as np

import rfcorr


def natural_key(name):
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name)]


def class_of(name):
    return re.sub(r"\d+$", "", name)


def read_compare(path):
    rows = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            rows[(row["curve"], row["errors"])] = row
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--pipeline", required=True, help="a per_class pipeline (pipelines/NAME.json)")
    parser.add_argument("--data", required=True, help="the folder of the dataset's meshes (NAME.off)")
    parser.add_argument("--out", required=True, help="folder for table.csv and the per-test rows")
    parser.add_argument("--compare", help="the pipeline's table.csv, to compare with")
    parser.add_argument("--tolerance", type=float, default=0.1, help="points (default 0.1)")
    parser.add_argument("--classes", nargs="*", help="only these classes")
    args = parser.parse_args()

    pipeline = json.load(open(args.pipeline))
    if pipeline.get("protocol") != "per_class":
        sys.exit(args.pipeline + ": protocol is " + str(pipeline.get("protocol")) + ", this script runs per_class")
    config = pipeline.get("config", {})
    train_count = pipeline.get("train_count", 6)
    min_class = pipeline.get("min_class_size", train_count + 1)
    methods = [m for m in pipeline.get("methods", []) if m in ("forest", "regularized", "zoomout")]
    train_options = config.get("train", {})
    eval_options = config.get("eval", {})
    match_sections = {k: v for k, v in config.items() if k in ("fps", "gtmatch", "geodesics", "fmap", "refine",
                                                                 "predict", "symmetry")}
    names = sorted((f[:-4] for f in os.listdir(args.data) if f.endswith(".off")), key=natural_key)
    by_class = {}
    for n in names:
        by_class.setdefault(class_of(n), []).append(n)
    os.makedirs(args.out, exist_ok=True)
    rfcorr.set_quiet(True)
    errors = {(m, kind): [] for m in methods for kind in ("plain", "symmetric")}
    per_test = []
    start = time.time()
    for klass, members in by_class.items():
        if len(members) < min_class or (args.classes and klass not in args.classes):
            continue
        shapes = {n: rfcorr.Shape.read(os.path.join(args.data, n + ".off")) for n in members}
        train = members[:train_count]
        forest = rfcorr.Forest.train([shapes[n] for n in train], **train_options)
        reference = shapes[train[0]]
        for test in members[train_count:]:
            d = rfcorr.match(shapes[test], reference, forest, method="zoomout", return_details=True,
                             **match_sections)
            for m in methods:
                r = rfcorr.evaluate(d["map_" + m], reference, symmetry=d["sym"], **eval_options)
                errors[(m, "plain")].append(r["errors"])
                errors[(m, "symmetric")].append(r["errors_symmetric"])
                per_test.append((klass, test, m, r["mean"], r["within_005"], r["symmetric"]["mean"],
                                 r["symmetric"]["within_005"]))
            print(f"{test}: " + ", ".join(f"{m} {per_test[-len(methods) + i][4] * 100:.1f}/"
                                          f"{per_test[-len(methods) + i][6] * 100:.1f}" for i, m in enumerate(methods)) +
                  f" ({time.time() - start:.0f} s)", file=sys.stderr, flush=True)
    with open(os.path.join(args.out, "tests.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["class", "test", "curve", "mean", "within_0.05", "mean_symmetric", "within_0.05_symmetric"])
        w.writerows(per_test)
    compare = read_compare(args.compare) if args.compare else {}
    worst = 0.0
    with open(os.path.join(args.out, "table.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["curve", "errors", "vertices", "mean", "within_0.05", "within_0.10"])
        for (m, kind), parts in errors.items():
            e = np.concatenate(parts)
            row = [m, kind, len(e), e.mean(), np.mean(e <= 0.05), np.mean(e <= 0.10)]
            w.writerow(row)
            line = f"{m:12s} {kind:9s} {len(e):6d} points: mean x 100 {100 * e.mean():6.2f}, within 0.05 {100 * row[4]:5.1f}%"
            if (m, kind) in compare:
                p = compare[(m, kind)]
                diff = 100 * (row[4] - float(p["within_0.05"]))
                worst = max(worst, abs(diff))
                line += (f"; pipeline {100 * float(p['within_0.05']):5.1f}% ({p['vertices']} points), "
                         f"difference {diff:+.2f} points")
            print(line)
    print(f"wall time {time.time() - start:.0f} s")
    if compare and worst > args.tolerance:
        print(f"largest difference {worst:.2f} points exceeds {args.tolerance}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
