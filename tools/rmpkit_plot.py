#!/usr/bin/env python3
"""PNG figures of an rmpkit run (DIR/log.csv, DIR/summary.json) or study (DIR/study.csv, DIR/runs/).

Called by `rmpkit plot DIR [--out DIR] [--transition FROM-TO]`; the columns it reads are described in
docs/config.md ("Outputs of rmpkit run"). Exit codes as rmpkit's: 0 success, 2 bad input, 1 internal failure.
"""
import argparse
import csv
import json
import math
import os
import re
import sys

EXIT_BAD_INPUT = 2
INSTALL_HINT = "install Debian's python3-matplotlib (apt-get install python3-matplotlib)"

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
except ImportError as missing:
    print(f"rmpkit plot: error: {missing}; {INSTALL_HINT}", file=sys.stderr)
    sys.exit(EXIT_BAD_INPUT)


class BadInput(Exception):
    """A directory or file that is not an rmpkit output: exit code 2."""


# Units of a target's goal error by the type of the task map above it (the leaf's space).
METRE_MAPS = {"map/cylinder_chart", "map/plane_chart", "map/link_point", "map/frame_position", "map/pose",
              "map/collision", "map/distance"}
RADIAN_MAPS = {"map/joint_subset", "map/frame_orientation", "map/surface_orientation", "map/axis"}
DPI = 100
# Symbols of named task-map coordinates (summary.json's nodes[path].coordinates): (symbol, what it is). The
# unrolled cylinder chart is (v_S, z_W): the arc length on the surface and the height in the world.
COORDINATE_SYMBOLS = {
    ("map/cylinder_chart", "arc"): ("v_S", "arc length on the surface"),
    ("map/cylinder_chart", "height"): ("z_W", "height"),
    ("map/cylinder_chart", "distance"): ("d", "distance from the surface"),
    ("map/plane_chart", "u"): ("u", "along u"),
    ("map/plane_chart", "v"): ("v", "along v"),
    ("map/plane_chart", "distance"): ("d", "distance from the plane"),
}


def short(path):
    """A tree path without its /tree/ prefix, for legends."""
    return path[len("/tree/"):] if path.startswith("/tree/") else path


def coordinate(summary, path, index):
    """(short name, long name) of coordinate `index` of task map `path`: 'v_S' and 'v_S: arc length on the surface'
    for a cylinder chart's arc; the map's own name for it ('tool x'), or 'chart[0]' if the map names none."""
    node = summary.get("nodes", {}).get(path, {})
    names = node.get("coordinates") or []
    if index >= len(names):
        return f"{short(path)}[{index}]", f"{short(path)}[{index}]"
    symbol = COORDINATE_SYMBOLS.get((node.get("type"), names[index]))
    if symbol:
        return symbol[0], f"{symbol[0]}: {symbol[1]}"
    return f"{short(path)} {names[index]}", f"{short(path)} {names[index]}"


DECIMAL = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")  # a number as rmpkit writes it
TEXT_COLUMN_PREFIXES = ("status/",)  # log.csv's only columns of words (docs/config.md); every other is numbers


def excerpt(text):
    """A cell as a message quotes it: whole when short, else its start and its length."""
    return repr(text) if len(text) <= 40 else repr(text[:30] + "…") + f" ({len(text)} characters)"


def read_log(path):
    """log.csv as {column: numpy array}; the text columns (status/) are left out. A row of the wrong length or a
    cell that is not a number is an error at its line: a log that cannot be read whole is not drawn in part."""
    try:
        with open(path, newline="", encoding="utf-8") as file:
            rows = list(csv.reader(file))
    except (OSError, UnicodeDecodeError) as error:
        raise BadInput(f"{path}: cannot read the log: {error}")
    if not rows or not rows[0] or rows[0][0] != "t":
        raise BadInput(f"{path}: not an rmpkit log (the header does not start with 't')")
    header, body = rows[0], rows[1:]
    if not body:
        raise BadInput(f"{path}:2: the log has no rows")
    numeric = [i for i, name in enumerate(header) if not name.startswith(TEXT_COLUMN_PREFIXES)]
    values = np.empty((len(body), len(numeric)))
    for line, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise BadInput(f"{path}:{line}: {len(row)} cells where the header has {len(header)} (a cut or edited log?)")
        for k, index in enumerate(numeric):
            cell = row[index]
            # What rmpkit writes: decimal numbers, and nan/inf for a value that left the doubles (float() would also
            # take '1_0', ' 1' and 'infinity').
            if not (DECIMAL.fullmatch(cell) or cell in ("nan", "inf", "-inf")):
                raise BadInput(f"{path}:{line}: column '{header[index]}': {excerpt(cell)} is not a number")
            values[line - 2, k] = float(cell)
    return {header[index]: values[:, k] for k, index in enumerate(numeric)}


def read_json(path):
    try:
        with open(path) as file:
            return json.load(file)
    except (OSError, ValueError) as error:
        raise BadInput(f"{path}: cannot read the summary: {error}")


def make_output_directory(out_dir):
    """Creates the figures' folder (after the inputs are read: nothing is made for input that is refused)."""
    try:
        os.makedirs(out_dir, exist_ok=True)
    except OSError as error:
        raise BadInput(f"--out: {out_dir!r} cannot be an output directory: {error.strerror}")


def save(figure, out_dir, name, written):
    path = os.path.join(out_dir, name)
    figure.savefig(path, dpi=DPI)
    plt.close(figure)
    written.append(path)


def legend(axes, count):
    """A legend beside the axes, in columns if there are many entries."""
    axes.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", ncol=1 if count <= 12 else 2,
                frameon=False)


def colour(index):
    return plt.get_cmap("tab10")(index % 10)


# ---------------------------------------------------------------------------------------------------- a run

def joint_panels(log, summary):
    """(title, y label, [(column, label, limits or None)]) for positions and velocities, by kind of coordinate."""
    limits = summary.get("joint_limits", {})
    q_names = [c[2:] for c in log if c.startswith("q/")]
    v_names = [c[3:] for c in log if c.startswith("qd/")]
    joints = [n for n in q_names if n in limits]
    units = {"m" if limits[n]["type"] == "prismatic" else "rad" for n in joints}
    unit = " or ".join(sorted(units)) if units else "rad"
    vunit = " or ".join(f"{u}/s" for u in sorted(units)) if units else "rad/s"
    panels = []
    if joints:
        panels.append(("Joint positions and their URDF limits (dashed)", f"q ({unit})",
                       [(f"q/{n}", n, (limits[n]["lower"], limits[n]["upper"])) for n in joints]))
    base_p = [n for n in q_names if n not in limits and n.rsplit("/", 1)[-1] in ("x", "y", "z")]
    base_r = [n for n in q_names if n not in limits and n.rsplit("/", 1)[-1] in ("qw", "qx", "qy", "qz")]
    if base_p:
        panels.append(("Floating base position", "position (m)", [(f"q/{n}", n, None) for n in base_p]))
    if base_r:
        panels.append(("Floating base orientation (unit quaternion)", "component (1)",
                       [(f"q/{n}", n, None) for n in base_r]))
    vjoints = [n for n in v_names if n in limits]
    if vjoints:
        panels.append(("Joint velocities and their URDF limits ±v_max (dashed)", f"q̇ ({vunit})",
                       [(f"qd/{n}", n, (-limits[n]["velocity"] if limits[n]["velocity"] is not None else None,
                                        limits[n]["velocity"])) for n in vjoints]))
    base_v = [n for n in v_names if n not in limits and n.rsplit("/", 1)[-1] in ("vx", "vy", "vz")]
    base_w = [n for n in v_names if n not in limits and n.rsplit("/", 1)[-1] in ("wx", "wy", "wz")]
    if base_v:
        panels.append(("Floating base linear velocity", "velocity (m/s)", [(f"qd/{n}", n, None) for n in base_v]))
    if base_w:
        panels.append(("Floating base angular velocity", "angular velocity (rad/s)",
                       [(f"qd/{n}", n, None) for n in base_w]))
    return panels


def plot_joints(log, summary, out_dir, written):
    panels = joint_panels(log, summary)
    if not panels:
        return
    t = log["t"]
    figure, axes = plt.subplots(len(panels), 1, figsize=(10, 2.6 * len(panels) + 0.6), sharex=True, squeeze=False)
    for ax, (title, ylabel, lines) in zip(axes[:, 0], panels):
        for k, (column, label, bounds) in enumerate(lines):
            ax.plot(t, log[column], color=colour(k), label=label, linewidth=1.2)
            for bound in bounds or ():
                if bound is not None and math.isfinite(bound):
                    ax.axhline(bound, color=colour(k), linestyle="--", linewidth=0.8, alpha=0.7)
        if any(bounds for _, _, bounds in lines):
            ax.plot([], [], color="0.4", linestyle="--", linewidth=0.8, label="URDF limit (joint's colour)")
        ax.set_title(title, fontsize="medium")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        legend(ax, len(lines) + 1)
    axes[-1, 0].set_xlabel("time t (s)")
    figure.suptitle(f"Joint state of {summary.get('robot', 'the robot')} ({os.path.basename(summary.get('config', ''))})")
    figure.tight_layout()
    save(figure, out_dir, "joints.png", written)


def error_unit(path, summary):
    nodes = summary.get("nodes", {})
    if nodes.get(path, {}).get("type") == "rmp/orientation_target":
        return "rad"
    parent = path.rsplit("/", 1)[0]
    if parent == "/tree":
        return "rad or m"
    parent_type = nodes.get(parent, {}).get("type", "")
    if parent_type in METRE_MAPS:
        return "m"
    if parent_type in RADIAN_MAPS:
        return "rad"
    return "task units"


def plot_errors(log, summary, out_dir, written):
    paths = [c[len("error"):] for c in log if c.startswith("error/")]
    if not paths:
        return
    by_unit = {}
    for path in paths:
        by_unit.setdefault(error_unit(path, summary), []).append(path)
    targets = summary.get("targets", {})
    t = log["t"]
    figure, axes = plt.subplots(len(by_unit), 1, figsize=(10, 3.2 * len(by_unit) + 0.6), sharex=True, squeeze=False)
    for ax, (unit, group) in zip(axes[:, 0], sorted(by_unit.items())):
        for k, path in enumerate(group):
            error = np.maximum(log["error" + path], 1e-9)
            ax.semilogy(t, error, color=colour(k), label=short(path), linewidth=1.2)
            tolerance = targets.get(path, {}).get("tolerance")
            if tolerance:
                ax.axhline(tolerance, color=colour(k), linestyle=":", linewidth=0.8)
        ax.set_title(f"Goal error of the targets in {unit} (dotted: reach tolerance)", fontsize="medium")
        ax.set_ylabel(f"‖x* − x‖ ({unit})")
        ax.grid(alpha=0.3)
        legend(ax, len(group))
    axes[-1, 0].set_xlabel("time t (s)")
    figure.suptitle("Target errors over time")
    figure.tight_layout()
    save(figure, out_dir, "errors.png", written)


def operator_turns(log):
    """(t, task) where the simulated operator turns to a new task, if logged."""
    if "operator/task" not in log:
        return []
    task, t = log["operator/task"], log["t"]
    return [(t[i], int(task[i])) for i in range(len(task)) if task[i] >= 0 and (i == 0 or task[i] != task[i - 1])]


def input_labels(summary, dim):
    """'u[0]: v_S', ... from the input space's coordinates ('/tree/chart[0]') and the maps' coordinate names."""
    labels = []
    for i, label in enumerate((summary.get("input_space") or [])[:dim]):
        path, _, index = label.rpartition("[")
        labels.append(f"u[{i}]: {coordinate(summary, path, int(index[:-1]))[0]}" if path and index[:-1].isdigit()
                      else f"u[{i}]: {short(label)}")
    return labels + [f"u[{i}]" for i in range(len(labels), dim)]


def mark_turns(ax, turns, label):
    for k, (time, task) in enumerate(turns):
        ax.axvline(time, color="0.5", linewidth=0.7, linestyle="--")
        if label:
            ax.annotate(f"→{task}", (time, 1.0), xycoords=("data", "axes fraction"), fontsize="x-small",
                        xytext=(2, -10), textcoords="offset points", color="0.35")


def mission_groups(log, summary, policies):
    """[(name, [paths])]: by the adapter's logged conflict group (group/<path>, task adaptation), else by the YAML's
    group attribute, else one group of all mission policies."""
    nodes = summary.get("nodes", {})
    if all("group" + p in log for p in policies):
        by_index = {}
        for path in policies:
            by_index.setdefault(int(log["group" + path][-1]), []).append(path)
        groups = []
        for index, paths in sorted(by_index.items()):
            given = {nodes.get(p, {}).get("group", "") for p in paths}
            groups.append((given.pop() if len(given) == 1 and "" not in given else f"group {index}", paths))
        return groups
    by_name = {}
    for path in policies:
        by_name.setdefault(nodes.get(path, {}).get("group", ""), []).append(path)
    if len(by_name) == 1 and "" in by_name:
        return [("all mission policies", policies)]
    return [(name or "no group", paths) for name, paths in by_name.items()]


def plot_adaptation(log, summary, out_dir, written):
    nodes = summary.get("nodes", {})
    policies = [c[1:] for c in log if c.startswith("P/")]
    if not policies:  # another adapter, or none: the mission leaves' weights
        policies = [p for p, n in nodes.items() if n.get("mission") and n.get("kind") == "leaf" and "weight" + p in log]
    if not policies or not any(c.startswith("u/") for c in log):
        return
    groups = mission_groups(log, summary, policies)
    has_p = any("P" + p in log for p in policies)
    # Sota (adapter/ds_belief) logs a belief per task, b/<task index>, and b/null, instead of likelihoods.
    beliefs = sorted((c for c in log if c.startswith("b/") and c[2:].isdigit()), key=lambda c: int(c[2:]))
    rows = len(groups) * (2 if has_p else 1) + (1 if beliefs else 0) + 1
    t = log["t"]
    turns = operator_turns(log)
    figure, axes = plt.subplots(rows, 1, figsize=(10, 2.0 * rows + 0.8), sharex=True, squeeze=False)
    panels = []  # (title, y label, [(column, label, style)])
    for name, paths in groups:
        panels.append((f"α_i, {name}", "weight α (1)", [("weight" + p, short(p), "-") for p in paths]))
        if has_p:
            panels.append((f"P_i, {name}", "likelihood P (1)", [("P" + p, short(p), "-") for p in paths]))
    if beliefs:
        lines = [(c, f"task {c[2:]}", "-") for c in beliefs]
        if "b/null" in log:
            lines.append(("b/null", "null task", ":"))
        panels.append(("b_k, belief in task k (adapter/ds_belief; it sets the weights α of task k's policies)",
                       "belief b (1)", lines))
    for row, (title, ylabel, lines) in enumerate(panels):
        ax = axes[row, 0]
        for k, (column, label, style) in enumerate(lines):
            if column in log:
                ax.plot(t, log[column], color="0.2" if style == ":" else colour(k), linestyle=style, label=label,
                        linewidth=1.2)
        mark_turns(ax, turns, row == 0)
        ax.set_title(title, fontsize="medium")
        ax.set_ylabel(ylabel)
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
        legend(ax, len(lines))
    ax = axes[len(panels), 0]
    u_columns = sorted((c for c in log if c.startswith("u/")), key=lambda c: int(c[2:]))
    for k, (column, label) in enumerate(zip(u_columns, input_labels(summary, len(u_columns)))):
        ax.plot(t, log[column], color=colour(k), label=label, linewidth=1.0)
    mark_turns(ax, turns, False)
    ax.set_title("Operator's input u_H" + (" (dashed: the operator turns to a task)" if turns else ""),
                 fontsize="medium")
    ax.set_ylabel("u_H (1 = full push)")
    ax.set_xlabel("time t (s)")
    ax.grid(alpha=0.3)
    legend(ax, len(u_columns))
    if has_p:
        what = "Task adaptation: weights α and likelihoods P of the mission policies"
    elif beliefs:
        what = "Sota (adapter/ds_belief): weights α of the mission policies and beliefs b of the tasks"
    else:
        what = "Weights α of the mission policies"
    figure.suptitle(what + ", with the operator's input")
    figure.tight_layout()
    save(figure, out_dir, "adaptation.png", written)


def chart_maps(log, summary):
    """Task maps with logged coordinates (x/<path>[i]) and targets with goals below them: {path: (dims, targets)}."""
    coordinates = {}
    for column in log:
        if column.startswith("x/") and column.endswith("]") and "[" in column:
            path, index = column[1:].rsplit("[", 1)
            coordinates.setdefault(path, []).append(int(index[:-1]))
    charts = {}
    for path, dims in coordinates.items():
        goals = {p: target["goal"] for p, target in summary.get("targets", {}).items()
                 if p.rsplit("/", 1)[0] == path and len(target.get("goal") or []) > max(dims)}
        if len(dims) >= 2 and goals:
            charts[path] = (sorted(dims), goals)
    return charts


def plot_chart(log, summary, out_dir, written):
    charts = chart_maps(log, summary)
    if not charts:
        return
    nodes = summary.get("nodes", {})
    figure, axes = plt.subplots(1, len(charts), figsize=(7.5 * len(charts), 5.5), squeeze=False)
    for ax, (path, (dims, goals)) in zip(axes[0, :], sorted(charts.items())):
        a, b = dims[0], dims[1]
        x, y = log[f"x{path}[{a}]"], log[f"x{path}[{b}]"]
        ax.plot(x, y, color="0.25", linewidth=1.2, label="tool path", zorder=2)
        targets = summary.get("targets", {})
        for k, (target, goal) in enumerate(sorted(goals.items())):
            ax.plot(goal[a], goal[b], "*", markersize=13, color=colour(k), label=f"{short(target)} goal", zorder=3)
            tolerance = targets[target].get("tolerance") or 0.0
            if tolerance > 0:  # the reach tolerance, to scale (often hidden by the star)
                ax.add_patch(plt.Circle((goal[a], goal[b]), tolerance, fill=False, color=colour(k)))
            ax.annotate(target.rsplit("/", 1)[-1], (goal[a], goal[b]), xytext=(6, 6), textcoords="offset points",
                        fontsize="small")
        # Start and end on top of the goals (a run may start and end at one).
        ax.plot(x[0], y[0], "o", markersize=11, markerfacecolor="none", markeredgecolor="tab:green",
                markeredgewidth=2, label="start", zorder=4)
        ax.plot(x[-1], y[-1], "x", markersize=9, color="tab:red", markeredgewidth=2, label="end", zorder=5)
        kind = nodes.get(path, {}).get("type", "task map")
        unit = "m" if kind in METRE_MAPS else "task units"
        (x_name, x_long), (y_name, y_long) = coordinate(summary, path, a), coordinate(summary, path, b)
        ax.set_xlabel(f"{x_long} ({unit})")
        ax.set_ylabel(f"{y_long} ({unit})")
        surface = "the unrolled surface chart" if kind == "map/cylinder_chart" else "the chart"
        ax.set_title(f"Tool path on {surface} ({x_name}, {y_name}) of {short(path)} ({kind}),\nwith the task targets' "
                     "goals", fontsize="medium")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
        legend(ax, len(goals) + 3)
    figure.tight_layout()
    save(figure, out_dir, "chart.png", written)


def plot_clearance(log, summary, out_dir, written):
    if "metric/min_clearance_m" not in log:
        return
    t, clearance = log["t"], log["metric/min_clearance_m"]
    figure, ax = plt.subplots(figsize=(10, 4))
    ax.plot(t, clearance, color="tab:blue", label="minimum clearance over the checked pairs (logged steps)")
    ax.axhline(0.0, color="tab:red", linewidth=1.0, label="contact (0 m)")
    smallest = summary.get("min_clearance_m")
    if smallest is not None and math.isfinite(smallest):
        pair = " ~ ".join(summary.get("closest_pair", []))
        ax.axhline(smallest, color="tab:orange", linestyle=":", linewidth=1.2,
                   label=f"run minimum over every step {smallest:.4f} m ({pair})")
    if np.isfinite(clearance).any():
        k = int(np.nanargmin(clearance))
        ax.plot(t[k], clearance[k], "v", color="tab:orange", label=f"smallest logged, t = {t[k]:.2f} s")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("signed distance (m)")
    ax.set_title("Minimum clearance over time (collision avoidance)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, frameon=False)
    figure.tight_layout()
    save(figure, out_dir, "clearance.png", written)


def plot_run(run_dir, out_dir):
    log_path, summary_path = os.path.join(run_dir, "log.csv"), os.path.join(run_dir, "summary.json")
    for path in (log_path, summary_path):
        if not os.path.isfile(path):
            raise BadInput(f"{run_dir}: no {os.path.basename(path)}: expected a run's output (rmpkit run FILE --out "
                           "DIR) or a study's (study.csv)")
    log, summary = read_log(log_path), read_json(summary_path)
    make_output_directory(out_dir)
    written = []
    for plot in (plot_joints, plot_errors, plot_adaptation, plot_chart, plot_clearance):
        plot(log, summary, out_dir, written)
    if not written:
        raise BadInput(f"{log_path}: none of its columns is one rmpkit plot draws (q/, error/, weight/, u_H/, "
                       "min_clearance_m, ...); nothing written")
    return written


# -------------------------------------------------------------------------------------------------- a study

def finite_decimal(cell):
    """Whether a cell is a finite number written in decimal (what rmpkit writes; no 0x, inf, nan, _ or spaces)."""
    return DECIMAL.fullmatch(cell) is not None and math.isfinite(float(cell))


def study_cell_problem(cell, kind, missing):
    """Why a study.csv cell does not fit its column's kind (key, flag, figure), or None."""
    if kind == "flag":
        return None if cell in ("", "0", "1") else "expected 0 or 1 (or nothing)"
    if kind == "figure":
        return None if cell == "" or finite_decimal(cell) else "expected a finite number (or nothing)"
    if cell == missing or finite_decimal(cell):
        return None
    return "expected a finite number" + (f" or {missing!r}" if missing else "")


def read_study(path):
    """study.csv as a list of {column: cell}; every cell checked against its column (study.columns.json beside it,
    else the columns every study has): a table that cannot be read whole is not drawn in part."""
    rows, header = [], []
    try:
        with open(path, newline="", encoding="utf-8") as file:
            reader = csv.reader(file)
            header = next(reader, [])
            for line, cells in enumerate(reader, start=2):
                if len(cells) != len(header):
                    raise BadInput(f"{path}:{line}: {len(cells)} cells where the header has {len(header)}")
                rows.append((line, dict(zip(header, cells))))
    except (OSError, UnicodeDecodeError) as error:
        raise BadInput(f"{path}: cannot read the study table: {error}")
    needed = {"method", "seed", "from", "to", "t_conv_pos_s", "t_conv_rot_s"}
    if not rows or not needed <= set(header):
        raise BadInput(f"{path}: not a study table (needs the columns {', '.join(sorted(needed))})")
    described = os.path.join(os.path.dirname(path) or ".", "study.columns.json")
    columns = read_json(described).get("columns", []) if os.path.isfile(described) else []
    for line, row in rows:
        for name in ("run", "seed"):
            if name in row and not row[name].isdigit():
                raise BadInput(f"{path}:{line}: column '{name}': {excerpt(row[name])}, expected a whole number")
        for column in columns:
            cell = row.get(column.get("name"), "")
            problem = study_cell_problem(cell, column.get("kind"), column.get("missing", ""))
            if problem:
                raise BadInput(f"{path}:{line}: column '{column.get('name')}': {excerpt(cell)}, {problem}")
    return [row for _, row in rows]


def study_axes(study_dir):
    """The study's sweep axes and the pooled ones, from study.columns.json beside study.csv (none if absent)."""
    described = os.path.join(study_dir, "study.columns.json")
    if not os.path.isfile(described):
        return [], []
    meta = read_json(described)
    return meta.get("axes", []), meta.get("pooled", [])


def transition_name(row):
    return f"{row['from']} → {row['to']}"


def unique(values):
    return list(dict.fromkeys(values))


def robots_of(rows):
    """The study's robots in order (a study.csv without the robot column: one unnamed robot)."""
    return unique(r.get("robot", "") for r in rows)


def values_of(rows, column):
    return [float(r[column]) for r in rows if r.get(column) not in ("", None)]


def plot_study_convergence(rows, out_dir, written):
    """Box plots of t_conv per method and transition: a position and a rotation panel per robot. With many
    transitions (every ordered pair) they are pooled: one box per method."""
    methods = unique(r["method"] for r in rows)
    robots = robots_of(rows)
    seeds = len(unique(r["seed"] for r in rows))
    pooled = max(len(unique(transition_name(r) for r in rows if r.get("robot", "") == robot)) for robot in robots) > 8
    most = 1 if pooled else max(len(unique(transition_name(r) for r in rows if r.get("robot", "") == robot))
                                for robot in robots)
    panels = [(robot, column, part) for robot in robots
              for column, part in (("t_conv_pos_s", "position"), ("t_conv_rot_s", "rotation"))]
    figure, axes = plt.subplots(len(panels), 1, figsize=(max(9.0, 0.32 * most * len(methods) + 2.5),
                                                          3.4 * len(panels) + 0.8), squeeze=False)
    width = 0.8 / len(methods)
    for ax, (robot, column, part) in zip(axes[:, 0], panels):
        mine = [r for r in rows if r.get("robot", "") == robot]
        transitions = ["every transition"] if pooled else unique(transition_name(r) for r in mine)
        for m, method in enumerate(methods):
            data, positions = [], []
            for k, transition in enumerate(transitions):
                members = [r for r in mine if r["method"] == method and (pooled or transition_name(r) == transition)]
                values = values_of(members, column)
                data.append(values if values else [float("nan")])
                positions.append(k + (m - (len(methods) - 1) / 2) * width)
            boxes = ax.boxplot(data, positions=positions, widths=width * 0.85, patch_artist=True, manage_ticks=False,
                               flierprops={"markersize": 3}, medianprops={"color": "black"})
            for box in boxes["boxes"]:
                box.set_facecolor(colour(m))
                box.set_alpha(0.7)
            ax.plot([], [], "s", color=colour(m), alpha=0.7, label=method)
        ax.set_xticks(range(len(transitions)))
        ax.set_xticklabels(transitions)
        ax.set_xlim(-0.6, len(transitions) - 0.4)
        ax.set_ylabel(f"t_conv {part} (s)")
        on = f"{robot}: " if robot else ""
        ax.set_title(f"{on}convergence time of the {part} part (no box: never converged, or no adaptation)",
                     fontsize="medium")
        ax.grid(alpha=0.3, axis="y")
        legend(ax, len(methods))
    axes[-1, 0].set_xlabel("transitions pooled" if pooled else "transition (task → task)")
    figure.suptitle(f"Convergence time per method{'' if pooled else ' and transition'} ({seeds} seeds; box: quartiles, "
                    "line: median)")
    figure.tight_layout()
    save(figure, out_dir, "study_convergence.png", written)


def converged_fraction(rows):
    flags = [r["converged"] for r in rows if r.get("converged") not in ("", None)]
    return sum(1 for f in flags if f == "1") / len(flags) if flags else float("nan")


def median_of(rows, column):
    values = [float(r[column]) for r in rows if r.get(column) not in ("", None)]
    return float(np.median(values)) if values else float("nan")


MARKERS = "osD^vP*X"
LINESTYLES = ["-", "--", "-.", ":"]


def plot_study_axis(rows, axis, out_dir, written):
    """Against one sweep axis (operator noise, skill), per method and robot: the share of converged transitions
    (methods with adaptation) and the operator's median corrections per transition (every method)."""
    robots = robots_of(rows)
    methods = unique(r["method"] for r in rows)
    levels = unique(r[axis] for r in rows)
    figure, axes = plt.subplots(2, len(robots), figsize=(5.6 * len(robots) + 0.6, 7.6), squeeze=False)
    for column, robot in enumerate(robots):
        share_ax, corrections_ax = axes[0, column], axes[1, column]
        for m, method in enumerate(methods):
            picked = [[r for r in rows if r.get("robot", "") == robot and r["method"] == method and r[axis] == level]
                      for level in levels]
            style = dict(color=colour(m), marker=MARKERS[m % len(MARKERS)], linestyle=LINESTYLES[m % len(LINESTYLES)],
                         label=method, markersize=7 - m % 3, markerfacecolor="none" if m % 2 else colour(m))
            shares = [converged_fraction(group) for group in picked]
            if not all(np.isnan(shares)):  # without adaptation nothing converges or not
                share_ax.plot(range(len(levels)), shares, **style)
            corrections = [median_of(group, "corrections") for group in picked]
            if not all(np.isnan(corrections)):
                corrections_ax.plot(range(len(levels)), corrections, **style)
        for ax in (share_ax, corrections_ax):
            ax.set_xticks(range(len(levels)))
            ax.set_xticklabels(levels)
            ax.set_xlabel(axis)
            ax.grid(alpha=0.3)
            legend(ax, len(methods))
        share_ax.set_ylim(-0.03, 1.03)
        share_ax.axhline(0.95, color="0.6", linestyle=":", linewidth=0.8)
        share_ax.set_ylabel("converged transitions (share)")
        share_ax.set_title(f"{robot + ': ' if robot else ''}converged (dotted: 95 %)", fontsize="medium")
        corrections_ax.set_ylabel("corrections per transition (median)")
        corrections_ax.set_title(f"{robot + ': ' if robot else ''}the operator's corrections", fontsize="medium")
    figure.suptitle(f"Against the operator's {axis}: every transition of every seed", fontsize="medium")
    figure.tight_layout()
    save(figure, out_dir, f"study_{axis}.png", written)


def run_folder(row, axes):
    """A study row's run folder below runs/: method-robot[-axis_label...]-seed (labels as file names)."""
    name = f"{row['method']}-{row.get('robot', '')}"
    for axis in axes:
        name += f"-{axis}_" + "".join(c if c.isalnum() or c in "._-" else "_" for c in row[axis])
    return f"{name}-{row['seed']}"


def transition_window(log, source, target):
    """Rows of the first stretch in which the operator works on `target` right after `source` (None: the start)."""
    if "operator/task" not in log:
        return None
    task = log["operator/task"]
    start = next((i for i in range(len(task)) if task[i] == target and
                  (i > 0 and task[i - 1] == source if source is not None else i == 0 or task[i - 1] != target)), None)
    if start is None:
        return None
    end = start
    while end < len(task) and task[end] == target:
        end += 1
    return slice(start, end)


def plot_study_inputs(study_dir, rows, transition, out_dir, written, sweep_axes=()):
    runs_dir = os.path.join(study_dir, "runs")
    if not os.path.isdir(runs_dir):
        return
    transitions = unique((r["from"], r["to"]) for r in rows)
    if transition:
        wanted = tuple(transition.split("-", 1)) if "-" in transition else None
        if wanted not in transitions:
            names = ", ".join(f"{a}-{b}" for a, b in transitions)
            raise BadInput(f"--transition '{transition}': the study has no such transition; it has {names}")
    else:  # the paper's hard transition along the curved surface if there, else the second (the first starts at rest)
        # the paper's 2 -> 3 (ours 1 -> 2: tasks numbered from 0), along the curved surface and up
        wanted = ("1", "2") if ("1", "2") in transitions else transitions[min(1, len(transitions) - 1)]
    source = None if wanted[0] in ("", "start") else int(wanted[0])
    target = int(wanted[1])
    methods = unique(r["method"] for r in rows)
    robots = robots_of(rows)
    figure, axes = plt.subplots(len(robots), len(methods), figsize=(3.6 * len(methods) + 0.5, 4.2 * len(robots) + 0.3),
                                squeeze=False)
    for (r, robot), (m, method) in ((a, b) for a in enumerate(robots) for b in enumerate(methods)):
        ax = axes[r, m]
        labels, runs = None, 0
        for row in rows:
            if row["method"] != method or row.get("robot", "") != robot or (row["from"], row["to"]) != wanted:
                continue
            run = os.path.join(runs_dir, run_folder(row, sweep_axes))
            if not os.path.isfile(os.path.join(run, "log.csv")):
                continue
            log = read_log(os.path.join(run, "log.csv"))
            window = transition_window(log, source, target)
            if window is None or "u/1" not in log:
                continue
            u0, u1 = log["u/0"][window], log["u/1"][window]
            pushing = np.hypot(u0, u1) > 1e-6
            ax.plot(u0[pushing], u1[pushing], ".", markersize=2, alpha=0.35, color=colour(m))
            if labels is None and os.path.isfile(os.path.join(run, "summary.json")):
                labels = input_labels(read_json(os.path.join(run, "summary.json")), 2)
            runs += 1
        circle = np.linspace(0, 2 * np.pi, 200)
        ax.plot(np.cos(circle), np.sin(circle), color="0.6", linewidth=0.8)
        ax.axhline(0, color="0.8", linewidth=0.6)
        ax.axvline(0, color="0.8", linewidth=0.6)
        ax.set_xlim(-1.15, 1.15)
        ax.set_ylim(-1.15, 1.15)
        ax.set_aspect("equal")
        labels = labels or ["u[0]", "u[1]"]
        ax.set_xlabel(f"{labels[0]} (1 = full push)", fontsize="small")
        ax.set_ylabel(f"{labels[1]} (1 = full push)", fontsize="small")
        ax.set_title(f"{robot + ': ' if robot else ''}{method} ({runs} runs)", fontsize="medium")
        ax.plot([], [], ".", color=colour(m), label="input samples")
        ax.plot([], [], color="0.6", label="full push")
        ax.legend(fontsize="x-small", loc="lower right")
    figure.suptitle(f"Operator's input directions per method, transition {wanted[0]} → {wanted[1]} "
                    "(first two coordinates of H)")
    figure.tight_layout()
    save(figure, out_dir, "study_inputs.png", written)


def plot_study(study_dir, out_dir, transition):
    rows = read_study(os.path.join(study_dir, "study.csv"))
    axes, pooled = study_axes(study_dir)
    make_output_directory(out_dir)
    written = []
    plot_study_convergence(rows, out_dir, written)
    for axis in axes:
        if axis not in pooled:
            plot_study_axis(rows, axis, out_dir, written)
    plot_study_inputs(study_dir, rows, transition, out_dir, written, axes)
    return written


def main():
    parser = argparse.ArgumentParser(prog="rmpkit plot", description=__doc__.splitlines()[0])
    parser.add_argument("dir", help="a run's output directory, or a study's")
    parser.add_argument("--out", help="where the PNG files go (default DIR/plots)")
    parser.add_argument("--transition", help="a study's transition for the input figure, FROM-TO (e.g. 2-3)")
    args = parser.parse_args()
    out_dir = args.out or os.path.join(args.dir, "plots")
    try:
        if os.path.isfile(os.path.join(args.dir, "study.csv")):
            written = plot_study(args.dir, out_dir, args.transition)
        else:
            if args.transition:
                raise BadInput("--transition is for a study's directory (study.csv)")
            written = plot_run(args.dir, out_dir)
    except BadInput as error:
        print(f"rmpkit plot: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
    for path in written:
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
