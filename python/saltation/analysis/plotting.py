"""Plots: the histograms, joint histograms and path of a file (`plot`), the comparison with flume observations,
and the reproductions of Czernuszenko (2009) Figs 2-4 and 7-11 from the data experiments/figNN.sh writes (CSV
tables and JSON lines from the `saltation` CLI). Only plotting happens here; every number comes from the
CLI's files. Every figure goes through `style` (mathtext labels, PNG at style.DPI, PDF on request).
"""
import math
import os

import matplotlib.ticker
import numpy as np
from matplotlib.colors import LogNorm
from matplotlib.patches import Circle

from . import reader, style
from .comparison import observed_quantities, quantile
from .style import plt


def caption(data, extra: str = "") -> str:
    """The scene line of a file's figure: D, tau*/tau*c, depth (or the file name alone for older files)."""
    scene = reader.scene_parameters(data)
    name = os.path.basename(data.path)
    if scene is None:
        return f"{name}, {extra}" if extra else name
    return style.scene_caption(scene["diameter_m"], scene["stage"], scene["depth_m"],
                               f"{extra}; {name}" if extra else name)


def _ensemble_caption(ens) -> str:
    return caption(ens, f"{ens.grains} grains x {ens.hops_per_grain} hops")


# The order of the panels; quantities a later file adds follow in the file's order.
ORDER = ("length", "height", "height_centre", "height_mean_bed", "duration", "velocity", "takeoff_angle", "incidence_angle",
         "collision_angle")


def _ordered(quantities: dict) -> list:
    return sorted(quantities.values(), key=lambda q: ORDER.index(q.name) if q.name in ORDER else len(ORDER))


def occupied(edges, counts):
    """(lo, hi): the range of the bins that hold hops, widened by 5 % and kept within the edges (all the
    edges when no bin holds any)."""
    filled = np.flatnonzero(np.asarray(counts) > 0)
    if len(filled) == 0:
        return float(edges[0]), float(edges[-1])
    lo, hi = edges[filled[0]], edges[filled[-1] + 1]
    pad = 0.05 * (hi - lo)
    return float(max(edges[0], lo - pad)), float(min(edges[-1], hi + pad))


def _histogram(ax, q):
    """Model bars as a light fill with a dark outline (an observation band drawn over them stays visible),
    the mean as a line and mean +- stderr as a band."""
    density = q.density()
    ax.stairs(density, q.edges, fill=True, color=style.MODEL, alpha=0.25, lw=0)
    ax.stairs(density, q.edges, color=style.MODEL, lw=1.2, label="model")
    stderr = q.stderr if np.isfinite(q.stderr) else 0.0
    ax.axvline(q.mean, color=style.REFERENCE, lw=1)
    top = float(density.max()) if len(density) else 1.0
    ax.errorbar([q.mean], [1.04 * top], xerr=[stderr], fmt="v", color=style.REFERENCE, ms=4, capsize=3,
                label=f"mean $\\pm$ stderr: {q.mean:.3g} $\\pm$ {stderr:.2g}"
                + (f" {q.units}" if q.units not in ("D", "u*") else ""))
    ax.set_xlim(*occupied(q.edges, q.counts))
    ax.set_ylim(0.0, 1.25 * top if top > 0 else 1.0)
    ax.set_xlabel(style.label(q.name, q.units))
    per = "" if q.units in ("", "1", "D", "u*") else f" [1/{'deg' if q.units == 'deg' else q.units}]"
    ax.set_ylabel("probability density" + per)
    if q.underflow or q.overflow:
        ax.text(0.98, 0.6, f"outside the bins: {q.underflow} below, {q.overflow} above", ha="right",
                transform=ax.transAxes, fontsize=8)


def _grid(count, width=4.2, height=3.4):
    cols = 2 if count == 4 else min(3, count)
    fig, axes = plt.subplots(math.ceil(count / cols), cols, figsize=(width * cols, height * math.ceil(count / cols)),
                             squeeze=False)
    for ax in axes.flat[count:]:
        ax.set_visible(False)
    return fig, axes.flat[:count]


def plot_histograms(ens, path, pdf=False):
    """One panel per quantity of the file; returns the paths written."""
    style.apply()
    fig, axes = _grid(len(ens.quantities))
    for ax, q in zip(axes, _ordered(ens.quantities)):
        _histogram(ax, q)
        ax.legend()
    fig.suptitle(_ensemble_caption(ens))
    return style.save(fig, path, pdf)


def plot_quantity(ens, q, path, pdf=False):
    style.apply()
    fig, ax = plt.subplots(figsize=(4.8, 3.6))
    _histogram(ax, q)
    ax.legend()
    ax.set_title(_ensemble_caption(ens), fontsize=8)
    return style.save(fig, path, pdf)


def plot_joint(ens, joint, path, pdf=False):
    """A 2-D histogram: hops per bin on a log colour scale, r and the pairs outside the bins in the title."""
    style.apply()
    fig, ax = plt.subplots(figsize=(5.0, 4.0))
    ax.grid(False)
    counts = joint.counts.T.astype(float)
    counts[counts == 0] = np.nan
    mesh = ax.pcolormesh(joint.x_edges, joint.y_edges, counts, cmap="viridis",
                         norm=LogNorm(vmin=1, vmax=max(np.nanmax(counts, initial=1.0), 2.0)))
    fig.colorbar(mesh, ax=ax, label="hops per bin")
    ax.set_xlabel(style.label(joint.x, joint.x_units))
    ax.set_ylabel(style.label(joint.y, joint.y_units))
    ax.set_xlim(*occupied(joint.x_edges, joint.counts.sum(axis=1)))
    ax.set_ylim(*occupied(joint.y_edges, joint.counts.sum(axis=0)))
    ax.set_title(f"$r$ = {joint.r:.3f} over {joint.n} pairs ({joint.outside} outside the bins, "
                 f"{joint.nonfinite} non-finite)\n{_ensemble_caption(ens)}", fontsize=8)
    return style.save(fig, path, pdf)


def _bed(ax, x_min, x_max, spheres: bool):
    """The bed under the path: the crest at y = 0 and a row of spheres of diameter D below it (a band when
    the axes are not at equal aspect, where spheres would be drawn as ellipses, and for the random bed, whose
    spheres the file does not hold)."""
    if not spheres:
        ax.axhspan(-1.0, 0.0, facecolor="0.85", edgecolor="0.5", lw=0.5)
    for k in range(math.floor(x_min) - 1, math.ceil(x_max) + 2) if spheres else ():
        ax.add_patch(Circle((k, -0.5), 0.5, facecolor="0.85", edgecolor="0.5", lw=0.5))
    ax.axhline(0.0, color="0.5", lw=0.6, ls=":")


MAX_LEGEND_HOPS = 8       # more hops: no legend entry per hop
MAX_EQUAL_ASPECT_D = 80.0  # longer paths are drawn with a stretched y axis


def plot_path(tr, path, pdf=False):
    """The grain centre's path x/D against y/D above the bed crest, one colour per hop, with the bed (in m
    without it when the file does not record the grain size)."""
    style.apply()
    scene = reader.scene_parameters(tr)
    scale = scene["diameter_m"] if scene else 1.0
    x, y = tr.points["x"] / scale, tr.points["y"] / scale
    span = max(float(x.max() - x.min()), 1.0) if len(x) else 1.0
    fig, ax = plt.subplots(figsize=(min(12.0, 2.0 + 0.5 * span), 3.2))
    random_bed = tr.resolved.get("bed", {}).get("geometry") == "random"
    if scene:
        _bed(ax, float(x.min()), float(x.max()), spheres=span <= MAX_EQUAL_ASPECT_D and not random_bed)
    hop = tr.points.get("hop", np.zeros(len(x)))
    for k in np.unique(hop).astype(int):
        on = hop == k
        ax.plot(x[on], y[on], color=style.SERIES[k % len(style.SERIES)], lw=1.2,
                label=f"hop {k}: {tr.outcomes[k]}" if len(tr.outcomes) <= MAX_LEGEND_HOPS else None)
    if scene:
        ax.set_xlim(math.floor(float(x.min())) - 1.0, math.ceil(float(x.max())) + 1.0)
        ax.set_ylim(-1.2, max(3.0, float(y.max()) * 1.7))
        if span <= MAX_EQUAL_ASPECT_D:  # true shape; a longer path would be a hairline at equal aspect
            ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel(r"$x/D$" if scene else r"$x$ [m]")
    ax.set_ylabel(r"$y/D$ above the crest" if scene else r"$y$ [m]")
    if len(tr.outcomes) <= MAX_LEGEND_HOPS:
        ax.legend(ncol=min(4, max(len(tr.outcomes), 1)), loc="upper right")
    ax.set_title(caption(tr, f"{len(tr.outcomes)} hops" + (", random bed (a band)" if random_bed else "")))
    return style.save(fig, path, pdf)


def plot_file(data, out, pdf=False):
    """Every plot of an Ensemble or Trajectory into directory `out`, named after the file; returns the paths."""
    os.makedirs(out, exist_ok=True)
    stem = os.path.join(out, os.path.splitext(os.path.basename(data.path))[0])
    if isinstance(data, reader.Trajectory):
        return plot_path(data, f"{stem}_path.png", pdf)
    paths = plot_histograms(data, f"{stem}_histograms.png", pdf)
    for q in _ordered(data.quantities):
        paths += plot_quantity(data, q, f"{stem}_hist_{q.name}.png", pdf)
    for name, joint in data.joint.items():
        paths += plot_joint(data, joint, f"{stem}_joint_{name}.png", pdf)
    return paths


# Heights in the comparison panels, in units of the histogram's peak: the bars stay below 1, the observed
# range and the model's summary ride above them, clear of the bars.
_PEAK_ROOM, _MODEL_ROW, _OBSERVED_ROW = 1.6, 1.2, 1.42


def _stderr_zoom(ax, q, obs):
    """An inset that magnifies mean +- stderr (a few hundredths of the axis) so that the bar can be read,
    with the observed range's edge when it is near."""
    stderr = q.stderr if np.isfinite(q.stderr) and q.stderr > 0 else 0.0
    half = max(6.0 * stderr, 1e-6 * max(abs(q.mean), 1.0))
    ins = ax.inset_axes([0.6, 0.45, 0.36, 0.14])
    ins.errorbar([q.mean], [0.0], xerr=[stderr], fmt="D", color=style.REFERENCE, ms=4, capsize=4, elinewidth=1.5)
    for edge in (obs.low, obs.high):
        if abs(edge - q.mean) < half:
            ins.axvline(edge, color=style.OBSERVED, lw=2)
    ins.set_xlim(q.mean - half, q.mean + half)
    ins.set_ylim(-1.0, 1.0)
    ins.set_yticks([])
    ins.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(3))
    ins.tick_params(labelsize=8)
    ins.grid(False)
    ins.set_title(f"mean {q.mean:.3g} $\\pm$ {stderr:.2g} (stderr)", fontsize=8)


def comparison_panel(ax, q, obs, alternative=None):
    """One observed quantity: the model's histogram, above it the observed range as a bar with whiskers and
    the model's central 90 % and mean as a second bar, and an inset that makes the stderr readable.
    `alternative`: the other point of the grain (a height the source does not tie to a point), as an outline."""
    density = q.density()
    top = float(density.max()) if len(density) and density.max() > 0 else 1.0
    ax.stairs(density, q.edges, fill=True, color=style.MODEL, alpha=0.25, lw=0)
    ax.stairs(density, q.edges, color=style.MODEL, lw=1.2, label="model histogram")
    if alternative is not None:
        ax.stairs(alternative.density(), alternative.edges, color=style.SERIES[2], lw=1.2,
                  label="model, the grain's other point")
    centre, half = 0.5 * (obs.low + obs.high), 0.5 * (obs.high - obs.low)
    ax.errorbar([centre], [_OBSERVED_ROW * top], xerr=[half], fmt="none", ecolor=style.OBSERVED, elinewidth=5,
                capsize=6, capthick=2, label="observed range")
    for edge in (obs.low, obs.high):
        ax.axvline(edge, color=style.OBSERVED, lw=0.8, ls=":")
    p05, p95 = quantile(q, 0.05), quantile(q, 0.95)
    ax.errorbar([q.mean], [_MODEL_ROW * top], xerr=[[q.mean - p05], [p95 - q.mean]], fmt="D", color=style.MODEL,
                ms=5, capsize=4, elinewidth=1.2, label="model mean, 5-95 %")
    ax.set_ylim(0.0, _PEAK_ROOM * top)
    upper = max(obs.high * 1.15, quantile(q, 0.995))
    ax.set_xlim(q.edges[0], min(q.edges[-1], upper) if np.isfinite(upper) else q.edges[-1])
    ax.set_xlabel(style.label(q.name, q.units))
    per = "" if q.units in ("", "1", "D", "u*") else f" [1/{'deg' if q.units == 'deg' else q.units}]"
    ax.set_ylabel("probability density" + per)
    unit = "" if q.units in ("", "1") else f" {q.units}"
    ax.set_title(f"observed {obs.statistic}: {obs.low:g}-{obs.high:g}{unit}", fontsize=9)
    _stderr_zoom(ax, q, obs)
    if q.underflow or q.overflow:
        ax.text(0.98, 0.22, f"outside the bins: {q.underflow} below, {q.overflow} above", ha="right",
                transform=ax.transAxes, fontsize=8)


def legend_below(fig, axes, ncol=None):
    """One legend for all panels, below them: off the data (`ncol` entries a row; default all in one)."""
    handles, labels = {}, {}
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    fig.legend(list(handles.values()), list(handles), loc="upper center", bbox_to_anchor=(0.5, 0.0),
               ncol=ncol or len(handles), frameon=False, fontsize=9)


def plot_comparison(ens, path, case, pdf=False):
    """The observed quantities of `case` (an observations.Case), one panel each (comparison_panel)."""
    style.apply()
    quantities = observed_quantities(ens, case)
    fig, axes = _grid(len(case.observations), width=4.6, height=3.6)
    for ax, obs in zip(axes, case.observations):
        comparison_panel(ax, quantities[obs.compare_with], obs)
    legend_below(fig, axes)
    fig.suptitle(f"{case.label}\n{_ensemble_caption(ens)}")
    return style.save(fig, path, pdf)


# ---- Czernuszenko (2009) Figs 2-4 and 7-11 ----

ALPHA = r"collision angle $\alpha$ [deg]"


def _axes(title, xlabel=ALPHA, ylabel=""):
    style.apply()
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.axhline(0.0, color="0.6", lw=0.6)
    return fig, ax


def _shade(ax, ranges, **kw):
    for lo, hi in ranges:
        ax.axvspan(lo, hi, alpha=0.15, lw=0, **kw)


BLUE, RED = style.SERIES[0], style.SERIES[1]


def fig02(data, out, pdf=False):
    """Impulse components vs alpha, e = 1, without friction (J_n) and with f = 0.2 (J)."""
    f0, f2 = reader.load_table(f"{data}/fig02_f0.csv"), reader.load_table(f"{data}/fig02_f0.2.csv")
    fig, ax = _axes(r"Fig 2: impulse on particle 1, $e$ = 1; $v_1$ = (0.89, 0.45), $v_2$ = (0, $-$1)",
                    ylabel=r"impulse $J$ [$m\,|v|$]")
    ax.plot(f0["alpha_deg"], f0["Jn_x"], "-", color=BLUE, label=r"$J_{n,x}$ ($f$ = 0)")
    ax.plot(f0["alpha_deg"], f0["Jn_y"], "-", color=RED, label=r"$J_{n,y}$ ($f$ = 0)")
    ax.plot(f2["alpha_deg"], f2["J_x"], "--", color=BLUE, label=r"$J_x$ ($f$ = 0.2)")
    ax.plot(f2["alpha_deg"], f2["J_y"], "--", color=RED, label=r"$J_y$ ($f$ = 0.2)")
    ax.axvline(reader.load_json(f"{data}/fig02_f0.json")["alpha_max_Jn_deg"], color="k", ls=":", lw=0.8,
               label=r"max $|J_n|$")
    ax.legend()
    return style.save(fig, out, pdf)


_VELOCITY = {"v1_x": r"$V_{1,x}$", "v1_y": r"$V_{1,y}$", "v2_x": r"$V_{2,x}$", "v2_y": r"$V_{2,y}$"}


def _velocities(table, title, out, pdf):
    fig, ax = _axes(title, ylabel=r"post-collision velocity [$|v|$]")
    for col, colour, ls in (("v1_x", BLUE, "-"), ("v1_y", RED, "-"), ("v2_x", BLUE, "--"), ("v2_y", RED, "--")):
        ax.plot(table["alpha_deg"], table[col], ls, color=colour, label=_VELOCITY[col])
    ax.legend()
    return style.save(fig, out, pdf)


_V = r"$v_1$ = (0.89, 0.45), $v_2$ = (0, $-$1)"


def fig03(data, out, pdf=False):
    """Post-collision velocities of both particles, perfect collision."""
    return _velocities(reader.load_table(f"{data}/fig03.csv"), f"Fig 3: $e$ = 1, $f$ = 0; {_V}", out, pdf)


def fig04(data, out, pdf=False):
    """Post-collision velocities, e = 0.6, f = 0.2."""
    return _velocities(reader.load_table(f"{data}/fig04.csv"), f"Fig 4: $e$ = 0.6, $f$ = 0.2; {_V}", out, pdf)


def fig07(data, out, pdf=False):
    """Admissible collision-angle range vs incidence, with eq 13 as printed and corrected."""
    rows = reader.load_json_lines(f"{data}/fig07.jsonl")
    th = np.array([r["incidence_deg"] for r in rows])
    fig, ax = _axes("Fig 7: admissible collision angles on a packed bed", xlabel=style.label("incidence_angle"),
                    ylabel=ALPHA)
    ax.plot(th, [r["alpha_min_deg"] for r in rows], "-", color=BLUE, label=r"$\alpha_{min}$ (geometry)")
    ax.plot(th, [r["alpha_max_deg"] for r in rows], "-", color=RED, label=r"$\alpha_{max}$ (geometry)")
    eq13 = [r for r in rows if "alpha_max_eq13_printed_deg" in r]
    if eq13:
        t13 = [r["incidence_deg"] for r in eq13]
        ax.plot(t13, [r["alpha_max_eq13_printed_deg"] for r in eq13], "k:", label="eq 13 as printed")
        ax.plot(t13, [r["alpha_max_eq13_corrected_deg"] for r in eq13], "--", color=style.SERIES[2],
                label="eq 13 corrected")
    ax.set_ylim(40, 185)
    ax.legend()
    return style.save(fig, out, pdf)


def _bed_panel(ax, table, summary, title):
    ax.plot(table["alpha_deg"], table["v1_x"], "-", color=BLUE, label=r"$V_{1,x}$")
    ax.plot(table["alpha_deg"], table["v1_y"], "-", color=RED, label=r"$V_{1,y}$")
    _shade(ax, summary["continuous_ranges_deg"], color=style.SERIES[2])
    ax.axvline(summary["alpha_min_deg"], color="k", ls=":", lw=0.8)
    ax.axvline(summary["alpha_max_deg"], color="k", ls=":", lw=0.8)
    ranges = ", ".join(f"({lo:.1f}, {hi:.1f})" for lo, hi in summary["continuous_ranges_deg"])
    ax.set_title(f"{title}: continues on {ranges}")
    ax.axhline(0.0, color="0.6", lw=0.6)


FIG08_CASES = (("1", "0"), ("1", "0.6"), ("0.4", "0"), ("0.4", "0.6"))
FIG09_CASES = (("45", "0.707,-0.707"), ("30", "0.866,-0.5"), ("10", "0.984,-0.173"))


def _bed_grid(panels, suptitle, out, pdf):
    style.apply()
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 4.0), sharey=True)
    for ax, (table, summary, title) in zip(axes, panels):
        _bed_panel(ax, table, summary, title)
        ax.set_xlabel(ALPHA)
    axes[0].set_ylabel(r"rebound velocity [$|v|$]")
    axes[0].legend()
    fig.suptitle(suptitle)
    return style.save(fig, out, pdf)


_BED_KEY = r"green: $V_{1,x} > 0$ and $V_{1,y} > 0$; dotted: admissible range"


def fig08(data, out, pdf=False):
    """Rebound from a 500x heavier bed sphere at impact (0.707, -0.707), four (e, f)."""
    panels = [(reader.load_table(f"{data}/fig08_e{e}_f{f}.csv"), reader.load_json(f"{data}/fig08_e{e}_f{f}.json"),
               f"$e$ = {e}, $f$ = {f}") for e, f in FIG08_CASES]
    return _bed_grid(panels, f"Fig 8: impact (0.707, $-$0.707), mass ratio 500; {_BED_KEY}", out, pdf)


def fig09(data, out, pdf=False):
    """Rebound for three incidences, perfect collision."""
    panels = [(reader.load_table(f"{data}/fig09_in{th}.csv"), reader.load_json(f"{data}/fig09_in{th}.json"),
               rf"({v.replace('-', '$-$')}), $\theta_{{in}}$ = {th}$\degree$") for th, v in FIG09_CASES]
    return _bed_grid(panels, f"Fig 9: $e$ = 1, $f$ = 0, mass ratio 500; {_BED_KEY}", out, pdf)


FIG10_INCIDENCES = ("10", "20", "30", "45", "60", "80")


def fig10(data, out, pdf=False):
    """Takeoff angle vs alpha for several incidences, perfect collision; no line across the +-180 deg wrap."""
    fig, ax = _axes(r"Fig 10: takeoff angle, $e$ = 1, $f$ = 0, mass ratio 500 (thick: admissible $\alpha$)",
                    ylabel=style.label("takeoff_angle"))
    for th, colour in zip(FIG10_INCIDENCES, style.SERIES):
        t = reader.load_table(f"{data}/fig10_in{th}.csv")
        takeoff = t["takeoff_deg"]
        ax.plot(*style.break_wraps(t["alpha_deg"], takeoff), lw=0.8, color=colour,
                label=rf"$\theta_{{in}}$ = {th}$\degree$")
        admissible = np.where(t["admissible"] > 0.5, takeoff, np.nan)
        ax.plot(*style.break_wraps(t["alpha_deg"], admissible), lw=2.5, color=colour)
    ax.set_ylim(-180, 180)
    ax.legend()
    return style.save(fig, out, pdf)


def fig11(data, out, pdf=False):
    """Eq 15 mean impulse vs friction for several restitution coefficients, two 1 g grains."""
    rows = reader.load_json_lines(f"{data}/fig11.jsonl")
    style.apply()
    fig, axes = plt.subplots(1, 2, figsize=(9.0, 4.0))
    for e, colour in zip(sorted({r["e"] for r in rows}), style.SERIES):
        sel = sorted((r for r in rows if r["e"] == e), key=lambda r: r["f"])
        f = [r["f"] for r in sel]
        for k, ax in enumerate(axes):
            ax.plot(f, [1e3 * r["mean_impulse"][k] for r in sel], color=colour, label=f"$e$ = {e:g}")
    for k, ax in enumerate(axes):
        ax.set_xlabel(r"friction coefficient $f$")
        ax.set_ylabel(rf"mean impulse $\bar{{J}}_{'xy'[k]}$ [$10^{{-3}}$ N s]")
    axes[0].legend()
    fig.suptitle(r"Fig 11: eq 15 (literal), $m_1$ = $m_2$ = 1 g, $v_1$ = (0.89, 0.45), $v_2$ = (0, $-$0.25) m/s")
    return style.save(fig, out, pdf)


FIGURES = {name: globals()[name] for name in
           ("fig02", "fig03", "fig04", "fig07", "fig08", "fig09", "fig10", "fig11")}


def draw_figures(data, out, only=None, pdf=False):
    """Draws each figure of `only` (default all) from DATA_DIR into OUT_DIR; returns the paths written."""
    os.makedirs(out, exist_ok=True)
    paths = []
    for name in only or sorted(FIGURES):
        paths += FIGURES[name](data, os.path.join(out, f"{name}.png"), pdf)
    return paths
