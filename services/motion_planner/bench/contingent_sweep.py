#!/usr/bin/python3
"""Issue 16's uncertainty sweep (thesis Fig. 4.6): runs planner_bench for each planner and
sigma on a scene, writes the JSON lines, a PNG of the mean score P(pi) x validated success
against sigma, and the markdown table for BENCHMARKS.md.

  services/motion_planner/bench/contingent_sweep.py --bench build/bin/planner_bench \\
      --scene gripper-2d-tactile --runs 3 --time-limit 10 --out bench-out/gripper-2d-tactile
  services/motion_planner/bench/contingent_sweep.py --plot-only --out bench-out/gripper-2d-tactile

Needs Debian's python3-matplotlib (for /usr/bin/python3) for the plot; the table is written without it.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

SIGMAS_2D = [0.01, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5]
PLANNERS = ["concet", "concerrt", "ceet_b", "cerrt", "rrt_connect"]


def run(args):
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "runs.jsonl")
    with open(path, "w") as out:
        for sigma in args.sigmas:
            for planner in args.planners:
                cmd = [args.bench, "--scene", args.scene, "--planner", planner, "--runs", str(args.runs),
                       "--time-limit", str(args.time_limit), "--validate", str(args.validate),
                       "--sigma", str(sigma), "--seed", "1"]
                print(" ".join(cmd), file=sys.stderr, flush=True)
                res = subprocess.run(cmd, capture_output=True, text=True)
                if res.returncode != 0:
                    sys.exit("planner_bench failed: " + res.stderr)
                out.write(res.stdout)
                out.flush()
    return path


def load(out_dir):
    rows = []
    with open(os.path.join(out_dir, "runs.jsonl")) as f:
        for line in f:
            if line.strip():
                rows.append(json.loads(line))
    return rows


def summarize(rows):
    table = {}
    for r in rows:
        key = (r["planner"], r["sigma"])
        table.setdefault(key, []).append(r)
    return table


def markdown(table, planners, sigmas):
    lines = ["| planner | " + " | ".join("σ = %g" % s for s in sigmas) + " |",
             "| --- |" + " --- |" * len(sigmas)]
    for p in planners:
        cells = []
        for s in sigmas:
            runs = table.get((p, s), [])
            if not runs:
                cells.append("–")
                continue
            score = statistics.mean(r["score"] or 0.0 for r in runs)
            pp = statistics.mean(r["policy_success_probability"] for r in runs)
            cont = statistics.mean(r["contingencies"] for r in runs)
            solved = sum(1 for r in runs if r["solved"])
            cells.append("%.2f (P %.2f, %d/%d, %.0f c.)" % (score, pp, solved, len(runs), cont))
        lines.append("| %s | %s |" % (p, " | ".join(cells)))
    return "\n".join(lines) + "\n"


def plot(table, planners, sigmas, path, title):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("python3-matplotlib is not installed: no plot", file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for p in planners:
        xs, ys = [], []
        for s in sigmas:
            runs = table.get((p, s), [])
            if runs:
                xs.append(s)
                ys.append(statistics.mean(r["score"] or 0.0 for r in runs))
        ax.plot(xs, ys, marker="o", label=p)
    ax.set_xlabel("σ (initial and motion uncertainty)")
    ax.set_ylabel("score = P(π) × validated success")
    ax.set_ylim(-0.05, 1.05)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print("wrote " + path, file=sys.stderr)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default="build/bin/planner_bench")
    ap.add_argument("--scene", default="gripper-2d-tactile")
    ap.add_argument("--planners", nargs="+", default=PLANNERS)
    ap.add_argument("--sigmas", nargs="+", type=float, default=SIGMAS_2D)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--time-limit", type=float, default=10.0)
    ap.add_argument("--validate", type=int, default=200)
    ap.add_argument("--out", required=True)
    ap.add_argument("--plot-only", action="store_true", help="re-plot the runs.jsonl already in --out")
    args = ap.parse_args()
    if not args.plot_only:
        run(args)
    rows = load(args.out)
    table = summarize(rows)
    sigmas = sorted({r["sigma"] for r in rows})
    planners = [p for p in args.planners if any(r["planner"] == p for r in rows)]
    md = markdown(table, planners, sigmas)
    with open(os.path.join(args.out, "table.md"), "w") as f:
        f.write(md)
    print(md)
    plot(table, planners, sigmas, os.path.join(args.out, "score_vs_sigma.png"),
         "%s, %g s per plan" % (rows[0]["scene"], args.time_limit))


if __name__ == "__main__":
    main()
