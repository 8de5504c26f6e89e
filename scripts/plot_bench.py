#!/usr/bin/python3
"""Plot the speed-accuracy trade measured by `vvrt bench --csv FILE`.

Error (RMSE against the converged reference, log scale) against median render time (log
scale), one series per image size and early-termination setting, each point labelled with its
step in voxels. Writes a PNG. --peers adds the renderers measured by scripts/vtk_compare.sh in
its errors.json (VTK's fixed-point and GPU mappers, and vvrt's render of the same scene) as
single labelled points: their median time and their RMSE against vvrt's converged reference.

Usage:
    scripts/plot_bench.py bench.csv [-o bench.png] [--title TEXT] [--peers DIR/errors.json]
"""
import argparse
import csv
import math
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLUMNS = ("size", "step", "ert", "cutoff", "median_ms", "min_ms", "samples", "samples_per_second",
           "rmse", "max_abs", "psnr", "pixels_over_1", "fraction_over_1")
MARKERS = "osD^v<>ph*"
LINES = ("-", "--", ":", "-.")


def read_rows(path):
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            sys.exit("plot_bench: %s: missing column(s) %s (is it `vvrt bench --csv` output?)"
                     % (path, ", ".join(missing)))
        rows = []
        for n, r in enumerate(reader, start=2):
            try:
                rows.append({"size": r["size"], "step": float(r["step"]), "ert": r["ert"] == "on",
                             "cutoff": float(r["cutoff"]) if r["cutoff"] else None,
                             "median_ms": float(r["median_ms"]), "min_ms": float(r["min_ms"]),
                             "rmse": float(r["rmse"])})
            except ValueError as e:
                sys.exit("plot_bench: %s:%d: %s" % (path, n, e))
    if not rows:
        sys.exit("plot_bench: %s: no rows" % path)
    return rows


def read_peers(path):
    """(label, median ms, rmse) of each renderer in vtk_compare.sh's errors.json that was timed."""
    import json
    try:
        data = json.load(open(path))
        timing = data["timing"]
        errors = data["errors"]
    except (ValueError, KeyError, TypeError) as e:
        sys.exit("plot_bench: %s: not vtk_compare.sh's errors.json (%s)" % (path, e))
    key = {"vvrt": "vs", "vtk fixed": "fixed", "vtk gpu": "gpu"}
    peers = []
    for e in errors:
        t = timing.get(key.get(e.get("label"), ""), {})
        if t.get("median_ms") is not None and e.get("rmse") is not None:
            label = {"vvrt": "vvrt render (vtk_compare run)", "vtk fixed": "VTK fixed-point",
                     "vtk gpu": "VTK GPU (llvmpipe)"}[e["label"]]
            peers.append((label, float(t["median_ms"]), float(e["rmse"])))
    if not peers:
        sys.exit("plot_bench: %s: no timed renderer with an error" % path)
    return peers


def series_key(r):
    return (r["size"], "ERT off" if not r["ert"] else "ERT %g" % r["cutoff"])


def size_order(s):
    try:
        w, h = s.split("x")
        return int(w) * int(h)
    except ValueError:
        return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", help="output of vvrt bench --csv")
    ap.add_argument("-o", "--out", help="PNG to write (default: the CSV's name with .png)")
    ap.add_argument("--title", default=None)
    ap.add_argument("--peers", help="errors.json of scripts/vtk_compare.sh: its renderers as points")
    a = ap.parse_args()
    out = a.out or os.path.splitext(a.csv)[0] + ".png"
    rows = read_rows(a.csv)
    peers = read_peers(a.peers) if a.peers else []

    # An identical image has RMSE 0, which a log axis cannot show: pin it below the smallest error.
    positive = [r["rmse"] for r in rows if r["rmse"] > 0] + [p[2] for p in peers if p[2] > 0]
    floor = min(positive) / 3 if positive else 1e-6

    sizes = sorted({r["size"] for r in rows}, key=size_order)
    settings = sorted({series_key(r)[1] for r in rows}, key=lambda s: (s != "ERT off", s))
    fig, ax = plt.subplots(figsize=(9, 6), dpi=110)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for si, size in enumerate(sizes):
        for ei, setting in enumerate(settings):
            pts = sorted((r for r in rows if series_key(r) == (size, setting)), key=lambda r: -r["step"])
            if not pts:
                continue
            xs = [r["median_ms"] for r in pts]
            ys = [max(r["rmse"], floor) for r in pts]
            label = "%s, %s" % (size, setting) if len(sizes) > 1 else setting
            ax.plot(xs, ys, LINES[si % len(LINES)], marker=MARKERS[ei % len(MARKERS)],
                    color=colors[ei % len(colors)], label=label, markersize=6, linewidth=1.2)
            # Label each point by its step (without --full, each cutoff is a one-point series).
            for r, x, y in zip(pts, xs, ys):
                ax.annotate("%g" % r["step"], (x, y), textcoords="offset points", xytext=(4, 4), fontsize=7,
                            color=colors[ei % len(colors)])
    for pi, (label, ms, rmse) in enumerate(peers):
        ax.plot([ms], [max(rmse, floor)], "X*P"[pi % 3], color="black" if pi == 0 else colors[(pi + 5) % len(colors)],
                markersize=10, linestyle="none", label="%s: %.0f ms" % (label, ms))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("median render time (ms)")
    ax.set_ylabel("RMSE against the converged reference")
    ax.set_title(a.title or "speed-accuracy trade (points labelled by step, voxels)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    if not positive:
        ax.text(0.02, 0.02, "every image equals its reference (RMSE 0)", transform=ax.transAxes, fontsize=8)
    fig.tight_layout()

    # Atomic, as the project writes its outputs: a temporary file beside `out`, then renamed.
    folder = os.path.dirname(os.path.abspath(out))
    fd, tmp = tempfile.mkstemp(prefix=".plot_bench.", suffix=".png", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, format="png")
        os.replace(tmp, out)
    except BaseException:
        os.unlink(tmp)
        raise
    print("plot_bench: wrote %s (%d points, %d series)" % (out, len(rows), len(sizes) * len(settings)))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except OSError as e:
        sys.exit("plot_bench: %s: %s" % (getattr(e, "filename", "") or "", e.strerror or e))
