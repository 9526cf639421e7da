"""The index of a parameter sweep (`saltation sweep SCENE --vary ... -o DIR`, README "Parameter sweeps"):
read DIR/index.h5, export it as CSV, and plot one statistic against one varied key, one line per
combination of the other varied keys. A file that is not a sweep index raises SaltationFileError.
"""
from __future__ import annotations

import csv
import itertools
import os
from dataclasses import dataclass
from typing import Dict, List

import h5py
import numpy as np

from .isolation import read_isolated
from .reader import SaltationFileError, _reading, _text

FILETYPE = "saltation-sweep-index"
SUPPORTED_MAJORS = (1, 2)  # 1.x: a flat list of points; 2.x: a grid over the varied keys
STATUSES = ("done", "skipped-valid", "failed", "pending")

__all__ = ["SweepIndex", "read_index", "write_csv", "plot", "SaltationFileError"]


@dataclass
class SweepIndex:
    path: str
    version: tuple
    keys: Dict[str, np.ndarray]  # varied key -> its value at each point (float or str), in --vary order
    file: List[str]              # point_NNNN.h5, next to the index
    status: List[str]            # done, skipped-valid (valid from an earlier run), failed, pending
    error: List[str]             # the message of a failed point, "" otherwise
    mean: Dict[str, np.ndarray]  # quantity -> mean at each point (NaN unless done)
    stderr: Dict[str, np.ndarray]
    units: Dict[str, str]
    warnings: List[str] = None   # the point's run warnings, one a line ("" if none); 2.x only

    def finished(self) -> np.ndarray:
        return np.isin(self.status, ("done", "skipped-valid"))


def _strings(c, name: str, n: int = None) -> List[str]:
    ds = c.node(name, h5py.Dataset)
    if ds.ndim != 1 or ds.dtype.kind not in "OSU" or (n is not None and ds.shape[0] != n):
        c.fail(f"{name} is {ds.dtype}{list(ds.shape)}, expected {n if n is not None else 'a list of'} strings")
    return [_text(v) for v in ds[()]]


def _header(c) -> tuple:
    found = _text(c.f.attrs.get("filetype"))
    if found != FILETYPE:
        c.fail(f"filetype is '{'<missing>' if found is None else found}', expected '{FILETYPE}'")
    version = np.asarray(c.attr(c.f, "version"))
    if version.shape != (2,) or version.dtype.kind not in "iu" or version[0] not in SUPPORTED_MAJORS:
        c.fail(f"version {version.tolist()!r} is not supported (this reader reads 1.x and 2.x)")
    return tuple(int(v) for v in version)


def _key_values(c, key: str, n: int) -> np.ndarray:
    ds = c.node(f"keys/{key}", h5py.Dataset)
    if ds.dtype.kind == "f":
        return c.array(ds, "f", n)
    return np.array(_strings(c, f"keys/{key}", n), dtype=object)


def _read_v1(c, path: str, version: tuple) -> SweepIndex:
    files = _strings(c, "points/file")
    n = len(files)
    status = _strings(c, "points/status", n)
    keys = [_text(k) for k in c.attr(c.f, "keys")]
    quantities = [_text(q) for q in c.attr(c.f, "quantities")]
    mean = {q: c.array(c.node(f"mean/{q}", h5py.Dataset), "f", n) for q in quantities}
    return SweepIndex(path=path, version=version, keys={k: _key_values(c, k, n) for k in keys}, file=files,
                      status=status, error=_strings(c, "points/error", n), mean=mean,
                      stderr={q: c.array(c.node(f"stderr/{q}", h5py.Dataset), "f", n) for q in quantities},
                      units={q: c.units(c.node(f"mean/{q}", h5py.Dataset)) for q in quantities},
                      warnings=[""] * n)


def _grid(c, name: str, shape: tuple, kinds: str) -> np.ndarray:
    """A grid variable, flattened in point order (the last key fastest)."""
    ds = c.node(name, h5py.Dataset)
    if ds.shape != shape or ds.dtype.kind not in kinds:
        c.fail(f"{name} is {ds.dtype}{list(ds.shape)}, expected {list(shape)} over the varied keys")
    values = ds[()].reshape(-1)
    return np.array([_text(v) for v in values], dtype=object) if kinds == "OSU" else values


def _read_v2(c, path: str, version: tuple) -> SweepIndex:
    keys = [_text(k) for k in c.attr(c.f, "keys")]
    coords = {}
    for k in keys:
        ds = c.node(k, h5py.Dataset)
        if ds.ndim != 1 or ds.dtype.kind not in "fiOSU":
            c.fail(f"{k} is {ds.dtype}{list(ds.shape)}, expected the 1-D values of a varied key")
        coords[k] = ds[()] if ds.dtype.kind in "fi" else np.array([_text(v) for v in ds[()]], dtype=object)
    shape = tuple(len(v) for v in coords.values())
    mesh = np.meshgrid(*[np.arange(n) for n in shape], indexing="ij")  # point k = C-order index
    values = {k: coords[k][m.reshape(-1)] for k, m in zip(keys, mesh)}
    quantities = [_text(q) for q in c.attr(c.f, "quantities")]
    strings = {name: [str(v) for v in _grid(c, name, shape, "OSU")] for name in ("file", "status", "error", "warnings")}
    return SweepIndex(path=path, version=version, keys=values, file=strings["file"], status=strings["status"],
                      error=strings["error"], warnings=strings["warnings"],
                      mean={q: _grid(c, f"mean_{q}", shape, "f") for q in quantities},
                      stderr={q: _grid(c, f"stderr_{q}", shape, "f") for q in quantities},
                      units={q: c.units(c.node(f"mean_{q}", h5py.Dataset)) for q in quantities})


def read_index(path: str, isolate: bool = False, timeout: float = None) -> SweepIndex:
    """DIR/index.h5 of `saltation sweep` (versions 1.x and 2.x); raises SaltationFileError if it is not one or is
    malformed. With `isolate=True`, read in a child process as reader.read_ensemble: a crash or a hang of libhdf5 on
    a damaged index is a SaltationFileError too (after `timeout` seconds at most)."""
    return read_isolated(_read_index, path, isolate, timeout)


def _read_index(path: str) -> SweepIndex:
    with _reading(path) as c:
        version = _header(c)
        index = (_read_v1 if version[0] == 1 else _read_v2)(c, path, version)
        bad = sorted(set(index.status) - set(STATUSES))
        if bad:
            c.fail(f"status has unknown values {bad}")
        return index


def write_csv(index: SweepIndex, out) -> None:
    """One row per point: the varied keys, status, file, error, then mean_Q and stderr_Q of every quantity."""
    writer = csv.writer(out)
    quantities = list(index.mean)
    writer.writerow(list(index.keys) + ["status", "file", "error", "warnings"]
                    + [f"{s}_{q}" for q in quantities for s in ("mean", "stderr")])
    for k in range(len(index.file)):
        writer.writerow([index.keys[key][k] for key in index.keys]
                        + [index.status[k], index.file[k], index.error[k], index.warnings[k]]
                        + [repr(float(v[q][k])) for q in quantities for v in (index.mean, index.stderr)])


def _check_choice(index: SweepIndex, x: str, y: str) -> None:
    if x not in index.keys:
        raise ValueError(f"--x {x} is not a varied key of {index.path} (varied: {', '.join(index.keys)})")
    if y not in index.mean:
        raise ValueError(f"--y {y} is not a quantity of {index.path} (one of {', '.join(index.mean)})")


def _value(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def groups(index: SweepIndex, x: str):
    """(label, point indices in x order) for each combination of the varied keys other than x: numeric x
    sorted by value, text x (a choice key) in the order of the --vary list."""
    others = [k for k in index.keys if k != x]
    combos = {}
    for k in range(len(index.file)):
        combos.setdefault(tuple(index.keys[o][k] for o in others), []).append(k)
    numeric = index.keys[x].dtype != object
    for values, points in combos.items():
        label = ", ".join(f"{o}={_value(v)}" for o, v in zip(others, values))
        yield label or "all points", sorted(points, key=lambda k: index.keys[x][k]) if numeric else points


def positions(index: SweepIndex, x: str):
    """(x position of each point, tick labels or None): the values of a numeric key, or for a text key the
    index of its value among the distinct values in --vary order, with those values as tick labels."""
    values = index.keys[x]
    if values.dtype != object:
        return values.astype(float), None
    categories = list(dict.fromkeys(values))
    return np.array([categories.index(v) for v in values], dtype=float), categories


def plot(index: SweepIndex, x: str, y: str, png: str, pdf: bool = False, isolate: bool = False) -> list:
    """The mean of quantity y (stderr bars) against varied key x, numeric or text; failed and pending points
    are left out, points whose run warned are circled in red; the caption's point file is read as read_ensemble
    with `isolate`. Returns the paths written."""
    _check_choice(index, x, y)
    from . import style
    style.apply()
    fig, ax = style.plt.subplots(figsize=(6.4, 4.4))
    finished = index.finished()
    where, categories = positions(index, x)
    series = list(groups(index, x))
    shift = 0.08 if categories and len(series) > 1 else 0.0  # side by side at one category
    for j, ((label, points), marker) in enumerate(zip(series, itertools.cycle("osD^v<>"))):
        points = [k for k in points if finished[k]]
        ax.errorbar(where[points] + shift * (j - (len(series) - 1) / 2), index.mean[y][points],
                    yerr=index.stderr[y][points], marker=marker, capsize=3, label=label,
                    color=style.SERIES[j % len(style.SERIES)], ls="none" if categories else "-")
    warned = [k for k in range(len(index.file)) if finished[k] and index.warnings[k]]
    if warned:  # a point whose run warned (below threshold, a histogram overflowing, ...): circled, not hidden
        ax.scatter(where[warned], index.mean[y][warned], s=220, facecolors="none", edgecolors="#d62728", lw=1.5,
                   zorder=5, label=f"run warnings ({len(warned)} points; see the index)")
    if categories:
        ax.set_xticks(range(len(categories)), categories)
        ax.set_xlim(-0.5, len(categories) - 0.5)
    ax.set_xlabel(style.key_label(x))
    ax.set_ylabel("mean " + style.label(y, index.units[y]))
    ax.legend()
    ax.set_title(caption(index, isolate), fontsize=8)
    return style.save(fig, png, pdf)


# The scene keys of the caption's parameters, as scene_parameters names them.
CAPTION_KEYS = {"diameter_m": "sediment.diameter", "stage": "flow.transport_stage", "depth_m": "flow.depth"}


def caption(index: SweepIndex, isolate: bool = False) -> str:
    """The sweep's name and finished points, and the scene parameters that stay fixed over it (D, tau*/tau*c,
    depth, from its first finished point file), with the varied ones left out."""
    from . import style
    from .reader import read_ensemble, scene_parameters
    finished = index.finished()
    text = (f"{os.path.basename(os.path.dirname(os.path.abspath(index.path)))}: {int(finished.sum())} of "
            f"{len(index.file)} points finished; bars: $\\pm$ stderr")
    if not finished.any():
        return text
    point = os.path.join(os.path.dirname(index.path), index.file[int(np.argmax(finished))])
    scene = scene_parameters(read_ensemble(point, isolate)) or {}
    fixed = {name: value for name, value in scene.items() if CAPTION_KEYS[name] not in index.keys}
    return ", ".join(style.scene_parts(**fixed) + [text])
