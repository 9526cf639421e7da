"""One figure style for every plot of the package: mathtext labels with units, a
palette whose model bars and observation bands stay distinguishable where they overlap, PNG at 200 dpi
and PDF on request, and the scene's parameters in the caption line.
"""
import os

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DPI = 200

# Model blue, observations orange: distinguishable where they overlap, also in greyscale.
MODEL = "#1f4e9c"
OBSERVED = "#e08214"
REFERENCE = "0.15"
# Okabe-Ito, for series (colour-blind safe).
SERIES = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000"]

# quantity name -> (mathtext symbol, unit); the unit "" means dimensionless.
_LABELS = {
    "length": (r"$L/D$", ""),
    "height": (r"$H/D$ (lowest point)", ""),
    "height_centre": (r"$H_c/D$ (grain centre)", ""),
    "height_mean_bed": (r"$H_b/D$ (above the mean bed)", ""),
    "takeoff": (r"$\theta_{out}$", "deg"),
    "incidence": (r"$\theta_{in}$", "deg"),
    "takeoff_angle": (r"$\theta_{out}$", "deg"),
    "incidence_angle": (r"$\theta_{in}$", "deg"),
    "collision_angle": (r"$\alpha$", "deg"),
    "velocity": (r"$\bar{u}_p/u_*$", ""),
    "velocity_flux": (r"$L/(T\,u_*)$", ""),
    "moving_velocity": (r"$u_m/u_*$ (moving grains)", ""),
    "duration": (r"$T\,u_*/D$", ""),
    "duration_s": (r"$T$", "s"),
    "rest": (r"$t_{rest}\,u_*/D$", ""),
    "stage": (r"$\tau_*/\tau_{*c}$", ""),
}


# scene key -> mathtext symbol (the x axis of a sweep); other keys are shown as they are.
_KEYS = {
    "flow.transport_stage": r"$\tau_*/\tau_{*c}$",
    "flow.depth": r"depth $h$ [m]",
    "sediment.diameter": r"$D$ [m]",
    "bed.restitution": r"restitution $e$",
    "bed.friction": r"friction $f$",
    "forces.lift_coefficient": r"lift coefficient $C_L$",
    "forces.added_mass_coefficient": r"added-mass coefficient $C_m$",
}


def label(quantity: str, units: str = "") -> str:
    """The axis label of a recorded quantity: its mathtext symbol and, if it has one, its unit."""
    if quantity == "duration" and units == "s":  # the files record the duration in s, not in D/u*
        quantity = "duration_s"
    symbol, unit = _LABELS.get(quantity, (quantity.replace("_", " "), units))
    unit = unit or ("" if units in ("", "D", "1", "u*", "D/u*") else units)
    return f"{symbol} [{unit}]" if unit else symbol


def key_label(key: str) -> str:
    """The axis label of a scene key (`flow.transport_stage` -> $\\tau_*/\\tau_{*c}$)."""
    return _KEYS.get(key, key)


def break_wraps(x, y, jump: float = 180.0):
    """(x, y) as float arrays with a NaN point inserted wherever y jumps by more than `jump` between
    neighbours, so that a line plot of an angle does not draw a segment across its wrap (+-180 deg)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    cuts = np.flatnonzero(np.abs(np.diff(y)) > jump) + 1
    return np.insert(x, cuts, np.nan), np.insert(y, cuts, np.nan)


def scene_parts(diameter_m=None, stage=None, depth_m=None) -> list:
    """The parts of scene_caption that are given (None leaves one out, e.g. the key a sweep varies)."""
    parts = [rf"$D$ = {diameter_m * 1e3:.3g} mm" if diameter_m is not None else "",
             rf"$\tau_*/\tau_{{*c}}$ = {stage:.3g}" if stage is not None else "",
             f"depth {depth_m:.3g} m" if depth_m is not None else ""]
    return [p for p in parts if p]


def scene_caption(diameter_m: float, stage: float, depth_m: float, extra: str = "") -> str:
    """The scene's parameters for a title or caption line: D, tau*/tau*c, depth."""
    return ", ".join(scene_parts(diameter_m, stage, depth_m) + ([extra] if extra else []))


def apply():
    """The package's rcParams; call before making a figure."""
    plt.rcParams.update({
        "font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "legend.fontsize": 8,
        "axes.grid": True, "grid.alpha": 0.3, "savefig.bbox": "tight", "mathtext.default": "regular",
    })


def save(fig, path: str, pdf: bool = False) -> list:
    """Writes PNG at DPI (and a PDF beside it when asked); returns the paths written."""
    fig.tight_layout()
    root, ext = os.path.splitext(path)
    paths = [path if ext else root + ".png"]
    fig.savefig(paths[0], dpi=DPI)
    if pdf:
        paths.append(root + ".pdf")
        fig.savefig(paths[1])
    plt.close(fig)
    return paths
