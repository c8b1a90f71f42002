#!/usr/bin/python3
"""The speed/accuracy trade of a `skinrender bench` run, drawn from its JSON.

    plot_bench.py BENCH.json OUT.png      writes OUT.png and OUT.svg

Panel 1: median frame time (ms, log) against the red scattering error (log, lower is better):
red scatters widest, so it is where the techniques differ. Rows not dominated in (time, red
error) form the Pareto front, drawn as a step line. Panel 2: the same times against PSNR over
the head's pixels (the whole-picture number, higher is better), with its own front. Every point
is labelled with its row's label. Rows that failed, or lack the measure, are left out of that
panel and counted under it.

Needs matplotlib (Debian: python3-matplotlib); draws off screen (Agg), touches no network.
"""

import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 (the backend must be chosen first)
from matplotlib import ticker  # noqa: E402


def number(value):
    """A JSON number of the bench: null is missing, "inf"/"-inf" are infinities."""
    if value is None:
        return math.nan
    if isinstance(value, str):
        return {"inf": math.inf, "-inf": -math.inf}.get(value, math.nan)
    return float(value)


def red(values):
    return number(values[0]) if isinstance(values, list) and values else math.nan


def pareto_front(points, higher_is_better):
    """Indices of the points no other point beats: at least as fast and at least as accurate,
    strictly better in one. Points must be finite in time; accuracy may be +inf (exact)."""
    sign = -1.0 if higher_is_better else 1.0
    front = []
    for i, (t_i, a_i) in enumerate(points):
        dominated = False
        for j, (t_j, a_j) in enumerate(points):
            if j == i:
                continue
            if (t_j <= t_i and sign * a_j <= sign * a_i
                    and (t_j < t_i or sign * a_j < sign * a_i)):
                dominated = True
                break
        if not dominated:
            front.append(i)
    return sorted(front, key=lambda k: points[k][0])


def panel(axes, rows, accuracy, y_label, higher_is_better, log_y):
    points, labels, left_out = [], [], 0
    for row in rows:
        time_ms = number(row.get("median_frame_ms"))
        value = accuracy(row)
        usable = (not row.get("error") and math.isfinite(time_ms) and time_ms > 0
                  and not math.isnan(value) and (value > 0 or not log_y)
                  and not (log_y and math.isinf(value)))
        if not usable:
            left_out += 1
            continue
        points.append((time_ms, value))
        labels.append(row.get("config", "?"))
    if points:
        finite = [p for p in points if math.isfinite(p[1])]
        axes.scatter([p[0] for p in finite], [p[1] for p in finite], s=28, color="#1f77b4",
                     zorder=3, label="configuration")
        front = pareto_front(points, higher_is_better)
        front_points = [points[k] for k in front if math.isfinite(points[k][1])]
        if front_points:
            axes.step([p[0] for p in front_points], [p[1] for p in front_points], where="post",
                      color="#d62728", linewidth=1.5, zorder=2, label="Pareto front")
            axes.scatter([p[0] for p in front_points], [p[1] for p in front_points], s=60,
                         facecolors="none", edgecolors="#d62728", zorder=4)
        for (x, y), label in zip(points, labels):
            if math.isfinite(y):
                axes.annotate(label, (x, y), textcoords="offset points", xytext=(4, 3),
                              fontsize=7)
        axes.legend(loc="best", fontsize=8)
    # Log axes labelled at 1, 2, 5 of each decade in plain numbers: a run spans one or two
    # decades, where 10^n ticks alone would leave the axis nearly unlabelled.
    log_axes = [axes.xaxis, axes.yaxis] if log_y else [axes.xaxis]
    axes.set_xscale("log")
    if log_y:
        axes.set_yscale("log")
    for axis in log_axes:
        axis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
        axis.set_major_formatter(ticker.FormatStrFormatter("%g"))
        axis.set_minor_formatter(ticker.NullFormatter())
    axes.set_xlabel("median frame time, ms (log)")
    axes.set_ylabel(y_label)
    axes.grid(True, which="both", alpha=0.3)
    if left_out:
        axes.text(0.01, 0.01, f"{left_out} row(s) without this measure left out",
                  transform=axes.transAxes, fontsize=7, color="#555555")


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: plot_bench.py BENCH.json OUT.png (writes OUT.png and OUT.svg)\n")
        return 2
    json_path, png_path = argv[1], argv[2]
    try:
        with open(json_path, encoding="utf-8") as f:
            report = json.load(f)
    except (OSError, ValueError) as e:
        sys.stderr.write(f"plot_bench.py: {json_path}: {e}\n")
        return 2
    rows = report.get("rows", [])
    size = report.get("size", [0, 0])
    figure, (scatter_axes, psnr_axes) = plt.subplots(1, 2, figsize=(14, 6))
    figure.suptitle(f"skinrender bench: board {report.get('board', '?')}, {size[0]}x{size[1]}, "
                    f"GL_RENDERER {report.get('gl_renderer', '?')}", fontsize=11)
    panel(scatter_axes, rows, lambda r: red(r.get("scatter_error")),
          "red scattering error (log; 0 exact, 1 no better than none)", False, True)
    scatter_axes.set_title("speed against red scattering error (lower is better)", fontsize=10)
    panel(psnr_axes, rows, lambda r: number(r.get("psnr_db")),
          "PSNR against the reference, dB (head pixels)", True, False)
    psnr_axes.set_title("speed against PSNR (higher is better)", fontsize=10)
    figure.tight_layout()
    svg_path = os.path.splitext(png_path)[0] + ".svg"
    try:
        figure.savefig(png_path, dpi=100, format="png")
        matplotlib.rcParams["svg.hashsalt"] = "skin-es"  # the same SVG for the same run
        figure.savefig(svg_path, format="svg", metadata={"Date": None})
    except OSError as e:
        sys.stderr.write(f"plot_bench.py: {e}\n")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
