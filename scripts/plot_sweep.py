#!/usr/bin/env python3
"""Plot a `vrsim sweep` CSV (docs/benchmarks.md, "Sweeps").

  plot_sweep.py CSV --x KEY [--y fps] [--by KEY] --out PNG       y against any column
  plot_sweep.py CSV --x chips --pareto [--by KEY] --out PNG       the Pareto front marked
  plot_sweep.py CSV --x KEY --breakdown --out PNG                 frame time by stage
  (any of them with --where KEY=VALUE: only those rows)

Rows that share x (and --by) are averaged (views, or keys not plotted); a bar marks their
range. --pareto marks the points no other point beats: at most the x (chips, gates, ...) and
at least the y (f/s). --breakdown draws, for each x, one bar a stage (DSP, memory, warp
array, ray array, shading) as tall as the frame time, split into the phases and stalls the
machine counts (the sweep's *_cycles columns over each domain's clock); what no counter
covers is "rest of the frame". --size WxH sets the PNG's size in pixels.

Bad input (a missing or empty CSV, an unknown column, a y that is not numeric, a bad size,
an output that is not .png): one line on stderr, exit 2, no PNG. The PNG is written to a
temporary file beside the target and renamed, so it is never left half-written.
"""
import argparse
import os
import sys
import tempfile


def fail(msg):
    print(f"plot_sweep: {msg}", file=sys.stderr)
    sys.exit(2)


def parse_size(text):
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        fail(f"--size '{text}' is not WIDTHxHEIGHT in pixels")
    if not (100 <= w <= 8000 and 100 <= h <= 8000):
        fail(f"--size '{text}': each side must lie in 100..8000 pixels")
    return w, h


# Each stage's bar: (label, [(segment label, column, clock column or None for ms)]).
STAGES = [
    ("DSP", [("set-up", "dsp_cycles", "sys_mhz")]),
    ("memory", [("reading", "mem_read_busy_ms", None),
                ("FIFO full", "mem_fifo_full_cycles", "sys_mhz")]),
    ("warp", [("starved", "warp_starved_cycles", "warp_mhz"),
              ("back-pressure", "warp_backpressure_cycles", "warp_mhz")]),
    ("ray", [("loading", "ray_load_cycles", "ray_mhz"),
             ("starved", "ray_starved_cycles", "ray_mhz"),
             ("back-pressure", "ray_backpressure_cycles", "ray_mhz"),
             ("draining", "ray_drain_cycles", "ray_mhz"),
             ("idle", "ray_idle_cycles", "ray_mhz")]),
    ("shading", [("busy", "shade_busy_cycles", "sys_mhz"),
                 ("idle", "shade_idle_cycles", "sys_mhz")]),
]
SEGMENT_COLOURS = {"set-up": "#8c564b", "reading": "#1f77b4", "FIFO full": "#d62728",
                   "starved": "#ff7f0e", "back-pressure": "#9467bd", "loading": "#17becf",
                   "draining": "#bcbd22", "idle": "#c7c7c7", "busy": "#2ca02c",
                   "rest of the frame": "#f0f0f0"}


def x_positions(values):
    """Numeric x as is; anything else in order of first appearance."""
    import pandas as pd
    numeric = pd.to_numeric(values, errors="coerce")
    if numeric.notna().all():
        return numeric, None
    labels = list(dict.fromkeys(values.astype(str)))
    return values.astype(str).map({v: i for i, v in enumerate(labels)}), labels


def pareto_front(xs, ys):
    """Indices of the points no other beats (x at most, y at least, one strictly better)."""
    front = []
    for i, (x, y) in enumerate(zip(xs, ys)):
        if not any((x2 <= x and y2 >= y) and (x2 < x or y2 > y) for x2, y2 in zip(xs, ys)):
            front.append(i)
    return sorted(front, key=lambda i: xs[i])


class Parser(argparse.ArgumentParser):
    """Usage errors in one line, exit 2."""

    def error(self, message):
        fail(message)


def main(argv=None):
    ap = Parser(description=__doc__.split("\n")[0])
    ap.add_argument("csv")
    ap.add_argument("--x", required=True, help="column along x (a key, chips, gates, ...)")
    ap.add_argument("--y", default="fps", help="column along y (default fps)")
    ap.add_argument("--by", help="one line (or colour) per value of this column")
    ap.add_argument("--pareto", action="store_true", help="mark the Pareto front (low x, high y)")
    ap.add_argument("--breakdown", action="store_true", help="frame time by stage and stall")
    ap.add_argument("--logx", action="store_true")
    ap.add_argument("--logy", action="store_true")
    ap.add_argument("--where", action="append", default=[],
                    help="KEY=VALUE: only the rows with that value (repeatable)")
    ap.add_argument("--title")
    ap.add_argument("--size", default="800x500", help="PNG size WIDTHxHEIGHT in pixels")
    ap.add_argument("--out", required=True, help="output .png")
    args = ap.parse_args(argv)

    width, height = parse_size(args.size)
    if not args.out.lower().endswith(".png"):
        fail(f"--out must name a .png file: {args.out}")
    out_dir = os.path.dirname(os.path.abspath(args.out))
    if not os.path.isdir(out_dir):
        fail(f"cannot write {args.out}: folder {out_dir} does not exist")
    if args.pareto and args.breakdown:
        fail("--pareto and --breakdown are different plots: choose one")

    if not os.path.isfile(args.csv):
        fail(f"{args.csv} does not exist")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    try:
        df = pd.read_csv(args.csv)
    except Exception as e:  # pandas raises many kinds for a file that is not a CSV
        fail(f"{args.csv}: not a sweep CSV ({str(e).splitlines()[0] if str(e) else type(e).__name__})")
    if df.empty:
        fail(f"{args.csv} holds no rows")
    for cond in args.where:
        key, eq, value = cond.partition("=")
        if not eq or key not in df.columns:
            fail(f"--where '{cond}' is not KEY=VALUE of a column of {args.csv}")
        df = df[df[key].astype(str) == value]
        if df.empty:
            fail(f"--where '{cond}': no rows left")
    needed = [args.x] + ([] if args.breakdown else [args.y]) + ([args.by] if args.by else [])
    for col in needed:
        if col not in df.columns:
            fail(f"{args.csv} has no column '{col}' (columns: {', '.join(df.columns)})")
    if not args.breakdown:
        y = pd.to_numeric(df[args.y], errors="coerce")
        if y.isna().all():
            fail(f"column '{args.y}' holds no numbers (the engine may not count it: "
                 "arch and golden have no cycles)")
        df = df.assign(_y=y).dropna(subset=["_y"])

    fig, ax = plt.subplots(figsize=(width / 100, height / 100), dpi=100)
    if args.breakdown:
        draw_breakdown(ax, df, args)
    elif args.pareto:
        draw_pareto(ax, df, args)
    else:
        draw_lines(ax, df, args)
    if args.logx:
        ax.set_xscale("log")
    if args.logy:
        ax.set_yscale("log")
    if args.title:
        ax.set_title(args.title)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    # Write beside the target, then rename: never a half-written PNG.
    fd, tmp = tempfile.mkstemp(prefix=".plot_sweep-", suffix=".png", dir=out_dir)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=100)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, args.out)
    finally:
        plt.close(fig)
        if os.path.exists(tmp):
            os.remove(tmp)


def groups(df, by):
    if not by:
        return [(None, df)]
    return [(value, g) for value, g in df.groupby(by, sort=False)]


def draw_lines(ax, df, args):
    for value, g in groups(df, args.by):
        pos, labels = x_positions(g[args.x])
        g = g.assign(_x=pos.values)
        stats = g.groupby("_x")["_y"].agg(["mean", "min", "max"]).sort_index()
        label = None if value is None else f"{args.by}={value}"
        line = ax.plot(stats.index, stats["mean"], marker="o", label=label)[0]
        if (stats["max"] > stats["min"]).any():
            ax.vlines(stats.index, stats["min"], stats["max"], color=line.get_color(), alpha=0.5)
        if labels:
            ax.set_xticks(range(len(labels)), labels)
    ax.set_xlabel(args.x)
    ax.set_ylabel(args.y + (" (mean; bars: range)" if len(df) > df[args.x].nunique() else ""))
    if args.by:
        ax.legend(fontsize="small")


def draw_pareto(ax, df, args):
    x = pd_numeric(df[args.x], args.x)
    df = df.assign(_xn=x)
    for value, g in groups(df, args.by):
        ax.scatter(g["_xn"], g["_y"], s=18, alpha=0.7,
                   label=None if value is None else f"{args.by}={value}")
    xs, ys = list(df["_xn"]), list(df["_y"])
    front = pareto_front(xs, ys)
    ax.step([xs[i] for i in front], [ys[i] for i in front], where="post", color="black",
            linewidth=1.2, label="Pareto front")
    ax.scatter([xs[i] for i in front], [ys[i] for i in front], s=60, facecolors="none",
               edgecolors="black")
    ax.set_xlabel(args.x)
    ax.set_ylabel(args.y)
    ax.legend(fontsize="small")


def pd_numeric(values, name):
    import pandas as pd
    x = pd.to_numeric(values, errors="coerce")
    if x.isna().any():
        fail(f"column '{name}' must be numeric for --pareto")
    return x


def draw_breakdown(ax, df, args):
    import pandas as pd
    cols = ["frame_time_ms"] + [c for _, segs in STAGES for _, c, clk in segs] + \
        [clk for _, segs in STAGES for _, _, clk in segs if clk]
    cols = list(dict.fromkeys(cols))
    missing = sorted({c for c in cols if c not in df.columns})
    if missing:
        fail(f"{args.csv} lacks the columns of a breakdown: {', '.join(missing)}")
    num = df[cols].apply(pd.to_numeric, errors="coerce")
    if num["frame_time_ms"].isna().all():
        fail(f"{args.csv} has no frame times (a clocked engine's sweep: cycle or rtl)")
    pos, labels = x_positions(df[args.x])
    num = num.assign(_x=pos.values).dropna(subset=["frame_time_ms"]).fillna(0)
    mean = num.groupby("_x").mean().sort_index()
    n_stages = len(STAGES)
    width = 0.8 / n_stages
    seen = set()
    bar_x, bar_names = [], []
    for xi, (xv, row) in enumerate(mean.iterrows()):
        frame = row["frame_time_ms"]
        for si, (stage, segs) in enumerate(STAGES):
            left = xi - 0.4 + (si + 0.5) * width
            bar_x.append(left)
            bar_names.append(stage)
            bottom = 0.0
            for seg, col, clk in segs:
                ms = row[col] if clk is None else (row[col] / row[clk] / 1e3 if row[clk] else 0)
                ax.bar(left, ms, width, bottom=bottom, color=SEGMENT_COLOURS[seg],
                       edgecolor="white", linewidth=0.3,
                       label=seg if seg not in seen else None)
                seen.add(seg)
                bottom += ms
            rest = max(0.0, frame - bottom)
            ax.bar(left, rest, width, bottom=bottom, color=SEGMENT_COLOURS["rest of the frame"],
                   edgecolor="#999999", linewidth=0.3,
                   label="rest of the frame" if "rest" not in seen else None)
            seen.add("rest")
    # Each bar names its stage; each group its x value, below.
    ax.set_xticks(bar_x, bar_names, rotation=90, fontsize=7)
    names = [labels[int(i)] for i in mean.index] if labels else [f"{v:g}" for v in mean.index]
    for xi, name in enumerate(names):
        ax.annotate(name, (xi, 0), xycoords=("data", "axes fraction"), xytext=(0, -42),
                    textcoords="offset points", ha="center", va="top")
    ax.set_xlabel(args.x, labelpad=22)
    ax.set_ylabel("ms of the frame (each bar: one stage)")
    ax.legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.01, 1.0))


if __name__ == "__main__":
    main()
