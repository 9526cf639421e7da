"""The validation tables and figures of docs/validation.md, from what
experiments/validate.sh writes:

    OUT/runs/CASE.h5                      one run per validation scene (run --samples: every recorded hop)
    OUT/sensitivity/MATERIAL/PARAM/       one `saltation sweep` per model parameter (index.h5 + points)
    OUT/stage/MATERIAL/                   the sweep of flow.transport_stage
    OUT/timing.txt                        NAME|wall s|user s|system s per step

    PYTHONPATH=python /usr/bin/python3 -m saltation.analysis.validation OUT --figures docs/figures/validation \
        [--timing OUT/timing.txt] [--document docs/validation.md] [--pdf]

The incidence-takeoff correlation is recomputed from the per-hop samples (incidence of hop k, takeoff of
hop k+1 of the same grain when hop k ended in a rebound, as the file's /joint/incidence_takeoff), so that
its uncertainty can be estimated: the delete-one-batch jackknife over the engine's 64 batches of consecutive
grains (the hops of one grain may be correlated, which the Fisher interval for independent pairs ignores;
both are given).
"""
from __future__ import annotations

import argparse
import csv
import glob
import math
import os
import re
import sys
import tomllib
from dataclasses import dataclass
from typing import Dict, List, Tuple

import numpy as np

from . import comparison, observations, plotting, style
from .reader import SaltationFileError, read_ensemble
from .sweep import read_index

BATCHES = 64  # the engine's batch count: grains split into min(grains, 64) batches of consecutive grains
# quantity -> key of style.label(), and the statistics shown in the sensitivity and stage tables
STYLE_KEYS = {"takeoff_angle": "takeoff", "incidence_angle": "incidence"}
HOP_STATS = ("length", "height_centre", "takeoff_angle", "incidence_angle", "velocity")
MATERIALS = {"sand": "nino_garcia_1998_sand", "gravel": "nino_1994_gravel_15mm"}


def axis_label(quantity: str, units: str = "") -> str:
    return style.label(STYLE_KEYS.get(quantity, quantity), units)


# ---------------------------------------------------------------- correlation and its uncertainty
def incidence_takeoff_pairs(samples: Dict[str, np.ndarray]):
    """(incidence of hop k, takeoff of hop k+1, grain) for consecutive recorded hops of one grain where hop
    k+1 started with a rebound: the pairs of /joint/incidence_takeoff, within the recorded hops."""
    grain, hop = samples["grain"].astype(np.int64), samples["hop"].astype(np.int64)
    nxt = (grain[1:] == grain[:-1]) & (hop[1:] == hop[:-1] + 1) & (samples["start"][1:] == "rebound")
    return samples["incidence_angle"][:-1][nxt], samples["takeoff_angle"][1:][nxt], grain[1:][nxt]


def batch_of(grain, grains: int, batches: int = BATCHES) -> np.ndarray:
    """The engine's batch of each grain: batch k holds grains [k G / B, (k+1) G / B) (integer division), B =
    min(grains, batches), so grain g is in batch floor(((g + 1) B - 1) / G)."""
    b = min(batches, grains)
    return ((np.asarray(grain, np.int64) + 1) * b - 1) // grains


def _batch_sums(x, y, batch, batches: int) -> np.ndarray:
    """[batches, 6]: n, sum x, sum y, sum x^2, sum y^2, sum xy per batch."""
    cols = (np.ones_like(x), x, y, x * x, y * y, x * y)
    return np.stack([np.bincount(batch, weights=c, minlength=batches) for c in cols], axis=1)


def _r_of(s) -> np.ndarray:
    n, sx, sy, sxx, syy, sxy = np.moveaxis(np.asarray(s, dtype=float), -1, 0)
    cov, vx, vy = sxy - sx * sy / n, sxx - sx * sx / n, syy - sy * sy / n
    return cov / np.sqrt(vx * vy)


def correlation(x, y, grain, grains: int, batches: int = BATCHES) -> Dict[str, float]:
    """Pearson r of the pairs, its jackknife stderr over `batches` batches of consecutive grains (the
    engine's split), and the Fisher z interval that assumes independent pairs."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    sums = _batch_sums(x, y, batch_of(grain, grains, batches), min(batches, grains))
    sums = sums[sums[:, 0] > 0]  # batches without a pair take no part in the jackknife
    total = sums.sum(axis=0)
    r = float(_r_of(total))
    leave_out = _r_of(total[None, :] - sums)
    k = len(sums)
    jack = float(math.sqrt((k - 1) / k * np.sum((leave_out - leave_out.mean()) ** 2))) if k > 1 else math.nan
    n = int(total[0])
    z, dz = math.atanh(r), 1.96 / math.sqrt(n - 3)
    return {"n": n, "r": r, "stderr_jackknife": jack, "batches": k,
            "fisher_low": math.tanh(z - dz), "fisher_high": math.tanh(z + dz),
            "stderr_fisher": (1 - r * r) / math.sqrt(n - 3)}


def detectable_r(n_pairs: int) -> float:
    """The smallest |r| a sample of n independent pairs distinguishes from 0 at 5 % (two-sided, Fisher z)."""
    return math.tanh(1.96 / math.sqrt(n_pairs - 3))


# ---------------------------------------------------------------- the comparison table
@dataclass
class CaseRun:
    name: str
    case: observations.Case
    ens: object
    diameter: float
    stage: float
    depth: float

    def caption(self, extra: str = "") -> str:
        return style.scene_caption(self.diameter, self.stage, self.depth, extra)


def load_run(path: str, cases: Dict[str, observations.Case]) -> CaseRun:
    """A validation run OUT/runs/NAME.h5 with its observation set: the case called NAME, else the case
    nearest in grain size (a variant such as NAME+basset); SaltationFileError if that one does not match."""
    name = os.path.splitext(os.path.basename(path))[0]
    ens = read_ensemble(path)
    case = cases.get(name) or comparison.select(ens, cases)
    why = comparison.mismatch(ens, case)
    if why:
        raise SaltationFileError(f"{path}: {why}")
    scene = tomllib.loads(ens.attrs["scene_resolved"])
    stage = float(scene["flow"].get("transport_stage", math.nan))
    return CaseRun(name, case, ens, float(scene["sediment"]["diameter"]), stage, float(scene["flow"]["depth"]))


def comparison_rows(run: CaseRun) -> List[dict]:
    """comparison.compare's rows, then velocity and velocity_flux (no observation: the model alone)."""
    rows = [dict(r, case=run.name) for r in comparison.compare(run.ens, run.case)]
    v = run.ens.quantities["velocity"]
    rows.append({"case": run.name, "quantity": "velocity", "units": v.units, "mean": v.mean, "stderr": v.stderr,
                 "p05": comparison.quantile(v, 0.05), "p95": comparison.quantile(v, 0.95), "n": v.n})
    if run.ens.velocity_flux:
        f = run.ens.velocity_flux
        rows.append({"case": run.name, "quantity": "velocity_flux", "units": f["units"], "mean": f["value"],
                     "stderr": f["stderr"], "n": v.n})
    return rows


def _point(row) -> str:
    if "observed" not in row:
        return "no observation"
    if row["quantity"] not in ("height", "height_centre"):
        return ""
    which = "grain centre" if row["quantity"] == "height_centre" else "lowest point"
    return which + ("" if row["matches_observation"] else " (alternative)")


def comparison_table(rows: List[dict]) -> List[List[str]]:
    """The table: header row, then one row per (case, quantity)."""
    out = [["case", "quantity", "model mean ± stderr", "model 5–95 %", "observed", "statistic",
            "hops in observed range", "mean inside", "height point"]]
    for r in rows:
        seen = "observed" in r
        p = f"{r['p05']:.3g}–{r['p95']:.3g}" if "p05" in r else "—"
        out.append([r["case"], r["quantity"], f"{r['mean']:.3f} ± {r['stderr']:.3f} {r['units']}", p,
                    f"{r['observed'][0]:g}–{r['observed'][1]:g}" if seen else "—",
                    r.get("observed_statistic", "—"),
                    f"{100 * r['fraction_in_observed_range']:.0f} %" if seen else "—",
                    ("yes" if r["mean_inside_observed_range"] else "**no**") if seen else "—", _point(r)])
    return out


def correlation_rows(run: CaseRun) -> dict:
    """The model's incidence-takeoff correlation next to the file's r and the observation."""
    joint = run.ens.joint.get("incidence_takeoff")
    if not run.ens.samples:
        raise SaltationFileError(f"{run.ens.path}: no /samples (run with --samples) for the correlation")
    x, y, g = incidence_takeoff_pairs(run.ens.samples)
    c = correlation(x, y, g, run.ens.grains)
    c.update(case=run.name, file_r=None if joint is None else joint.r, file_n=None if joint is None else joint.n,
             observed=run.case.correlations[0].observed if run.case.correlations else "—")
    return c


def correlation_table(rows: List[dict]) -> List[List[str]]:
    out = [["case", "pairs", "r (samples)", "r (file, all pairs)", "stderr (jackknife, 64 batches)",
            "95 % (Fisher, independent pairs)", "observed", "smallest r a flume sample of n = 50 / 100 / 300 detects"]]
    for c in rows:
        file_r = "—" if c["file_r"] is None else f"{c['file_r']:.3f} (n = {c['file_n']})"
        detect = " / ".join(f"{detectable_r(n):.2f}" for n in (50, 100, 300))
        out.append([c["case"], str(c["n"]), f"{c['r']:.3f}", file_r, f"{c['stderr_jackknife']:.3f}",
                    f"{c['fisher_low']:.3f}–{c['fisher_high']:.3f}", c["observed"], detect])
    return out


# ---------------------------------------------------------------- hops a video would call saltation
CUTS_D = (-1.0, 0.0, 0.1, 0.25, 0.5)  # lowest-point height thresholds (D; -1: every hop, the random bed's
# lowest); the sources' criterion is not known


def batch_mean(values, grain, grains: int, batches: int = BATCHES):
    """(mean, stderr) with the engine's ratio estimator over batches of consecutive grains."""
    b, batch = min(batches, grains), batch_of(grain, grains, batches)
    n = np.bincount(batch, minlength=b).astype(float)
    total = np.bincount(batch, weights=values, minlength=b)
    mean = total.sum() / n.sum()
    used = n > 0
    m_b = total[used] / n[used]
    k = int(used.sum())
    err = math.sqrt(k / (k - 1) * np.sum(n[used] ** 2 * (m_b - mean) ** 2)) / n.sum() if k > 1 else math.nan
    return float(mean), float(err)


def cut_rows(run: CaseRun, cuts=CUTS_D) -> List[List[str]]:
    """Mean length and heights over the hops whose lowest point rose at least h_min above the bed crest."""
    s, rows = run.ens.samples, []
    for h_min in cuts:
        keep = s["height"] >= h_min
        cells = [run.name, f"{h_min:g}", f"{100 * keep.mean():.0f} %"]
        for q in ("length", "height_centre", "height"):
            m, e = batch_mean(s[q][keep], s["grain"][keep], run.ens.grains)
            cells.append(f"{m:.2f} ± {e:.2g}")
        rows.append(cells)
    return rows


def cut_table(runs: List[CaseRun]) -> List[List[str]]:
    head = ["case", "lowest point ≥ [D]", "hops kept", "length [D]", "centre height [D]", "lowest point [D]"]
    return [head] + [row for run in runs for row in cut_rows(run)]


# ---------------------------------------------------------------- the bed's spacing in the hop lengths
LATTICE_SPAN_D = (1.5, 10.5)  # the lengths whose period-1-D content is measured (D): whole periods, past the pops


def lattice_amplitude(lengths) -> Tuple[float, float, int]:
    """|<exp(2 pi i L / D)>| over the lengths inside LATTICE_SPAN_D, its noise level 1/sqrt(n) and n.

    A density smooth over many periods of 1 D gives 0 (within the noise); landings locked to bed grains one D
    apart give the density's relative modulation at that period over 2 (a density 1 + a cos(2 pi L) gives a/2)."""
    lo, hi = LATTICE_SPAN_D
    x = np.asarray(lengths, dtype=float)
    x = x[(x > lo) & (x < hi)]
    if x.size == 0:
        return math.nan, math.nan, 0
    return float(abs(np.mean(np.exp(2j * math.pi * x)))), 1.0 / math.sqrt(x.size), int(x.size)


def first_bin_ratio(lengths, width: float = 0.5) -> float:
    """Hops in [0, width) D over the mean count per width in [width, 3 width): the pocket pops' excess."""
    x = np.asarray(lengths, dtype=float)
    first = np.count_nonzero((x >= 0.0) & (x < width))
    after = np.count_nonzero((x >= width) & (x < 3.0 * width)) / 2.0
    return first / after if after > 0 else math.nan


def lattice_table(runs: List[CaseRun]) -> List[List[str]]:
    head = ["case", "hops in 1.5–10.5 D", "period-1-D amplitude a/2", "noise level", "first 0.5 D bin / next two"]
    rows = []
    for run in runs:
        amp, noise, n = lattice_amplitude(run.ens.samples["length"])
        rows.append([run.name, str(n), f"{amp:.3f}", f"{noise:.3f}",
                     f"{first_bin_ratio(run.ens.samples['length']):.2f}"])
    return [head] + rows


# ---------------------------------------------------------------- tables out
def write_table(table: List[List[str]], root: str) -> List[str]:
    """root.md (a markdown table) and root.csv."""
    with open(root + ".md", "w", encoding="utf-8") as fh:
        fh.write("| " + " | ".join(table[0]) + " |\n|" + "---|" * len(table[0]) + "\n")
        for row in table[1:]:
            fh.write("| " + " | ".join(row) + " |\n")
    with open(root + ".csv", "w", newline="", encoding="utf-8") as fh:
        csv.writer(fh).writerows([[c.replace("**", "") for c in row] for row in table])
    return [root + ".md", root + ".csv"]


# ---------------------------------------------------------------- histograms with the observed ranges
def plot_histograms(run: CaseRun, path: str, pdf: bool = False) -> List[str]:
    """Length, centre height (and lowest point), incidence and takeoff, each against its observed range."""
    style.apply()
    fig, axes = plt_subplots(2, 2, (9.2, 7.2))
    quantities = comparison.observed_quantities(run.ens, run.case)
    for ax, obs in zip(axes.flat, run.case.observations):
        alternative = quantities[obs.alternative] if obs.alternative else None
        plotting.comparison_panel(ax, quantities[obs.compare_with], obs, alternative)
    plotting.legend_below(fig, axes.flat)
    fig.suptitle(f"{run.case.label}\n{run.caption(f'{run.ens.grains} grains x {run.ens.hops_per_grain} hops')}")
    return style.save(fig, path, pdf)


def plot_joint(run: CaseRun, corr: dict, path: str, pdf: bool = False) -> List[str]:
    """The joint histogram of (incidence of hop k, takeoff of hop k+1) with the observed ranges boxed."""
    import matplotlib.patches as patches
    from matplotlib.colors import LogNorm
    style.apply()
    j = run.ens.joint["incidence_takeoff"]
    fig, axes = plt_subplots(1, 1, (4.6, 4.0))
    ax = axes[0, 0]
    counts = np.ma.masked_equal(j.counts.T.astype(float), 0)
    ax.grid(False)
    mesh = ax.pcolormesh(j.x_edges, j.y_edges, counts, cmap="Blues", shading="flat", norm=LogNorm())
    fig.colorbar(mesh, ax=ax, label="pairs per bin")
    ranges = {o.quantity: o for o in run.case.observations}
    inc, out = ranges.get("incidence_angle"), ranges.get("takeoff_angle")
    if inc and out:
        ax.add_patch(patches.Rectangle((inc.low, out.low), inc.high - inc.low, out.high - out.low, fill=False,
                                       edgecolor=style.OBSERVED, lw=1.5, ls="--", label="observed ranges"))
    ax.set_xlim(0, 60)
    ax.set_ylim(0, 90)
    ax.set_xlabel(axis_label("incidence_angle", "deg") + " of hop k")
    ax.set_ylabel(axis_label("takeoff_angle", "deg") + " of hop k+1")
    ax.set_title(f"r = {corr['r']:.3f} $\\pm$ {corr['stderr_jackknife']:.3f} (observed: {corr['observed']})\n"
                 + run.caption())
    ax.legend(loc="upper right")
    return style.save(fig, path, pdf)


def plt_subplots(rows: int, cols: int, size):
    import matplotlib.pyplot as plt
    return plt.subplots(rows, cols, figsize=size, squeeze=False)


# ---------------------------------------------------------------- sweeps: sensitivity and stage
@dataclass
class SweepPoint:
    value: object
    mean: Dict[str, float]
    stderr: Dict[str, float]
    key: str = ""  # the varied scene key
    scene: tuple = ()  # (D [m], tau*/tau*c, depth [m]) of the point, for the captions


def _scene_of(ens) -> tuple:
    scene = tomllib.loads(ens.attrs["scene_resolved"])
    return (float(scene["sediment"]["diameter"]), float(scene["flow"].get("transport_stage", math.nan)),
            float(scene["flow"]["depth"]))


def _captions(by_material: Dict[str, List[SweepPoint]], stage: bool = True) -> str:
    """One caption per material from its first point: D, (tau*/tau*c,) depth."""
    parts = []
    for material, points in by_material.items():
        d, st, depth = points[0].scene
        parts.append(f"{material} " + (style.scene_caption(d, st, depth) if stage else
                                       rf"$D$ = {d * 1e3:.3g} mm, depth {depth:.3g} m"))
    return "; ".join(parts)


def sweep_points(index_path: str) -> List[SweepPoint]:
    """The finished points of a one-key sweep: the hop statistics, velocity_flux and r(incidence, takeoff)
    (r and velocity_flux from the point files; r's stderr is the Fisher value for independent pairs)."""
    index = read_index(index_path)
    key = next(iter(index.keys))
    out = []
    for k, done in enumerate(index.finished()):
        if not done:
            continue
        ens = read_ensemble(os.path.join(os.path.dirname(index_path), index.file[k]))
        mean = {q: float(index.mean[q][k]) for q in HOP_STATS}
        err = {q: float(index.stderr[q][k]) for q in HOP_STATS}
        mean["velocity_flux"], err["velocity_flux"] = ens.velocity_flux["value"], ens.velocity_flux["stderr"]
        j = ens.joint["incidence_takeoff"]
        mean["r"], err["r"] = j.r, (1 - j.r ** 2) / math.sqrt(max(j.n - 3, 1))
        _bed_phase(ens, float(index.mean["height_mean_bed"][k]), float(index.stderr["height_mean_bed"][k]), mean, err)
        value = index.keys[key][k]
        out.append(SweepPoint(float(value) if index.keys[key].dtype != object else str(value), mean, err, key,
                              _scene_of(ens)))
    return out


def _bed_phase(ens, height_mean_bed: float, height_stderr: float, mean: Dict[str, float], err: Dict[str, float]):
    """The bed's statistics of a point: the height above the mean bed, the shares of flown hops ending in a
    deposit and of grains still at rest at the end, and (moment-balance) the moving grains' velocity and the share
    of the time rolling; NaN where the file has none."""
    nan = math.nan
    mean["height_mean_bed"], err["height_mean_bed"] = height_mean_bed, height_stderr
    flown = sum(v for k, v in ens.outcomes.items() if k != "reentrainment")
    mean["deposition"], err["deposition"] = ens.outcomes.get("deposition", 0) / max(flown, 1), nan
    stayed = ens.rest["stayed_at_rest"] if ens.rest else 0
    mean["stayed_at_rest"], err["stayed_at_rest"] = stayed / ens.grains, nan
    rolling = ens.rolling or {}
    mean["moving_velocity"] = rolling.get("moving_velocity", nan)
    err["moving_velocity"] = rolling.get("moving_velocity_stderr", nan)
    mean["share_rolling"], err["share_rolling"] = rolling.get("share_rolling", nan), nan


def sensitivity_table(results: Dict[str, Dict[str, List[SweepPoint]]]) -> List[List[str]]:
    """results[parameter][material] -> points: one row per (parameter, value, material)."""
    stats = HOP_STATS + ("velocity_flux", "r")
    out = [["parameter", "value", "material"] + [s.replace("_angle", "") for s in stats]]
    for param, by_material in results.items():
        for material, points in by_material.items():
            for p in points:
                out.append([param, f"{p.value:g}" if isinstance(p.value, float) else p.value, material]
                           + [f"{p.mean[s]:.3g} ± {p.stderr[s]:.2g}" for s in stats])
    return out


def _positions(points: List[SweepPoint]):
    """x positions and tick labels: the values themselves if numeric, else 0, 1, ... with the names."""
    if all(isinstance(p.value, float) for p in points):
        return [p.value for p in points], None
    return list(range(len(points))), [str(p.value) for p in points]


def _obs_band(ax, case: observations.Case, quantity: str, colour):
    for o in case.observations:
        if o.compare_with == quantity:
            ax.axhspan(o.low, o.high, facecolor="none", edgecolor=colour, hatch="///", lw=0.8, alpha=0.6)


def plot_sensitivity(param: str, by_material: Dict[str, List[SweepPoint]], cases, path: str,
                     pdf: bool = False) -> List[str]:
    """The hop statistics against one parameter, sand and gravel, mean +- stderr; observed bands hatched."""
    style.apply()
    stats = HOP_STATS + ("r",)
    fig, axes = plt_subplots(2, 3, (10.5, 5.8))
    for (material, points), colour, marker in zip(by_material.items(), style.SERIES, "os"):
        x, ticks = _positions(points)
        for ax, s in zip(axes.flat, stats):
            ax.errorbar(x, [p.mean[s] for p in points], yerr=[p.stderr[s] for p in points], color=colour,
                        marker=marker, capsize=3, lw=1.0, label=material)
            if s in ("length", "height_centre"):  # the angle ranges span the whole axis
                _obs_band(ax, cases[MATERIALS[material]], s, colour)
            if ticks:
                ax.set_xticks(x, ticks)
    for ax, s in zip(axes.flat, stats):
        ax.set_ylabel(r"$r(\theta_{in}, \theta_{out})$" if s == "r" else axis_label(s, "deg" if "angle" in s else ""))
        ax.set_xlabel(next(iter(by_material.values()))[-1].key or param)
    plotting.legend_below(fig, axes.flat)
    fig.suptitle(f"sensitivity to {param}: mean $\\pm$ stderr, hatched: observed; scenes experiments/validation/\n"
                 + _captions(by_material))
    return style.save(fig, path, pdf)


# Published forms u_p = a (u* - b u*c), not checked against the papers (docs/validation.md, "Transport stage").
RECALLED_VELOCITY_LAWS = {"Fernandez Luque & van Beek 1976": (11.5, 0.7), "Lajeunesse et al. 2010": (4.4, 1.0)}


FIT_FROM_STAGE = 1.0  # the law's form holds above the threshold of motion only


def velocity_fit(stages, velocity):
    """(a, b) of u_p = a (u* - b u*c), i.e. u_p/u* = a - a b stage^-1/2, by least squares over the finite
    velocities at stages >= FIT_FROM_STAGE."""
    stages, velocity = np.asarray(stages, float), np.asarray(velocity, float)
    keep = (stages >= FIT_FROM_STAGE) & np.isfinite(velocity)
    slope, intercept = np.polyfit(1.0 / np.sqrt(stages[keep]), velocity[keep], 1)
    return float(intercept), float(-slope / intercept)


def fitted_velocity(points: List[SweepPoint]) -> str:
    """The velocity the flume laws describe: the moving grains' (hops and rolling) where the file has it, else
    the hops' mean."""
    return "moving_velocity" if all(np.isfinite(p.mean.get("moving_velocity", math.nan)) for p in points) else "velocity"


def _velocity_lines(ax, fits, top: float):
    grid = np.linspace(1.0, top, 100)
    for (material, (a, b)), colour in zip(fits.items(), style.SERIES):
        ax.plot(grid, a * (1 - b * grid ** -0.5), color=colour, ls="--", lw=0.8,
                label=rf"{material} fit: {a:.3g}$(u_*-${b:.2g}$u_{{*c}})$")
    for (name, (a, b)), ls in zip(RECALLED_VELOCITY_LAWS.items(), (":", "-.")):
        factor = "" if b == 1 else f"{b:g}"
        ax.plot(grid, a * (1 - b * grid ** -0.5), color=style.REFERENCE, ls=ls, lw=0.8,
                label=rf"{name}: {a:g}$(u_*-${factor}$u_{{*c}})$")


def plot_stage(by_material: Dict[str, List[SweepPoint]], cases, path: str, pdf: bool = False) -> List[str]:
    """Length, centre height, velocity and velocity_flux against tau*/tau*c, sand and gravel."""
    style.apply()
    fig, axes = plt_subplots(2, 2, (8.4, 6.4))
    fitted = {m: fitted_velocity(pts) for m, pts in by_material.items()}
    panels = ("length", "height_centre", fitted[next(iter(fitted))], "velocity_flux")
    for (material, points), colour, marker in zip(by_material.items(), style.SERIES, "os"):
        x = np.array([p.value for p in points])
        for ax, s in zip(axes.flat, panels):
            s = fitted[material] if s in ("velocity", "moving_velocity") else s
            ax.errorbar(x, [p.mean[s] for p in points], yerr=[p.stderr[s] for p in points], color=colour,
                        marker=marker, capsize=3, lw=1.0, label=material)
            _obs_band(ax, cases[MATERIALS[material]], s, colour)
    fits = {m: velocity_fit([p.value for p in pts], [p.mean[fitted[m]] for p in pts]) for m, pts in by_material.items()}
    _velocity_lines(axes[1, 0], fits, max(p.value for pts in by_material.values() for p in pts))
    for ax, s in zip(axes.flat, panels):
        ax.set_xlabel(style.label("stage"))
        ax.set_ylabel(axis_label(s))
    plotting.legend_below(fig, axes.flat, ncol=3)
    fig.suptitle(r"transport stage: mean $\pm$ stderr; hatched: observed (stage of the flume runs unknown)" + "\n"
                 + _captions(by_material, stage=False))
    return style.save(fig, path, pdf)


def _cell(mean: float, stderr: float, percent: bool = False) -> str:
    if not np.isfinite(mean):
        return "—"
    if percent:
        return f"{100 * mean:.3g}"
    return f"{mean:.3g} ± {stderr:.2g}" if np.isfinite(stderr) else f"{mean:.3g}"


def stage_table(by_material: Dict[str, List[SweepPoint]]) -> List[List[str]]:
    stats = ("length", "height_centre", "height_mean_bed", "velocity", "moving_velocity", "velocity_flux",
             "takeoff_angle", "incidence_angle", "r")
    shares = ("deposition", "stayed_at_rest", "share_rolling")
    out = [["material", "tau*/tau*c"] + [s.replace("_angle", "") for s in stats]
           + ["deposition %", "stayed at rest %", "rolling % of time"]]
    for material, points in by_material.items():
        for p in points:
            out.append([material, f"{p.value:g}"] + [_cell(p.mean[s], p.stderr[s]) for s in stats]
                       + [_cell(p.mean[s], math.nan, percent=True) for s in shares])
    return out


def velocity_fit_table(by_material: Dict[str, List[SweepPoint]]) -> List[List[str]]:
    """The fit of u_p = a (u* - b u*c) per material, next to the flume laws of that form."""
    out = [["velocity", f"over tau*/tau*c >= {FIT_FROM_STAGE:g}", "a", "b"]]
    for material, points in by_material.items():
        v = fitted_velocity(points)
        a, b = velocity_fit([p.value for p in points], [p.mean[v] for p in points])
        out.append([f"{material}, model ({v.replace('_', ' ')})", "least squares", f"{a:.3g}", f"{b:.2g}"])
    for name, (a, b) in RECALLED_VELOCITY_LAWS.items():
        out.append([name, "flume law", f"{a:g}", f"{b:g}"])
    return out


# ---------------------------------------------------------------- everything
def timing_table(path: str) -> List[List[str]]:
    """validate.sh's timing file (NAME|wall|user|system) as a table."""
    out = [["step", "wall [s]", "CPU [s]"]]
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            parts = line.strip().split("|")
            if len(parts) == 4 and parts[0] != "total":
                out.append([parts[0], parts[1], f"{float(parts[2]) + float(parts[3]):.1f}"])
    return out


def sensitivity_results(root: str) -> Dict[str, Dict[str, List[SweepPoint]]]:
    """OUT/sensitivity/MATERIAL/PARAM/index.h5 -> results[param][material]; Basset gets the scenes' own
    "off" from the splash-law sweep's uniform point (the scene itself)."""
    results: Dict[str, Dict[str, List[SweepPoint]]] = {}
    for index in sorted(glob.glob(os.path.join(root, "*", "*", "index.h5"))):
        param, material = os.path.basename(os.path.dirname(index)), os.path.basename(os.path.dirname(os.path.dirname(index)))
        results.setdefault(param, {})[material] = sweep_points(index)
    for param in results:  # sand first, as MATERIALS
        results[param] = {m: results[param][m] for m in MATERIALS if m in results[param]}
    for material, points in results.get("basset", {}).items():
        ref = [p for p in results.get("splash_law", {}).get(material, []) if p.value == "uniform"]
        results["basset"][material] = [SweepPoint("off", r.mean, r.stderr, "forces.basset", r.scene)
                                       for r in ref] + points
    return results


def build(out: str, figures: str, timing: str = None, pdf: bool = False) -> List[str]:
    """Every table and figure from validate.sh's OUT directory into `figures`; returns the paths written."""
    os.makedirs(figures, exist_ok=True)
    cases, written = observations.load_all(), []
    runs = sorted((load_run(p, cases) for p in glob.glob(os.path.join(out, "runs", "*.h5"))),
                  key=lambda r: (r.diameter, r.name))
    rows, corr = [r for run in runs for r in comparison_rows(run)], [correlation_rows(run) for run in runs]
    if runs:
        written += write_table(comparison_table(rows), os.path.join(figures, "comparison"))
        written += write_table(correlation_table(corr), os.path.join(figures, "correlation"))
        written += write_table(cut_table(runs), os.path.join(figures, "saltation_cut"))
        written += write_table(lattice_table(runs), os.path.join(figures, "lattice"))
    for run, c in zip(runs, corr):
        written += plot_histograms(run, os.path.join(figures, f"hist_{run.name}.png"), pdf)
        written += plot_joint(run, c, os.path.join(figures, f"joint_{run.name}.png"), pdf)
    sens = sensitivity_results(os.path.join(out, "sensitivity"))
    for param, by_material in sens.items():
        written += plot_sensitivity(param, by_material, cases, os.path.join(figures, f"sensitivity_{param}.png"), pdf)
    if sens:
        written += write_table(sensitivity_table(sens), os.path.join(figures, "sensitivity"))
    stage = {m: sweep_points(p) for m in MATERIALS
             for p in [os.path.join(out, "stage", m, "index.h5")] if os.path.exists(p)}
    if stage:
        written += plot_stage(stage, cases, os.path.join(figures, "stage.png"), pdf)
        written += write_table(stage_table(stage), os.path.join(figures, "stage"))
        written += write_table(velocity_fit_table(stage), os.path.join(figures, "velocity_fit"))
    if timing and os.path.exists(timing):
        written += write_table(timing_table(timing), os.path.join(figures, "timing"))
    return written


def fill_document(doc: str, figures: str) -> List[str]:
    """Replaces the text between `<!-- begin:table:NAME -->` and `<!-- end:table:NAME -->` in `doc` by
    figures/NAME.md; returns the names filled (a table not written this time is left as it was)."""
    with open(doc, encoding="utf-8") as fh:
        text = fh.read()
    filled = []
    for name in sorted(set(re.findall(r"<!-- begin:table:([\w.+-]+) -->", text))):
        table = os.path.join(figures, name + ".md")
        if not os.path.exists(table):
            continue
        begin, end = f"<!-- begin:table:{name} -->", f"<!-- end:table:{name} -->"
        head, rest = text.split(begin, 1)
        with open(table, encoding="utf-8") as fh:
            text = head + begin + "\n" + fh.read() + end + rest.split(end, 1)[1]
        filled.append(name)
    with open(doc, "w", encoding="utf-8") as fh:
        fh.write(text)
    return filled


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="saltation.analysis.validation", description=__doc__.split("\n\n")[0])
    p.add_argument("out", help="the output directory of experiments/validate.sh")
    p.add_argument("--figures", default="docs/figures/validation", help="where the figures and tables go")
    p.add_argument("--timing", help="validate.sh's timing file, tabulated into timing.md/.csv")
    p.add_argument("--pdf", action="store_true", help="also write each figure as PDF")
    p.add_argument("--document", help="a markdown file whose <!-- begin:table:NAME --> blocks get the tables")
    args = p.parse_args(argv)
    try:
        for path in build(args.out, args.figures, args.timing, args.pdf):
            print(path)
        if args.document:
            print(f"{args.document}: tables {', '.join(fill_document(args.document, args.figures))}")
    except (SaltationFileError, observations.ObservationDataError) as e:
        print(f"saltation.analysis.validation: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
