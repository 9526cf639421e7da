#!/usr/bin/python3
"""Draws the reproductions of Czernuszenko (2009) Figs 2-4 and 7-11 from the data that
experiments/figNN.sh writes (CSV tables and JSON lines from the `saltation` CLI).

    /usr/bin/python3 analysis/figures.py DATA_DIR [--out PNG_DIR] [--only fig02 fig08 ...]

Only plotting and reading happen here; every number comes from the CLI.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load_table(path):
    """A CSV table with a header row, as a dict of column name -> float array."""
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=float)
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def load_json(path):
    with open(path) as fh:
        return json.load(fh)


def load_json_lines(path):
    with open(path) as fh:
        return [json.loads(line) for line in fh if line.strip()]


def _axes(title, xlabel="collision angle alpha [deg]", ylabel=""):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.set_title(title, fontsize=10)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.grid(alpha=0.3)
    return fig, ax


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _shade(ax, ranges, **kw):
    for lo, hi in ranges:
        ax.axvspan(lo, hi, alpha=0.12, **kw)


def fig02(data, out):
    """Impulse components vs alpha, e = 1, without friction (J_n) and with f = 0.2 (J)."""
    f0, f2 = load_table(f"{data}/fig02_f0.csv"), load_table(f"{data}/fig02_f0.2.csv")
    fig, ax = _axes("Fig 2: impulse on particle 1, e = 1; v1=(0.89,0.45), v2=(0,-1)", ylabel="impulse [m v]")
    ax.plot(f0["alpha_deg"], f0["Jn_x"], "b-", label="J_n,x (f = 0)")
    ax.plot(f0["alpha_deg"], f0["Jn_y"], "r-", label="J_n,y (f = 0)")
    ax.plot(f2["alpha_deg"], f2["J_x"], "b--", label="J_x (f = 0.2)")
    ax.plot(f2["alpha_deg"], f2["J_y"], "r--", label="J_y (f = 0.2)")
    ax.axvline(load_json(f"{data}/fig02_f0.json")["alpha_max_Jn_deg"], color="k", ls=":", lw=0.8,
               label="max |J_n|")
    ax.legend(fontsize=8)
    _save(fig, out)


def _velocities(table, title, out):
    fig, ax = _axes(title, ylabel="post-collision velocity [units of v]")
    for col, style in (("v1_x", "b-"), ("v1_y", "r-"), ("v2_x", "b--"), ("v2_y", "r--")):
        ax.plot(table["alpha_deg"], table[col], style, label=col.replace("v", "V"))
    ax.legend(fontsize=8)
    _save(fig, out)


def fig03(data, out):
    """Post-collision velocities of both particles, perfect collision."""
    _velocities(load_table(f"{data}/fig03.csv"), "Fig 3: e = 1, f = 0; v1=(0.89,0.45), v2=(0,-1)", out)


def fig04(data, out):
    """Post-collision velocities, e = 0.6, f = 0.2."""
    _velocities(load_table(f"{data}/fig04.csv"), "Fig 4: e = 0.6, f = 0.2; v1=(0.89,0.45), v2=(0,-1)", out)


def fig07(data, out):
    """Admissible collision-angle range vs incidence, with eq 13 as printed and corrected."""
    rows = load_json_lines(f"{data}/fig07.jsonl")
    th = np.array([r["incidence_deg"] for r in rows])
    fig, ax = _axes("Fig 7: admissible collision angles on a packed bed", xlabel="incidence angle [deg]",
                    ylabel="collision angle alpha [deg]")
    ax.plot(th, [r["alpha_min_deg"] for r in rows], "b-", label="alpha_min (geometry)")
    ax.plot(th, [r["alpha_max_deg"] for r in rows], "r-", label="alpha_max (geometry)")
    eq13 = [r for r in rows if "alpha_max_eq13_printed_deg" in r]
    if eq13:
        t13 = [r["incidence_deg"] for r in eq13]
        ax.plot(t13, [r["alpha_max_eq13_printed_deg"] for r in eq13], "k:", label="eq 13 as printed")
        ax.plot(t13, [r["alpha_max_eq13_corrected_deg"] for r in eq13], "g--", label="eq 13 corrected")
    ax.set_ylim(40, 185)
    ax.legend(fontsize=8)
    _save(fig, out)


def _bed_panel(ax, table, summary, label):
    ax.plot(table["alpha_deg"], table["v1_x"], "b-", label="V1_x")
    ax.plot(table["alpha_deg"], table["v1_y"], "r-", label="V1_y")
    _shade(ax, summary["continuous_ranges_deg"], color="g")
    ax.axvline(summary["alpha_min_deg"], color="k", ls=":", lw=0.8)
    ax.axvline(summary["alpha_max_deg"], color="k", ls=":", lw=0.8)
    ranges = ", ".join(f"({lo:.1f}, {hi:.1f})" for lo, hi in summary["continuous_ranges_deg"])
    ax.set_title(f"{label}: continues on {ranges}", fontsize=9)
    ax.axhline(0.0, color="0.6", lw=0.6)
    ax.grid(alpha=0.3)


FIG08_CASES = (("1", "0"), ("1", "0.6"), ("0.4", "0"), ("0.4", "0.6"))
FIG09_CASES = (("45", "0.707,-0.707"), ("30", "0.866,-0.5"), ("10", "0.984,-0.173"))


def _bed_grid(panels, suptitle, out):
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 4.0), sharey=True)
    for ax, (table, summary, label) in zip(axes, panels):
        _bed_panel(ax, table, summary, label)
        ax.set_xlabel("collision angle alpha [deg]")
    axes[0].set_ylabel("rebound velocity [units of v]")
    axes[0].legend(fontsize=8)
    fig.suptitle(suptitle, fontsize=10)
    _save(fig, out)


def fig08(data, out):
    """Rebound from a 500x heavier bed sphere at impact (0.707, -0.707), four (e, f)."""
    panels = [(load_table(f"{data}/fig08_e{e}_f{f}.csv"), load_json(f"{data}/fig08_e{e}_f{f}.json"),
               f"e={e}, f={f}") for e, f in FIG08_CASES]
    _bed_grid(panels, "Fig 8: impact (0.707,-0.707), mass ratio 500; green: v_x>0 and v_y>0; "
              "dotted: admissible range", out)


def fig09(data, out):
    """Rebound for three incidences, perfect collision."""
    panels = [(load_table(f"{data}/fig09_in{th}.csv"), load_json(f"{data}/fig09_in{th}.json"),
               f"({v}), {th} deg") for th, v in FIG09_CASES]
    _bed_grid(panels, "Fig 9: e = 1, f = 0, mass ratio 500; green: v_x>0 and v_y>0; dotted: admissible range",
              out)


FIG10_INCIDENCES = ("10", "20", "30", "45", "60", "80")


def fig10(data, out):
    """Takeoff angle vs alpha for several incidences, perfect collision."""
    fig, ax = _axes("Fig 10: takeoff angle, e = 1, f = 0, mass ratio 500 (thick: admissible alpha)",
                    ylabel="takeoff angle [deg]")
    for th in FIG10_INCIDENCES:
        t = load_table(f"{data}/fig10_in{th}.csv")
        takeoff = t["takeoff_deg"].copy()
        takeoff[1:][np.abs(np.diff(takeoff)) > 180.0] = np.nan  # break the line where atan2 wraps
        line, = ax.plot(t["alpha_deg"], takeoff, lw=0.8, label=f"Theta_in = {th}")
        adm = t["admissible"] > 0.5
        ax.plot(t["alpha_deg"][adm], takeoff[adm], lw=2.5, color=line.get_color())
    ax.set_ylim(-180, 180)
    ax.legend(fontsize=8)
    _save(fig, out)


def fig11(data, out):
    """Eq 15 mean impulse vs friction for several restitution coefficients, two 1 g grains."""
    rows = load_json_lines(f"{data}/fig11.jsonl")
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 4.0))
    for e in sorted({r["e"] for r in rows}):
        sel = sorted((r for r in rows if r["e"] == e), key=lambda r: r["f"])
        f = [r["f"] for r in sel]
        for k, ax in enumerate(axes):
            ax.plot(f, [1e3 * r["mean_impulse"][k] for r in sel], label=f"e = {e:g}")
    for k, ax in enumerate(axes):
        ax.set_xlabel("friction coefficient f")
        ax.set_ylabel(f"mean impulse J_{'xy'[k]} [1e-3 N s]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("Fig 11: eq 15 (literal), m1 = m2 = 1 g, v1=(0.89,0.45), v2=(0,-0.25) m/s", fontsize=10)
    _save(fig, out)


FIGURES = {name: globals()[name] for name in
           ("fig02", "fig03", "fig04", "fig07", "fig08", "fig09", "fig10", "fig11")}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("data", help="directory written by experiments/figNN.sh")
    parser.add_argument("--out", help="where the PNGs go (default: the data directory)")
    parser.add_argument("--only", nargs="+", choices=sorted(FIGURES), help="draw only these figures")
    args = parser.parse_args(argv)
    out = args.out or args.data
    os.makedirs(out, exist_ok=True)
    for name in args.only or sorted(FIGURES):
        FIGURES[name](args.data, os.path.join(out, f"{name}.png"))
        print(os.path.join(out, f"{name}.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
