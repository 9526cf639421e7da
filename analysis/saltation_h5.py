"""Reader for `saltation run` ensemble files (layout: README section `output`).

    from saltation_h5 import read_ensemble
    ens = read_ensemble("out/default.h5")
    ens.quantities["length"].mean, ens.quantities["length"].counts, ens.outcomes["rebound"]

The file type and major version are checked; anything else raises SaltationFileError.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Dict

import h5py
import numpy as np

FILETYPE = "saltation-ensemble"
SUPPORTED_MAJOR = 1
QUANTITIES = ("length", "height", "duration", "takeoff_angle", "incidence_angle", "collision_angle", "velocity")


class SaltationFileError(ValueError):
    """The file is not a saltation ensemble file this reader understands."""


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

    @property
    def centres(self) -> np.ndarray:
        return 0.5 * (self.edges[1:] + self.edges[:-1])

    def density(self) -> np.ndarray:
        """Probability density over the binned range (underflow and overflow count in the total)."""
        total = self.counts.sum() + self.underflow + self.overflow
        return self.counts / (total * np.diff(self.edges)) if total else np.zeros(len(self.counts))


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


def _text(value) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)


def read_ensemble(path: str) -> Ensemble:
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise SaltationFileError(f"{path}: cannot open as HDF5 ({e})") from e
    with f:
        filetype = _text(f.attrs.get("filetype", "<missing>"))
        if filetype != FILETYPE:
            raise SaltationFileError(f"{path}: filetype is '{filetype}', expected '{FILETYPE}'")
        version = tuple(int(v) for v in np.atleast_1d(f.attrs.get("version", [])))
        if len(version) != 2 or version[0] != SUPPORTED_MAJOR:
            raise SaltationFileError(f"{path}: version {list(version)} is not supported "
                                     f"(this reader reads {SUPPORTED_MAJOR}.x)")
        attrs = {k: (_text(v) if isinstance(v, (bytes, str)) else v) for k, v in f.attrs.items()}
        ens = Ensemble(path=path, version=version, seed=int(attrs["seed"]), grains=int(attrs["grains"]),
                       hops_per_grain=int(attrs["hops_per_grain"]), burn_in=int(attrs["burn_in"]),
                       scene=attrs["scene"], program_version=attrs["program_version"], attrs=attrs)
        for name in QUANTITIES:
            g = f["hops"][name]
            ens.quantities[name] = Quantity(
                name=name, units=_text(g.attrs["units"]), counts=g["counts"][()], edges=g["edges"][()],
                mean=float(g.attrs["mean"]), std=float(g.attrs["std"]), stderr=float(g.attrs["stderr"]),
                n=int(g.attrs["n"]), underflow=int(g.attrs["underflow"]), overflow=int(g.attrs["overflow"]))
        ens.outcomes = {name: int(ds[0]) for name, ds in f["outcomes"].items()}
        return ens
