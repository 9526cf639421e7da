"""Readers for the files the `saltation` CLI writes (layout: README sections `output` and `cli-run`).

    from saltation.analysis.reader import read_ensemble
    ens = read_ensemble("out/default.h5")
    ens.quantities["length"].mean, ens.quantities["length"].counts, ens.outcomes["rebound"]

`read_ensemble` and `read_trajectory` check the file type, the major version and the structure (groups,
datasets, attributes, dtypes, shapes, counts that add up; the shapes and dtypes of a group's columns before any
of them is read); anything else, including a file that is not HDF5 or is truncated or corrupted, raises
SaltationFileError. With `isolate=True` (as the command line reads) they read in a child process (isolation.py),
so that a file on which libhdf5 itself crashes, or is still reading after `timeout` seconds (default:
isolation.default_timeout), raises SaltationFileError too, at 10-100 ms a file. Extra attributes and groups are ignored; the quantities are the groups found under /hops. Versions 1.x (fixed-length
byte strings, histograms of counts and edges) and 2.x (variable-length UTF-8 strings; each histogram also has `centres` and `bounds`
as netCDF dimension scales, with units and long names) are read; the layout is docs/file_format.md.
From 2.1 on, an ensemble also has `nonfinite` per quantity, /velocity_flux, the joint histograms under
/joint (`ens.joint["incidence_takeoff"].counts[i, j]`, `.r`) and, after `run --samples N`, the per-hop
records under /samples (`ens.samples["length"]`, `ens.samples["start"]`); older files read with these empty.
From 2.2 on, `ens.quantities_rebound` holds the histograms of /hops_rebound (the recorded hops that started
with a rebound, the same layout as /hops) and `ens.rest` the attributes of /rest (the rests of deposited
grains: `ens.rest["mean_D_ustar"]`, `ens.rest["mean_s"]`, ...); files 2.0-2.1 read with {} and None.
From 2.3 on, a trajectory's per-hop `outcomes` and `starts` are the string datasets /hops/outcome and
/hops/start (before: attributes of /hops, limited by HDF5 to about 4000 hops).
In 3.x the statistics (mean, std, n, ...; /rest, /velocity_flux, /joint, /derived) are scalar datasets instead
of attributes, the outcomes one dataset /outcomes/hops along its labels, and the units are only those of the
variables (the short symbols `D`, `u*`, `s`, `deg` of `Quantity.units` are derived from them).
"""
from __future__ import annotations

import json
import tomllib
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import h5py
import numpy as np

from .errors import SaltationFileError
from .isolation import read_isolated

ENSEMBLE_FILETYPE = "saltation-ensemble"
TRAJECTORY_FILETYPE = "saltation-trajectory"
SUPPORTED_MAJORS = (1, 2, 3)
TRAJECTORY_COLUMNS = ("t", "x", "y", "u", "v", "hop")  # the /trajectory datasets every version has


@dataclass
class Quantity:
    name: str
    units: str
    counts: np.ndarray  # uint64, one per bin
    edges: np.ndarray   # float64, bins + 1
    mean: float
    std: float
    stderr: float
    n: int
    underflow: int
    overflow: int
    long_name: str = ""                # 2.x: the long_name of the bin centres, e.g. "hop length"
    coordinate_units: str = ""         # 2.x: UDUNITS-2 units of the bins, e.g. "0.0005 m", "degree", "s"
    units_si_factor: Optional[float] = None  # 2.x, quantities in D or u*: D in m, u* in m/s; None otherwise
    nonfinite: int = 0                 # 2.1: NaN or infinite values, in neither the counts nor the moments

    @property
    def centres(self) -> np.ndarray:
        return 0.5 * (self.edges[1:] + self.edges[:-1])

    def density(self) -> np.ndarray:
        """Probability density over the binned range (underflow and overflow count in the total)."""
        total = self.counts.sum() + self.underflow + self.overflow
        return self.counts / (total * np.diff(self.edges)) if total else np.zeros(len(self.counts))


@dataclass
class Joint:
    """A 2-D histogram of pairs (x, y): counts[i, j] holds the pairs with x in bin i and y in bin j."""
    name: str
    x: str                 # quantity on axis 0, e.g. "incidence_angle"
    y: str                 # quantity on axis 1, e.g. "takeoff_angle"
    x_units: str
    y_units: str
    counts: np.ndarray     # uint64 [len(x_edges) - 1, len(y_edges) - 1]
    x_edges: np.ndarray
    y_edges: np.ndarray
    n: int                 # finite pairs: counts.sum() + outside
    r: float               # Pearson r over the n pairs (nan if undefined)
    outside: int           # finite pairs with a value outside its range
    nonfinite: int         # pairs with a NaN or infinite value


@dataclass
class Ensemble:
    path: str
    version: tuple
    seed: int
    grains: int
    hops_per_grain: int
    burn_in: int
    scene: str
    program_version: str
    quantities: Dict[str, Quantity] = field(default_factory=dict)
    outcomes: Dict[str, int] = field(default_factory=dict)
    attrs: Dict[str, object] = field(default_factory=dict)  # every root attribute
    joint: Dict[str, Joint] = field(default_factory=dict)            # 2.1: /joint
    samples: Dict[str, np.ndarray] = field(default_factory=dict)     # 2.1, run --samples: one value per hop
    velocity_flux: Optional[Dict[str, object]] = None                # 2.1: {"value", "stderr", "units"}
    quantities_rebound: Dict[str, Quantity] = field(default_factory=dict)  # 2.2: /hops_rebound
    rest: Optional[Dict[str, object]] = None                         # 2.2: the attributes of /rest
    rolling: Optional[Dict[str, float]] = None                       # 3.0, moment-balance: /rolling
    derived: Dict[str, object] = field(default_factory=dict)         # 2.0: the attributes of /derived
    resolved: Dict[str, object] = field(default_factory=dict)        # scene_resolved parsed as TOML ({} if absent)
    warnings: List[str] = field(default_factory=list)                # the run's warnings (root `warnings`)


@dataclass
class Trajectory:
    path: str
    version: tuple
    seed: int
    scene: str
    program_version: str
    points: Dict[str, np.ndarray] = field(default_factory=dict)  # /trajectory columns, one value per sample
    hops: Dict[str, np.ndarray] = field(default_factory=dict)    # /hops columns, one value per hop
    outcomes: List[str] = field(default_factory=list)             # one per hop
    starts: List[str] = field(default_factory=list)               # one per hop: "rebound" or "entrainment"
    attrs: Dict[str, object] = field(default_factory=dict)
    derived: Dict[str, object] = field(default_factory=dict)
    resolved: Dict[str, object] = field(default_factory=dict)


MAX_UNITS_LENGTH = 64  # the longest units attribute a reader takes ("0.0005 m", "<u*> m/s", ...)


class _Checker:
    """Typed access to one open file; a missing or mistyped item raises a SaltationFileError naming it."""

    def __init__(self, path: str, f: h5py.File):
        self.path, self.f = path, f

    def fail(self, what: str):
        raise SaltationFileError(f"{self.path}: {what}")

    def node(self, name: str, kind):
        obj = self.f.get(name)
        what = "group" if kind is h5py.Group else "dataset"
        if obj is None:
            self.fail(f"missing {what} {name}")
        if not isinstance(obj, kind):
            self.fail(f"{name} is not a {what}")
        return obj

    def members(self, group: h5py.Group, kind) -> Dict[str, object]:
        return {name: self.node(f"{group.name}/{name}", kind) for name in sorted(group.keys())}

    def attr(self, obj, name: str):
        """The attribute `name` of obj, or (version 3) the value of its scalar dataset `name`."""
        if isinstance(obj, h5py.Group) and isinstance(obj.get(name), h5py.Dataset) and obj[name].shape == ():
            return obj[name][()]
        if name not in obj.attrs:
            what = "dataset or attribute" if isinstance(obj, h5py.Group) and obj.name != "/" else "attribute"
            self.fail(f"{obj.name} has no {what} '{name}'")
        return obj.attrs[name]

    def text(self, obj, name: str) -> str:
        value = self.attr(obj, name)
        value = value.decode() if isinstance(value, bytes) else value
        if not isinstance(value, str):
            self.fail(f"attribute '{name}' of {obj.name} is not a string")
        # h5py decodes invalid UTF-8 in variable-length strings to lone surrogates instead of failing.
        try:
            value.encode()
        except UnicodeEncodeError as e:
            raise UnicodeDecodeError("utf-8", value.encode(errors="surrogateescape"), e.start, e.end,
                                     f"invalid UTF-8 in attribute '{name}' of {obj.name}") from None
        return value

    def units(self, obj) -> str:
        """The `units` attribute of obj: a unit, a few characters (a damaged heap string reads as kilobytes of
        whatever follows it, where libhdf5 does not crash on it)."""
        value = self.text(obj, "units")
        if len(value) > MAX_UNITS_LENGTH or not value.isprintable():
            self.fail(f"corrupted or unreadable (the units of {obj.name} are {len(value)} characters, not a unit)")
        return value

    def number(self, obj, name: str, kinds: str):
        value = np.asarray(self.attr(obj, name))
        if value.size != 1 or value.dtype.kind not in kinds:
            self.fail(f"attribute '{name}' of {obj.name} is {value.dtype}{list(value.shape)}, expected one "
                      f"{'number' if 'f' in kinds else 'integer'}")
        return value.reshape(()).item()

    def count(self, obj, name: str) -> int:
        value = int(self.number(obj, name, "iu"))
        if value < 0:
            self.fail(f"attribute '{name}' of {obj.name} is negative ({value})")
        return value

    def real(self, obj, name: str) -> float:
        return float(self.number(obj, name, "f"))

    def vector(self, ds: h5py.Dataset, kinds: str, length: int = None) -> h5py.Dataset:
        """ds, checked to be 1-D of a dtype kind in `kinds` (and `length` long) from its metadata alone."""
        if ds.ndim != 1 or ds.dtype.kind not in kinds:
            self.fail(f"{ds.name} is {ds.dtype}{list(ds.shape)}, expected a 1-D "
                      f"{ {'u': 'unsigned integer', 'f': 'float'}.get(kinds, 'numeric')} array")
        if length is not None and ds.shape[0] != length:
            self.fail(f"{ds.name} has {ds.shape[0]} values, expected {length}")
        return ds

    def array(self, ds: h5py.Dataset, kinds: str, length: int = None) -> np.ndarray:
        return self.vector(ds, kinds, length)[()]

    def columns(self, group: str, datasets: Dict[str, h5py.Dataset]) -> None:
        """The datasets of `group` have one length (from their metadata, before the big reads)."""
        if len({ds.shape[:1] for ds in datasets.values()}) > 1:
            self.fail(f"the datasets under {group} differ in length: "
                      + ", ".join(f"{k}{list(ds.shape[:1])}" for k, ds in datasets.items()))


@contextmanager
def _reading(path: str):
    """A _Checker on the open file; low-level errors of a damaged file become SaltationFileError."""
    try:
        f = h5py.File(path, "r")
    except (OSError, ValueError) as e:
        raise SaltationFileError(f"{path}: cannot open as HDF5 ({e})") from e
    try:
        with f:
            yield _Checker(path, f)
    except SaltationFileError:
        raise
    except (OSError, RuntimeError, KeyError, ValueError, TypeError) as e:  # UnicodeDecodeError is a ValueError
        raise SaltationFileError(f"{path}: corrupted or unreadable ({type(e).__name__}: {e})") from e


def _has(obj, name: str) -> bool:
    """Whether obj has the attribute or (version 3) the scalar dataset `name`."""
    return name in obj.attrs or isinstance(obj.get(name), h5py.Dataset)


def _symbol(units: str) -> str:
    """The short symbol of a version-3 unit: "0.0005 m" (a D) -> "D", "0.047 m/s" (a u*) -> "u*", "degree" -> "deg"."""
    if units.endswith(" m/s"):
        return "u*"
    if units.endswith(" m"):
        return "D"
    return {"degree": "deg"}.get(units, units)


def _text(value):
    return value.decode(errors="replace") if isinstance(value, bytes) else value


def _header(c: _Checker, filetype: str) -> tuple:
    found = _text(c.f.attrs.get("filetype"))
    if not isinstance(found, str) or found != filetype:
        c.fail(f"filetype is '{'<missing>' if found is None else found}', expected '{filetype}'")
    version = np.asarray(c.attr(c.f, "version"))
    if version.shape != (2,) or version.dtype.kind not in "iu":
        c.fail(f"version {version.tolist()!r} is not two integers [major, minor]")
    if version[0] not in SUPPORTED_MAJORS:
        c.fail(f"version {version.tolist()} is not supported (this reader reads "
               f"{', '.join(f'{m}.x' for m in SUPPORTED_MAJORS)})")
    return tuple(int(v) for v in version)


def _provenance(c: _Checker, filetype: str) -> Dict[str, object]:
    """The root items both file types share, as keyword arguments of Ensemble and Trajectory."""
    return dict(path=c.path, version=_header(c, filetype), seed=c.count(c.f, "seed"), scene=c.text(c.f, "scene"),
                program_version=c.text(c.f, "program_version"),
                attrs={name: _text(value) for name, value in c.f.attrs.items()},
                derived=_derived(c), resolved=_resolved(c))


def _derived(c: _Checker) -> Dict[str, object]:
    """/derived: numbers as float, the `_units` and `regime` attributes as str ({} in files without it)."""
    if "derived" not in c.f:
        return {}
    g = c.node("/derived", h5py.Group)
    if "regime" in g.attrs and len(g):  # version 3: datasets with units
        out = {name: c.real(g, name) for name in sorted(g.keys())}
        out.update({f"{name}_units": c.text(g[name], "units") for name in sorted(g.keys())})
        out["regime"] = c.text(g, "regime")
        return dict(sorted(out.items()))
    return {name: c.text(g, name) if name.endswith("_units") or name == "regime" else c.real(g, name)
            for name in sorted(g.attrs)}


def _resolved(c: _Checker) -> Dict[str, object]:
    """The root attribute scene_resolved as a TOML table ({} in files without it)."""
    if "scene_resolved" not in c.f.attrs:
        return {}
    try:
        return tomllib.loads(c.text(c.f, "scene_resolved"))
    except tomllib.TOMLDecodeError as e:
        c.fail(f"scene_resolved is not TOML ({e})")


def _warnings(c: _Checker) -> List[str]:
    if "warnings" not in c.f.attrs:
        return []
    values = np.atleast_1d(c.attr(c.f, "warnings"))
    if values.ndim != 1 or (values.size and values.dtype.kind not in "OSU"):
        c.fail(f"attribute 'warnings' of / is {values.dtype}{list(values.shape)}, expected strings")
    return [str(_text(v)) for v in values]


def _bins(c: _Checker, g: h5py.Group, edges: np.ndarray) -> Dict[str, object]:
    """Version 2: centres and bounds agree with the edges; units and long names on every dataset."""
    bins = len(edges) - 1
    centres = c.array(c.node(f"{g.name}/centres", h5py.Dataset), "f", bins)
    bounds = c.node(f"{g.name}/bounds", h5py.Dataset)
    if bounds.shape != (bins, 2) or bounds.dtype.kind != "f":
        c.fail(f"{bounds.name} is {bounds.dtype}{list(bounds.shape)}, expected float [{bins}, 2]")
    if not np.allclose(centres, 0.5 * (edges[1:] + edges[:-1]), rtol=1e-12, atol=0):
        c.fail(f"{g.name}/centres are not the midpoints of the edges")
    if not np.array_equal(bounds[()], np.stack([edges[:-1], edges[1:]], axis=1)):
        c.fail(f"{g.name}/bounds are not the pairs of edges")
    for name in ("counts", "centres", "edges", "bounds"):
        for attribute in ("long_name", "units"):
            c.text(g[name], attribute)
    coordinate = g["centres"]
    factor = c.real(coordinate, "units_si_factor") if "units_si_factor" in coordinate.attrs else None
    return dict(long_name=c.text(coordinate, "long_name"), coordinate_units=c.text(coordinate, "units"),
                units_si_factor=factor)


def _quantity(c: _Checker, name: str, g: h5py.Group, major: int) -> Quantity:
    counts = c.array(c.node(f"{g.name}/counts", h5py.Dataset), "u")
    edges = c.array(c.node(f"{g.name}/edges", h5py.Dataset), "f", len(counts) + 1)
    if len(counts) == 0:
        c.fail(f"{g.name}/counts is empty")
    if not np.all(np.isfinite(edges)) or not np.all(np.diff(edges) > 0):
        c.fail(f"{g.name}/edges are not {len(counts) + 1} finite increasing values")
    bins = _bins(c, g, edges) if major >= 2 else {}
    units = c.text(g, "units") if major < 3 else _symbol(bins["coordinate_units"])
    q = Quantity(name=name, units=units, counts=counts, edges=edges, mean=c.real(g, "mean"),
                 std=c.real(g, "std"), stderr=c.real(g, "stderr"), n=c.count(g, "n"),
                 underflow=c.count(g, "underflow"), overflow=c.count(g, "overflow"),
                 nonfinite=c.count(g, "nonfinite") if _has(g, "nonfinite") else 0, **bins)
    binned = int(counts.sum(dtype=np.uint64)) + q.underflow + q.overflow
    if binned != q.n:
        c.fail(f"{g.name}: counts + underflow + overflow = {binned}, but n = {q.n}")
    _check_moments(c, g.name, q)
    return q


def _check_moments(c: _Checker, name: str, q: Quantity) -> None:
    """The moments agree with the counts: the mean lies within the bins' bounds on it (finite values in
    underflow or overflow only open one side), std and stderr are non-negative (NaN where too few hops)."""
    if q.n == 0:
        return
    if not np.isfinite(q.mean):
        c.fail(f"{name}: mean is {q.mean} with n = {q.n}")
    below = (float(q.counts @ q.edges[:-1]) + q.overflow * q.edges[-1]) / q.n if q.underflow == 0 else -np.inf
    above = (float(q.counts @ q.edges[1:]) + q.underflow * q.edges[0]) / q.n if q.overflow == 0 else np.inf
    slack = 1e-9 * max(abs(q.edges[0]), abs(q.edges[-1]), 1.0)
    if not below - slack <= q.mean <= above + slack:
        c.fail(f"{name}: mean {q.mean:.6g} is outside [{below:.6g}, {above:.6g}], the bounds its counts give")
    for what, value, may_be_nan in (("std", q.std, q.n < 2), ("stderr", q.stderr, True)):
        if not (value >= 0 and np.isfinite(value)) and not (may_be_nan and np.isnan(value)):
            c.fail(f"{name}: {what} is {value}")


def read_ensemble(path: str, isolate: bool = False, timeout: float = None) -> Ensemble:
    """The ensemble file `path` written by `saltation run`; raises SaltationFileError if it is not one."""
    return read_isolated(_read_ensemble, path, isolate, timeout)


def read_trajectory(path: str, isolate: bool = False, timeout: float = None) -> Trajectory:
    """The HDF5 file `path` written by `saltation trajectory -o FILE.h5`; raises SaltationFileError if not."""
    return read_isolated(_read_trajectory, path, isolate, timeout)


def read_file(path: str, isolate: bool = False, timeout: float = None):
    """An Ensemble or a Trajectory, whichever `path` holds (by its filetype)."""
    return read_isolated(_read_file, path, isolate, timeout)


def _read_ensemble(path: str) -> Ensemble:
    with _reading(path) as c:
        common = _provenance(c, ENSEMBLE_FILETYPE)
        ens = Ensemble(grains=c.count(c.f, "grains"), hops_per_grain=c.count(c.f, "hops_per_grain"),
                       burn_in=c.count(c.f, "burn_in"), **common)
        groups = c.members(c.node("/hops", h5py.Group), h5py.Group)
        if not groups:
            c.fail("/hops holds no quantity")
        ens.quantities = {name: _quantity(c, name, g, ens.version[0]) for name, g in groups.items()}
        if "hops_rebound" in c.f:
            ens.quantities_rebound = _rebound_quantities(c, ens)
        if "rest" in c.f:
            ens.rest = _rest(c)
        if "rolling" in c.f:
            ens.rolling = _rolling(c)
        ens.outcomes = _outcomes(c)
        _check_outcomes(c, ens)
        ens.warnings = _warnings(c)
        if "joint" in c.f:
            ens.joint = {name: _joint(c, name, g) for name, g in c.members(c.node("/joint", h5py.Group), h5py.Group).items()}
            _check_joint_bins(c, ens)
        if "samples" in c.f:
            ens.samples = _samples(c)
            _check_samples(c, ens)
        if "velocity_flux" in c.f:
            g = c.node("/velocity_flux", h5py.Group)
            units = c.text(g, "units") if ens.version[0] < 3 else _symbol(c.text(g["value"], "units"))
            ens.velocity_flux = dict(value=c.real(g, "value"), stderr=c.real(g, "stderr"), units=units)
        return ens


def _outcomes(c: _Checker) -> Dict[str, int]:
    """/outcomes: the dataset `hops` along the labels `outcome` and `reentrainment` (3.x), or one dataset each."""
    g = c.node("/outcomes", h5py.Group)
    if "outcome" not in g:
        return {name: int(c.array(ds, "u", 1)[0]) for name, ds in c.members(g, h5py.Dataset).items()}
    labels = c.node("/outcomes/outcome", h5py.Dataset)[()]
    hops = c.array(c.node("/outcomes/hops", h5py.Dataset), "u", len(labels))
    out = {str(_text(label)): int(v) for label, v in zip(labels, hops)}
    out["reentrainment"] = c.count(g, "reentrainment")
    return dict(sorted(out.items()))


def _check_outcomes(c: _Checker, ens: Ensemble) -> None:
    """Every flown hop has one outcome (reentrainment counts a later takeoff); no quantity holds more hops
    than were recorded."""
    if "hops_flown" in c.f.attrs:
        flown = c.count(c.f, "hops_flown")
        ended = sum(v for k, v in ens.outcomes.items() if k != "reentrainment")
        if ended != flown:
            c.fail(f"/outcomes sum to {ended} hops, but hops_flown = {flown}")
    recorded = ens.grains * ens.hops_per_grain
    for q in ens.quantities.values():
        if q.n + q.nonfinite > recorded:
            c.fail(f"/hops/{q.name} has n + nonfinite = {q.n + q.nonfinite}, more than the {recorded} recorded hops")


def _rebound_quantities(c: _Checker, ens: Ensemble) -> Dict[str, Quantity]:
    """/hops_rebound: each quantity over a subset of the hops of /hops, on the same bins."""
    groups = c.members(c.node("/hops_rebound", h5py.Group), h5py.Group)
    out = {name: _quantity(c, name, g, ens.version[0]) for name, g in groups.items()}
    for name, q in out.items():
        whole = ens.quantities.get(name)
        if whole is not None and (q.n > whole.n or not np.array_equal(q.edges, whole.edges)):
            c.fail(f"/hops_rebound/{name} is not a subset of /hops/{name} on its bins")
    return out


def _rest(c: _Checker) -> Dict[str, object]:
    g = c.node("/rest", h5py.Group)
    if "mean" in g:  # version 3: in D/u*, with the factor to seconds
        factor = c.real(g["mean"], "units_si_factor")
        rest = {f"{name}_D_ustar": c.real(g, name) for name in ("mean", "std", "stderr")}
        rest.update(mean_s=rest["mean_D_ustar"] * factor, D_ustar_s=factor, n=c.count(g, "n"),
                    stayed_at_rest=c.count(g, "stayed_at_rest"))
        return rest
    rest = {name: c.real(g, name) for name in ("mean_D_ustar", "std_D_ustar", "stderr_D_ustar", "mean_s", "D_ustar_s")}
    rest.update(n=c.count(g, "n"), stayed_at_rest=c.count(g, "stayed_at_rest"))
    return rest


def _rolling(c: _Checker) -> Dict[str, float]:
    """/rolling: the time shares, the moving grains' velocity (u*), the steps' means (D, s, u*) and count, and the
    lift-offs that fell back into their pocket."""
    g = c.node("/rolling", h5py.Group)
    out = {name: c.real(g, name) for name in ("share_rest", "share_rolling", "share_flight", "moving_velocity",
                                              "moving_velocity_stderr")}
    for step in ("length", "duration", "velocity"):
        s = c.node(f"/rolling/{step}", h5py.Group)
        out[f"step_{step}"], out[f"step_{step}_stderr"] = c.real(s, "mean"), c.real(s, "stderr")
    out["steps"] = c.count(c.node("/rolling/length", h5py.Group), "n")
    out["rocks"] = c.count(g, "rocks") if _has(g, "rocks") else 0  # from version 3.1
    return out


def _joint(c: _Checker, name: str, g: h5py.Group) -> Joint:
    x_edges = c.array(c.node(f"{g.name}/x_edges", h5py.Dataset), "f")
    y_edges = c.array(c.node(f"{g.name}/y_edges", h5py.Dataset), "f")
    counts = c.node(f"{g.name}/counts", h5py.Dataset)
    shape = (len(x_edges) - 1, len(y_edges) - 1)
    if counts.shape != shape or counts.dtype.kind != "u":
        c.fail(f"{counts.name} is {counts.dtype}{list(counts.shape)}, expected unsigned integer {list(shape)}")
    for edges, axis in ((x_edges, "x_edges"), (y_edges, "y_edges")):
        if len(edges) < 2 or not np.all(np.isfinite(edges)) or not np.all(np.diff(edges) > 0):
            c.fail(f"{g.name}/{axis} are not finite increasing values")
    v3 = isinstance(g.get("x"), h5py.Dataset)
    x_units, y_units = ((_symbol(c.text(g["x"], "units")), _symbol(c.text(g["y"], "units"))) if v3
                        else (c.text(g, "x_units"), c.text(g, "y_units")))
    j = Joint(name=name, x=c.text(g, "x"), y=c.text(g, "y"), x_units=x_units, y_units=y_units,
              counts=counts[()], x_edges=x_edges, y_edges=y_edges, n=c.count(g, "n"), r=c.real(g, "r"),
              outside=c.count(g, "outside"), nonfinite=c.count(g, "nonfinite"))
    if int(j.counts.sum(dtype=np.uint64)) + j.outside != j.n:
        c.fail(f"{g.name}: counts + outside = {int(j.counts.sum()) + j.outside}, but n = {j.n}")
    if not (abs(j.r) <= 1.0 + 1e-12 or np.isnan(j.r)):
        c.fail(f"{g.name}: r = {j.r} is not a correlation coefficient")
    return j


def _check_joint_bins(c: _Checker, ens: Ensemble) -> None:
    """A joint histogram is binned like the /hops histograms of its two quantities."""
    for j in ens.joint.values():
        for axis, quantity, edges in (("x", j.x, j.x_edges), ("y", j.y, j.y_edges)):
            q = ens.quantities.get(quantity)
            if q is not None and not np.array_equal(edges, q.edges):
                c.fail(f"/joint/{j.name}/{axis}_edges are not the edges of /hops/{quantity}")


def _check_samples(c: _Checker, ens: Ensemble) -> None:
    """The per-hop records are recorded hops in grain order, and each centre height is its lowest point + D/2."""
    s = ens.samples
    if "grain" in s and len(s["grain"]) and (np.any(np.diff(s["grain"].astype(np.int64)) < 0)
                                             or s["grain"].max() >= ens.grains):
        c.fail(f"/samples/grain is not in grain order within the {ens.grains} grains")
    if "hop" in s and len(s["hop"]) and (s["hop"].min() < ens.burn_in
                                         or s["hop"].max() >= ens.burn_in + ens.hops_per_grain):
        c.fail(f"/samples/hop holds a hop outside the recorded hops {ens.burn_in}..{ens.burn_in + ens.hops_per_grain - 1}")
    if "height" in s and "height_centre" in s:
        finite = np.isfinite(s["height"])
        if not np.allclose(s["height_centre"][finite], s["height"][finite] + 0.5, rtol=0, atol=1e-9):
            c.fail("/samples/height_centre is not /samples/height + 0.5 D")


def _samples(c: _Checker) -> Dict[str, np.ndarray]:
    """/samples: numeric columns, and `start` as an array of str ("rebound" or "entrainment")."""
    group = c.node("/samples", h5py.Group)
    datasets = {name: c.vector(ds, "OSU" if name == "start" else "fiu")
                for name, ds in c.members(group, h5py.Dataset).items() if name != "sample"}  # 3.x: the scale
    c.columns("/samples", datasets)
    columns = {name: ds[()] for name, ds in datasets.items()}
    if "start" in columns:
        columns["start"] = np.array([str(_text(v)) for v in columns["start"]], dtype=str)
        if not set(columns["start"]) <= {"rebound", "entrainment"}:
            c.fail("/samples/start holds values other than 'rebound' and 'entrainment'")
    return columns


def _columns(c: _Checker, group: str, skip=()) -> Dict[str, np.ndarray]:
    datasets = {name: c.vector(ds, "fiu") for name, ds in c.members(c.node(group, h5py.Group), h5py.Dataset).items()
                if name not in skip}
    c.columns(group, datasets)
    return {name: ds[()] for name, ds in datasets.items()}


def _read_trajectory(path: str) -> Trajectory:
    with _reading(path) as c:
        tr = Trajectory(**_provenance(c, TRAJECTORY_FILETYPE))
        tr.points = _columns(c, "/trajectory")
        missing = [name for name in TRAJECTORY_COLUMNS if name not in tr.points]
        if missing:
            c.fail(f"missing dataset{'s' if len(missing) > 1 else ''} " + ", ".join(f"/trajectory/{m}" for m in missing))
        as_datasets = tr.version >= (2, 3)
        tr.hops = _columns(c, "/hops", skip=("outcome", "start", "hop") if as_datasets else ())
        if as_datasets:
            tr.outcomes, tr.starts = _hop_strings(c, "outcome", True), _hop_strings(c, "start", True)
        else:
            tr.outcomes = _hop_strings(c, "outcomes", False)
            tr.starts = _hop_strings(c, "starts", False) if "starts" in c.f["/hops"].attrs else []
        lengths = {len(v) for v in tr.hops.values()}
        if lengths and lengths != {len(tr.outcomes)}:
            c.fail(f"/hops has {len(tr.outcomes)} outcomes but columns of {sorted(lengths)} values")
        if tr.starts and len(tr.starts) != len(tr.outcomes):
            c.fail(f"/hops has {len(tr.starts)} starts but {len(tr.outcomes)} outcomes")
        _check_path(c, tr)
        return tr


def _check_path(c: _Checker, tr: Trajectory) -> None:
    """The samples are finite, in time order, and each belongs to one of the file's hops."""
    for name in ("t", "x", "y"):
        if name in tr.points and not np.all(np.isfinite(tr.points[name])):
            c.fail(f"/trajectory/{name} holds non-finite values")
    if "t" in tr.points and np.any(np.diff(tr.points["t"]) < 0):
        c.fail("/trajectory/t is not in time order")
    hop = tr.points.get("hop")
    if hop is not None and hop.size and (hop.min() < 0 or hop.max() >= len(tr.outcomes)):
        c.fail(f"/trajectory/hop holds {int(hop.max())}, but the file has {len(tr.outcomes)} hops")


def _hop_strings(c: _Checker, name: str, dataset: bool) -> List[str]:
    """One string per hop: the dataset /hops/NAME (from 2.3), or the attribute NAME of /hops (before)."""
    what = f"/hops/{name}" if dataset else f"attribute '{name}' of /hops"
    values = np.atleast_1d(c.node(f"/hops/{name}", h5py.Dataset)[()] if dataset
                           else c.attr(c.node("/hops", h5py.Group), name))
    if values.ndim != 1 or values.dtype.kind not in "OSU":
        c.fail(f"{what} is {values.dtype}{list(values.shape)}, expected strings")
    return [str(_text(v)) for v in values]


def file_type(path: str) -> str:
    """The filetype of an ensemble or trajectory file; SaltationFileError for any other file."""
    with _reading(path) as c:
        filetype = _text(c.f.attrs.get("filetype"))
        if not isinstance(filetype, str) or filetype not in (ENSEMBLE_FILETYPE, TRAJECTORY_FILETYPE):
            c.fail(f"filetype is '{'<missing>' if filetype is None else filetype}', expected "
                   f"'{ENSEMBLE_FILETYPE}' or '{TRAJECTORY_FILETYPE}'")
    return filetype


def _read_file(path: str):
    return _read_trajectory(path) if file_type(path) == TRAJECTORY_FILETYPE else _read_ensemble(path)


def scene_parameters(data) -> Optional[Dict[str, float]]:
    """{"diameter_m", "stage", "depth_m"} of an Ensemble's or Trajectory's scene (scene_resolved, the stage
    from /derived), or None when the file does not record them (before scene_resolved existed)."""
    sediment, flow = data.resolved.get("sediment", {}), data.resolved.get("flow", {})
    stage = data.derived.get("transport_stage", flow.get("transport_stage"))
    values = (sediment.get("diameter"), stage, flow.get("depth"))
    if not all(isinstance(v, (int, float)) for v in values):
        return None
    return dict(zip(("diameter_m", "stage", "depth_m"), map(float, values)))


def load_table(path):
    """A CSV table of the CLI with a header row, as a dict of column name -> float array."""
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=float)
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def load_json(path):
    with open(path) as fh:
        return json.load(fh)


def load_json_lines(path):
    with open(path) as fh:
        return [json.loads(line) for line in fh if line.strip()]
