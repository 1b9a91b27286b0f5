#!/usr/bin/env python3
"""Markdown tables of the rmpkit benchmark suite from Google Benchmark's JSON (--benchmark_out).

    tools/benchmark_table.py out/benchmarks/*.json > out/benchmarks/results.md
    tools/benchmark_table.py --before OLD.json NEW.json...   # before / after of the benchmarks in both

Reads the median aggregate of every benchmark (run with --benchmark_repetitions; a run without repetitions is
read as its own median), prints one table per part of the suite and the real-time targets with met / missed.
Standard library only.
"""

import json
import re
import sys

STEP_TARGET_US = 20.0        # the full 7-DoF step with 10 obstacles, median, one core
ADAPTATION_SHARE_TARGET = 0.05  # task adaptation's share of the step it runs in


def load(paths):
    """name -> benchmark entry (the median aggregate), and the context of the file that ran first."""
    results, context = {}, None
    for path in paths:
        try:
            with open(path) as handle:
                data = json.load(handle)
        except (OSError, ValueError):  # a binary whose benchmarks a --benchmark_filter left out writes no results
            continue
        this = data.get("context", {})
        if context is None or this.get("date", "") < context.get("date", ""):
            context = this
        plain = {}
        for entry in data.get("benchmarks", []):
            name = re.sub(r"/manual_time$", "", entry.get("run_name", entry["name"]))
            if entry.get("run_type") == "aggregate":
                if entry.get("aggregate_name") == "median":
                    results[name] = entry
            else:
                plain.setdefault(name, entry)
        for name, entry in plain.items():
            results.setdefault(name, entry)
    return results, context


SCALE_TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def ns(entry):
    """The entry's real time per iteration in nanoseconds."""
    return entry["real_time"] * SCALE_TO_NS[entry.get("time_unit", "ns")]


def fmt_ns(value):
    """A duration in ns as '850 ns', '12.3 µs' or '4.56 ms'."""
    if value < 1e3:
        return f"{value:.0f} ns"
    if value < 1e6:
        return f"{value / 1e3:.3g} µs" if value < 1e5 else f"{value / 1e3:.0f} µs"
    return f"{value / 1e6:.3g} ms"


def pct(value):
    return f"{100.0 * value:.1f} %"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(cell) for cell in row) + " |" for row in rows]
    return "\n".join(lines)


def series(results, pattern):
    """(argument, entry) for every name matching pattern with one integer group, sorted by the argument."""
    found = []
    for name, entry in results.items():
        match = re.fullmatch(pattern, name)
        if match:
            found.append((int(match.group(1)), entry))
    return sorted(found, key=lambda item: item[0])


CORE = [
    ("kinematicsPass/planar_3link", "kinematics pass (all link poses, velocities, J̇v terms), planar 3-link"),
    ("kinematicsPass/panda", "kinematics pass, Panda (7 joints, 10 links)"),
    ("kinematicsPass/free_flyer", "kinematics pass, free-flying robot (floating base)"),
    ("frameJacobianAndJdot/panda_tcp", "frame Jacobian 6×7 + J̇v of the Panda TCP"),
    ("frameJacobianAndJdot/free_flyer_tip", "frame Jacobian 6×6 + J̇v of the free-flyer tool tip"),
    ("pandaReachStep/curvature_on", "step, Panda: hand target + joint damping + posture (C++ API), curvature on"),
    ("pandaReachStep/curvature_off", "same, curvature terms off"),
]

NEAR_ARM = [
    ("nearArmStep/self_only_capsules", "self-collision only (URDF cylinders as capsules)"),
    ("nearArmStep/world10_capsules", "same + 10 obstacles in the arm's workspace and a floor"),
    ("nearArmStep/world20_capsules", "same + 20 obstacles and a floor"),
    ("nearArmStep/world20_far_capsules", "same, the 20 obstacles 3 m away (culled)"),
    ("nearArmStep/world20_cylinders_fcl", "20 obstacles, URDF cylinders kept as cylinders (FCL)"),
    ("nearArmStep/full_step_world20_capsules", "20 obstacles + hand target + joint limits + joint damping"),
]

MISSIONS = [
    ("pandaObstaclesMission", "7-DoF arm reaching among 10 obstacles (2 s)"),
    ("inspectionMission/free_flyer", "inspection mission, free flyer (configs/inspection/free_flyer.yaml)"),
    ("inspectionMission/panda", "inspection mission, 7-DoF arm (configs/inspection/panda.yaml)"),
]


def counter(entry, key, default=float("nan")):
    value = entry.get(key, default)
    return value if isinstance(value, (int, float)) else default


def main(paths):
    results, context = load(paths)
    out = []
    load_avg = context.get("load_avg")
    out.append(f"Host: {context.get('host_name', '?')}, {context.get('num_cpus', '?')} CPUs at "
               f"{context.get('mhz_per_cpu', '?')} MHz; run {context.get('date', '?')}"
               + (f"; load average at the start of the run {', '.join(f'{x:.2f}' for x in load_avg)}" if load_avg else "")
               + ". Medians of the repetitions, real time.")

    targets = []

    # Real-time target first.
    step_on = results.get("pandaObstaclesStep/curvature_on")
    step_off = results.get("pandaObstaclesStep/curvature_off")
    out.append("\n### Full control steps\n")
    rows = []
    if step_on:
        rows.append(["7-DoF arm: target, posture, limits, damping, self-collision, 10 obstacles; fixed state",
                     fmt_ns(ns(step_on)), fmt_ns(ns(step_off)) if step_off else "", "", "", "", ""])
        targets.append(("full 7-DoF step with 10 obstacles, median ≤ 20 µs", fmt_ns(ns(step_on)),
                        ns(step_on) <= STEP_TARGET_US * 1e3))
    for prefix, label in MISSIONS:
        on = results.get(prefix + ("/curvature_on" if prefix == "pandaObstaclesMission" else "_curvature_on"))
        off = results.get(prefix + ("/curvature_off" if prefix == "pandaObstaclesMission" else "_curvature_off"))
        if not on:
            continue
        rows.append([label + "; closed loop, every step",
                     fmt_ns(counter(on, "step_p50_ns")), fmt_ns(counter(off, "step_p50_ns")) if off else "",
                     fmt_ns(counter(on, "step_mean_ns")), fmt_ns(counter(on, "step_p99_ns")),
                     pct(counter(on, "adaptation_share")) if "adaptation_share" in on else "–",
                     pct(counter(on, "operator_share")) if "operator_share" in on else "–"])
        if prefix == "pandaObstaclesMission":
            targets.append(("full 7-DoF step with 10 obstacles along a reaching motion, median ≤ 20 µs",
                            fmt_ns(counter(on, "step_p50_ns")), counter(on, "step_p50_ns") <= STEP_TARGET_US * 1e3))
        if "adaptation_share" in on:
            share = counter(on, "adaptation_share")
            targets.append((f"task adaptation ≤ 5 % of the step: {label}", pct(share), share <= ADAPTATION_SHARE_TARGET))
    if rows:
        out.append(table(["step", "median, curvature on", "median, curvature off", "mean", "99th percentile",
                          "adaptation", "operator"], rows))
    else:
        out.pop()  # no full-step results (a --benchmark_filter left them out)

    # Task adaptation.
    updates = dict(series(results, r"adaptationUpdate/policies:(\d+)"))
    steps = dict(series(results, r"adaptationStep/policies:(\d+)"))
    if updates:
        out.append("\n### Task adaptation (adapter/task_adaptation)\n")
        rows = []
        for n in sorted(updates):
            update = ns(updates[n])
            if n not in steps:
                rows.append([n, fmt_ns(update), "–", "–"])
                continue
            step = ns(steps[n])
            rows.append([n, fmt_ns(update), fmt_ns(step), pct(update / step)])
            targets.append((f"task adaptation ≤ 5 % of the step: {n} mission policies", pct(update / step),
                            update / step <= ADAPTATION_SHARE_TARGET))
        out.append(table(["mission policies", "update()", "the step it runs in", "share"], rows))

    # Core.
    out.append("\n### Kinematics and a small step (C++ API)\n")
    out.append(table(["benchmark", "median"], [[label, fmt_ns(ns(results[name]))] for name, label in CORE if name in results]))

    # Plugins.
    plugin_rows = []
    for name, entry in sorted(results.items()):
        match = re.fullmatch(r"evaluate/(.+)/((?:robot|vector):.+)", name)
        if match:
            size = entry.get("rows", entry.get("dim", ""))
            plugin_rows.append([f"`{match.group(1)}`", match.group(2).replace("robot:", "").replace("vector:", "ℝ^"),
                                f"{size:.0f}" if isinstance(size, (int, float)) else size, fmt_ns(ns(entry))])
    if plugin_rows:
        out.append("\n### evaluate() of every leaf policy and task map\n")
        out.append(table(["plugin", "parent", "rows / dim", "median"], plugin_rows))

    # Collision pairs.
    pairs = {}
    for name, entry in results.items():
        match = re.fullmatch(r"pair/(\w+)_vs_(\w+)", name)
        if match:
            pairs[(match.group(1), match.group(2))] = entry
    if pairs:
        bodies = ["sphere", "capsule", "box", "cylinder", "mesh"]
        obstacles = ["sphere", "capsule", "box", "cylinder", "plane", "mesh"]
        out.append("\n### map/collision per pair (8 pairs within the radius, time per pair; FCL marked)\n")
        rows = []
        for body in bodies:
            row = [f"body {body}"]
            for obstacle in obstacles:
                entry = pairs.get((body, obstacle))
                if not entry:
                    row.append("")
                    continue
                per_pair = counter(entry, "per_pair") * 1e9
                row.append(fmt_ns(per_pair) + ("" if counter(entry, "exact_share") >= 1.0 else " (FCL)"))
            rows.append(row)
        out.append(table(["", *[f"obstacle {o}" for o in obstacles]], rows))

    # Collision worlds.
    on = dict(series(results, r"roomCollisionStep/culling_on/obstacles:(\d+)"))
    off = dict(series(results, r"roomCollisionStep/culling_off/obstacles:(\d+)"))
    if on:
        out.append("\n### Collision step (map/collision + rmp/collision_avoidance, Panda) in a room of n obstacles\n")
        rows = []
        for n in sorted(on):
            rows.append([n, f"{counter(on[n], 'pairs'):.0f}", f"{counter(on[n], 'narrow_phase_pairs'):.0f}",
                         f"{counter(on[n], 'active_rows'):.0f}", fmt_ns(ns(on[n])),
                         fmt_ns(ns(off[n])) if n in off else ""])
        out.append(table(["obstacles", "pairs", "narrow phase (culling on)", "active rows", "culling on",
                          "culling off"], rows))

    near = [[label, fmt_ns(ns(results[name])), f"{counter(results[name], 'narrow_phase_pairs'):.0f}"]
            for name, label in NEAR_ARM if name in results]
    if near:
        out.append("\n### Collision step, issue #5's worlds (obstacles in the arm's workspace)\n")
        out.append(table(["tree", "median", "narrow-phase pairs"], near))

    # Scaling.
    for pattern, title, column in [
        (r"jointScaling/plain/joints:(\d+)", "Step against the number of joints: chain, tip target + posture + limits + damping", "joints"),
        (r"jointScaling/collision/joints:(\d+)", "Same + self-collision + a room of 10 obstacles", "joints"),
        (r"leafScaling/targets:(\d+)", "Step against the number of leaves: Panda, n position targets on their own point maps + damping", "targets"),
        (r"obstacleScaling/obstacles:(\d+)", "Step against the number of obstacles: the 7-DoF tree of the target in a room of n obstacles", "obstacles"),
    ]:
        found = series(results, pattern)
        if found:
            out.append(f"\n### {title}\n")
            out.append(table([column, "nodes", "median"], [[n, f"{counter(e, 'nodes'):.0f}", fmt_ns(ns(e))] for n, e in found]))

    if targets:
        out.append("\n### Targets (one core)\n")
        out.append(table(["target", "measured", ""], [[t, m, "met" if ok else "**missed**"] for t, m, ok in targets]))
    print("\n".join(out))


def compare(before_paths, after_paths):
    """Before / after table of every benchmark present in both: the time, or for whole runs the step's median,
    and the adaptation share where there is one."""
    before, _ = load(before_paths)
    after, _ = load(after_paths)
    rows = []
    for name in sorted(set(before) & set(after)):
        old, new = before[name], after[name]
        if "step_p50_ns" in new:
            old_ns, new_ns = counter(old, "step_p50_ns"), counter(new, "step_p50_ns")
            what = "step median"
        else:
            old_ns, new_ns = ns(old), ns(new)
            what = "time"
        share = ""
        if "adaptation_share" in new:
            share = f"{pct(counter(old, 'adaptation_share'))} → {pct(counter(new, 'adaptation_share'))}"
        rows.append([f"`{name}`", what, fmt_ns(old_ns), fmt_ns(new_ns), f"{old_ns / new_ns:.2f}×", share])
    print(table(["benchmark", "", "before", "after", "speed-up", "adaptation share"], rows))


if __name__ == "__main__":
    arguments = sys.argv[1:]
    if len(arguments) >= 3 and arguments[0] == "--before":
        compare([arguments[1]], arguments[2:])
    elif arguments and not arguments[0].startswith("--"):
        main(arguments)
    else:
        sys.exit("usage: benchmark_table.py RESULT.json... | --before OLD.json NEW.json...")
