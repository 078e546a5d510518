#!/usr/bin/env python3
"""Prints an experiment's summary table (its table.csv, as rfcorr-eval combine --table writes it) as the
Markdown table the docs show: one row per method (per group and method for grouped runs), plain and
symmetric errors side by side (mean x 100, then
the share within 0.05 and within 0.10 of sqrt(area)).

    scripts/results_table.py results/tosca-quick/table.csv

docs/results.md shows the recorded tables of tests/e2e/golden this way, and a test (tests/python/test_docs.py)
checks that each one there is what this script prints from the file it names, so a rerun that records new
figures fails until the docs show them.
"""
import csv
import sys

# The methods in the order the docs list them, with the names the docs give them.
METHODS = [("forest", "forest (most likely labels)"), ("regularized", "forest + regularisation (paper Sec. 3)"),
           ("zoomout", "forest + regularisation + ZoomOut"), ("wks", "WKS affinity + regularisation"),
           ("unsupervised", "unsupervised (WKS functional map + ZoomOut)"),
           ("chosen", "chosen: ZoomOut or unsupervised, by confidence")]


def rows_of(path):
    with open(path, newline="") as f:
        return {(r["curve"], r["errors"]): r for r in csv.DictReader(f)}


def cell(row):
    return (f"{100 * float(row['mean']):.2f} / {100 * float(row['within_0.05']):.1f}% / "
            f"{100 * float(row['within_0.10']):.1f}%")


def render(path):
    """The Markdown table of `path`'s rows: the header, the rule and one line per method it holds."""
    rows = rows_of(path)
    lines = ["| method | plain: mean x 100 / within 0.05 / within 0.10 | "
             "symmetric: mean x 100 / within 0.05 / within 0.10 | evaluated points |",
             "|---|---|---|---:|"]
    # Curves of grouped runs are GROUP/METHOD: the ungrouped ones first, then each group in the table's order.
    groups = [""]
    for curve, _ in rows:
        group = curve.rsplit("/", 1)[0] if "/" in curve else ""
        if group not in groups:
            groups.append(group)
    for group in groups:
        for method, label in METHODS:
            curve = f"{group}/{method}" if group else method
            plain, sym = rows.get((curve, "plain")), rows.get((curve, "symmetric"))
            if plain is None:
                continue
            name = f"{group}: {label}" if group else label
            lines.append(f"| {name} | {cell(plain)} | {cell(sym) if sym else '-'} | {int(plain['vertices']):,} |")
    return lines


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: scripts/results_table.py TABLE.csv")
    print("\n".join(render(sys.argv[1])))
