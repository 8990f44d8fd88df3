#!/usr/bin/python3
"""Issue 16's experiments (thesis Sec. 4.3): for a scene, runs planner_bench and writes the JSON
lines, a table for BENCHMARKS.md and a PNG.

- gripper-2d-tactile (Fig. 4.6) and wam-container-force (Fig. 4.7): each planner at each
  sigma; the plot is the mean score (the replayed success of what each run returned, 0 when
  unsolved: the thesis' P(pi) N_succ / N) against sigma, and a second plot the contingent
  planners' mean P(pi) against planning time (Fig. 4.8), with its table at a few times.
- box-localization (Figs. 4.9-4.10): one policy per planner, replayed from the same start
  against the box displaced sideways; the plot is the hand's final lateral error per
  displacement.

  services/motion_planner/bench/contingent_sweep.py --bench build/bin/planner_bench \\
      --scene gripper-2d-tactile --runs 3 --out bench-out/gripper-2d-tactile
  services/motion_planner/bench/contingent_sweep.py --plot-only --out bench-out/gripper-2d-tactile
  services/motion_planner/bench/contingent_sweep.py --all --out bench-out/ch4   # all three

Time limits and sigmas default to the scene's (below). Needs Debian's python3-matplotlib (for
/usr/bin/python3) for the plots; the tables are written without it.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

PLANNERS = ["concet", "concerrt", "ceet_b", "cerrt", "rrt_connect"]
# Per scene: the sigmas swept, seconds per plan (issue 16: 10 s for the 2-D problem, 60 s for
# the 7-DOF one) and the x axis of the plot.
SCENES = {
    "gripper-2d-tactile": {"sigmas": [0.01, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5], "time_limit": 10.0,
                           "xlabel": "σ (initial and motion uncertainty)"},
    # sigma_motion of joints 1-6 (sigma_init is 0, Table 4.1). Our motion model's variance is
    # |dq| sigma^2 in radians; sigma = 0.1 already spreads the rod's tip by ~10 cm on the way
    # into the container, so the sweep stops there (the thesis' sigmas are in its own units).
    "wam-container-force": {"sigmas": [0.005, 0.01, 0.02, 0.05, 0.1], "time_limit": 60.0,
                            "xlabel": "σ_motion of joints 1-6 [rad/√rad]"},
    "box-localization": {"planners": ["concerrt", "rrt_connect"], "time_limit": 60.0,
                         "offsets": [-0.06, -0.04, -0.02, 0.0, 0.02, 0.04, 0.06],
                         "epsilon_goal": 0.035},  # the scene's, for the plot
}


def bench(args, scene, planner, extra):
    cmd = [args.bench, "--scene", scene, "--planner", planner, "--validate", str(args.validate), "--seed", "1"] + extra
    print(" ".join(cmd), file=sys.stderr, flush=True)
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        sys.exit("planner_bench failed: " + res.stderr)
    return res.stdout


def run(args, scene, cfg, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, "runs.jsonl")
    time_limit = str(args.time_limit or cfg["time_limit"])
    with open(path, "w") as out:
        if "offsets" in cfg:
            displace = []
            for x in cfg["offsets"]:
                displace += ["--displace", "box=%g,0,0" % x]
            for planner in args.planners or cfg["planners"]:
                out.write(bench(args, scene, planner, ["--runs", "1", "--time-limit", time_limit, "--exact-start"] +
                                displace))
                out.flush()
            return
        for sigma in args.sigmas or cfg["sigmas"]:
            for planner in args.planners or PLANNERS:
                out.write(bench(args, scene, planner, ["--runs", str(args.runs), "--time-limit", time_limit,
                                                       "--sigma", str(sigma)]))
                out.flush()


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


def pyplot():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        print("python3-matplotlib is not installed: no plot", file=sys.stderr)
        return None


def finish(fig, ax, title, path):
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print("wrote " + path, file=sys.stderr)


def plot_sweep(table, planners, sigmas, path, title, xlabel):
    plt = pyplot()
    if not plt:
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
    ax.set_xlabel(xlabel)
    ax.set_ylabel("score (replayed success, 0 unsolved)")
    ax.set_ylim(-0.05, 1.05)
    finish(fig, ax, title, path)


def p_at(run, t):
    """P(pi) of the best policy a run had after t seconds (its p_trace; 0 before the first)."""
    p = 0.0
    for when, value in run.get("p_trace", []):
        if when > t:
            break
        p = value
    return p


def anytime_markdown(table, planners, sigmas, times):
    lines = ["| planner, σ | " + " | ".join("P(π) after %g s" % t for t in times) + " |",
             "| --- |" + " --- |" * len(times)]
    for p in planners:
        for s in sigmas:
            runs = table.get((p, s), [])
            if runs and any("p_trace" in r for r in runs):
                cells = ["%.2f" % statistics.mean(p_at(r, t) for r in runs) for t in times]
                lines.append("| %s, %g | %s |" % (p, s, " | ".join(cells)))
    return "\n".join(lines) + "\n"


def plot_anytime(table, planners, sigmas, path, title, time_limit):
    plt = pyplot()
    if not plt:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    ts = [time_limit * k / 200.0 for k in range(201)]
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    styles = ["-", "--", ":", "-."]
    for i, p in enumerate(planners):
        for k, s in enumerate(sigmas):
            runs = [r for r in table.get((p, s), []) if "p_trace" in r]
            if runs:
                ax.plot(ts, [statistics.mean(p_at(r, t) for r in runs) for t in ts], styles[i % len(styles)],
                        color=colours[k % len(colours)], label="%s, σ = %g" % (p, s))
    ax.set_xlabel("planning time [s]")
    ax.set_ylabel("mean P(π) of the best policy so far")
    ax.set_ylim(-0.05, 1.05)
    finish(fig, ax, title, path)


def localization_markdown(rows):
    offsets = [d["offset"][0] for d in next(r for r in rows if r["solved"])["displaced"]]
    lines = ["| planner (P(π)) | " + " | ".join("%+g cm" % (100 * x) for x in offsets) + " |",
             "| --- |" + " --- |" * len(offsets)]
    for r in rows:
        if not r["solved"]:
            lines.append("| %s | not solved in %.0f s |" % (r["planner"], r["time_s"]))
            continue
        cells = []
        for d in r["displaced"]:
            lateral = [abs(e[0]) * 100 for e in d["tool_error_m"]]
            cells.append("%.0f %%, %.1f cm (max %.1f)" % (100 * d["success"], statistics.median(lateral),
                                                         max(lateral)))
        lines.append("| %s (%.2f) | %s |" % (r["planner"], r["policy_success_probability"], " | ".join(cells)))
    return "\n".join(lines) + "\n"


def plot_localization(rows, path, title, bound):
    plt = pyplot()
    if not plt:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for k, r in enumerate(rows):
        if not r["solved"]:
            continue
        xs, ys = [], []
        for d in r["displaced"]:
            for e in d["tool_error_m"]:
                xs.append(100 * d["offset"][0] + 0.3 * (k - 0.5))
                ys.append(100 * e[0])
        ax.plot(xs, ys, "o", alpha=0.5, label="%s (P(π) = %.2f)" % (r["planner"], r["policy_success_probability"]))
    ax.axhspan(-100 * bound, 100 * bound, color="green", alpha=0.1, label="goal region (ε_d)")
    ax.set_xlabel("box displacement [cm]")
    ax.set_ylabel("final hand − box lateral error [cm]")
    finish(fig, ax, title, path)


def experiment(args, scene, out_dir):
    cfg = SCENES.get(scene, SCENES["gripper-2d-tactile"])
    if not args.plot_only:
        run(args, scene, cfg, out_dir)
    rows = load(out_dir)
    if "offsets" in cfg:
        md = localization_markdown(rows)
        plot_localization(rows, os.path.join(out_dir, "error_vs_displacement.png"),
                          "%s, one policy, %d replays per displacement" % (scene, args.validate),
                          cfg["epsilon_goal"])
    else:
        table = summarize(rows)
        sigmas = sorted({r["sigma"] for r in rows})
        planners = [p for p in (args.planners or PLANNERS) if any(r["planner"] == p for r in rows)]
        time_limit = args.time_limit or cfg["time_limit"]
        md = markdown(table, planners, sigmas)
        plot_sweep(table, planners, sigmas, os.path.join(out_dir, "score_vs_sigma.png"),
                   "%s, %g s per plan" % (scene, time_limit), cfg["xlabel"])
        if any("p_trace" in r for r in rows):
            times = sorted({t for t in (1.0, 10.0, time_limit) if t <= time_limit})
            md += "\n" + anytime_markdown(table, planners, sigmas, times)
            plot_anytime(table, planners, sigmas, os.path.join(out_dir, "p_vs_time.png"),
                         "%s: P(π) while planning" % scene, time_limit)
    with open(os.path.join(out_dir, "table.md"), "w") as f:
        f.write(md)
    print(md)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default="build/bin/planner_bench")
    ap.add_argument("--scene", default="gripper-2d-tactile", help="one of: " + ", ".join(SCENES))
    ap.add_argument("--all", action="store_true", help="every scene above, each into --out/<scene>")
    ap.add_argument("--planners", nargs="+", help="default: all five (box-localization: concerrt, rrt_connect)")
    ap.add_argument("--sigmas", nargs="+", type=float, help="default: the scene's")
    ap.add_argument("--runs", type=int, default=3, help="plans per planner and sigma")
    ap.add_argument("--time-limit", type=float, help="seconds per plan (default: the scene's)")
    ap.add_argument("--validate", type=int, default=200, help="replays per plan (box-localization: per displacement)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--plot-only", action="store_true", help="re-plot the runs.jsonl already in --out")
    args = ap.parse_args()
    if args.all:
        for scene in SCENES:
            experiment(args, scene, os.path.join(args.out, scene))
    else:
        experiment(args, args.scene, args.out)


if __name__ == "__main__":
    main()
