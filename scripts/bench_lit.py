#!/usr/bin/python3
"""What lighting costs: lit against unlit renders of one scene, interleaved, with medians and mins.

Each round renders the scene lit and unlit (`vvrt render --frames F --warmup 1 --stats`, the order
alternating from round to round) with --vvrt and, when given, with --baseline too (the two
binaries alternating as well), so that before and after a change are timed in the same rounds
under the same load. Reports per binary the lit and unlit frame times (wall `render_ms` and the
process's CPU time `render_cpu_ms`, each the median of a round's frames), their median and min
over the rounds, and lit ÷ unlit of the medians; the load average before and after. Asserts
nothing: it prints figures (docs/performance.md quotes them).

Usage:
    scripts/bench_lit.py [--vvrt build/release/vvrt] [--baseline PATH] [--backend cpu|gl]
                         [--gl-filter hardware|exact] [--rounds 11] [--frames 5] [--size 512x512]
                         [--scene assets/scenes/default.json] [--json OUT.json] [-- EXTRA vvrt FLAGS]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def render(binary, lit, args, out_dir):
    stats = os.path.join(out_dir, "stats.json")
    cmd = [binary, "render", "--scene", args.scene, "--size", args.size, "--lighting", "on" if lit else "off",
           "--backend", args.backend, "--frames", str(args.frames), "--out", os.path.join(out_dir, "image.png"),
           "--stats", stats]
    if args.backend == "cpu":
        cmd += ["--warmup", "1"]
    else:
        cmd += ["--gl-filter", args.gl_filter]
    cmd += args.extra
    run = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if run.returncode != 0:
        sys.exit("bench_lit.py: %s failed (exit %d): %s" % (" ".join(cmd), run.returncode, run.stderr.strip()))
    with open(stats) as f:
        s = json.load(f)
    return float(s["render_ms"]), float(s.get("render_cpu_ms", float("nan")))


def summary(values):
    return statistics.median(values), min(values)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--vvrt", default=os.path.join(REPO, "build/release/vvrt"))
    p.add_argument("--baseline")
    p.add_argument("--backend", choices=("cpu", "gl"), default="cpu")
    p.add_argument("--gl-filter", choices=("hardware", "exact"), default="hardware")
    p.add_argument("--rounds", type=int, default=11)
    p.add_argument("--frames", type=int, default=5)
    p.add_argument("--size", default="512x512")
    p.add_argument("--scene", default=os.path.join(REPO, "assets/scenes/default.json"))
    p.add_argument("--json")
    p.add_argument("extra", nargs="*", help="more vvrt render flags (after --)")
    args = p.parse_args()
    if args.rounds < 1 or args.frames < 1:
        sys.exit("bench_lit.py: --rounds and --frames take a positive number")
    if args.backend == "gl" and args.frames < 3:
        # A process's first draw compiles llvmpipe's shader variant; the median of 3 or more leaves it out.
        sys.exit("bench_lit.py: --backend gl needs --frames 3 or more (the first draw compiles the shaders)")
    binaries = [("vvrt", args.vvrt)] + ([("baseline", args.baseline)] if args.baseline else [])
    for name, path in binaries:
        if not os.access(path, os.X_OK):
            sys.exit("bench_lit.py: --%s %s is not an executable" % (name, path))

    load_before = os.getloadavg()
    times = {(name, lit): {"wall": [], "cpu": []} for name, _ in binaries for lit in (True, False)}
    with tempfile.TemporaryDirectory(prefix="bench_lit_") as out_dir:
        for r in range(args.rounds):
            order = binaries if r % 2 == 0 else binaries[::-1]
            for name, path in order:
                for lit in ((True, False) if (r // 2) % 2 == 0 else (False, True)):
                    wall, cpu = render(path, lit, args, out_dir)
                    times[(name, lit)]["wall"].append(wall)
                    times[(name, lit)]["cpu"].append(cpu)
    load_after = os.getloadavg()

    print("%s backend%s, %s, %d rounds of %d frame(s); load average %.2f before, %.2f after" %
          (args.backend, "" if args.backend == "cpu" else " (%s)" % args.gl_filter, args.size, args.rounds,
           args.frames, load_before[0], load_after[0]))
    print("%-9s %-22s %-22s %-22s %-22s %s" % ("binary", "lit wall median (min)", "unlit wall", "lit CPU", "unlit CPU",
                                              "lit / unlit (wall, CPU)"))
    result = {"load_before": load_before[0], "load_after": load_after[0], "rounds": args.rounds, "binaries": {}}
    for name, _ in binaries:
        lw, uw = summary(times[(name, True)]["wall"]), summary(times[(name, False)]["wall"])
        lc, uc = summary(times[(name, True)]["cpu"]), summary(times[(name, False)]["cpu"])
        print("%-9s %-22s %-22s %-22s %-22s %.2fx, %.2fx" %
              (name, "%.1f (%.1f)" % lw, "%.1f (%.1f)" % uw, "%.1f (%.1f)" % lc, "%.1f (%.1f)" % uc, lw[0] / uw[0],
               lc[0] / uc[0]))
        result["binaries"][name] = {"lit": times[(name, True)], "unlit": times[(name, False)],
                                    "ratio_wall": lw[0] / uw[0], "ratio_cpu": lc[0] / uc[0]}
    if args.baseline:
        for lit in (True, False):
            print("vvrt / baseline, %s: wall %.3f, CPU %.3f" %
                  ("lit" if lit else "unlit",
                   summary(times[("vvrt", lit)]["wall"])[0] / summary(times[("baseline", lit)]["wall"])[0],
                   summary(times[("vvrt", lit)]["cpu"])[0] / summary(times[("baseline", lit)]["cpu"])[0]))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=1)


if __name__ == "__main__":
    main()
