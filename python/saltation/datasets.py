"""The files the engine writes as one xarray.Dataset each (docs/python.md): `saltation.open(path)`.

Every group of an ensemble or trajectory file opens with xarray (docs/file_format.md); this module only renames
their variables so that they fit in one Dataset: `length_counts` along the coordinate `length` (the bin
centres, with `length_bounds` and `length_edges`), `length_mean`, `length_stderr`, ..., `rebound_length_counts`,
`joint_incidence_takeoff` along `incidence_angle` and `takeoff_angle`, `outcomes` along `outcome`, `rest_mean`,
`velocity_flux`, `sample_length` along `sample`, and the derived quantities under their keys.
"""
import h5py
import numpy as np
import xarray as xr

from .analysis import sweep
from .analysis.isolation import read_isolated
from .analysis.reader import ENSEMBLE_FILETYPE, TRAJECTORY_FILETYPE, SaltationFileError, read_file

__all__ = ["open_file"]


def _group(path: str, group: str) -> xr.Dataset:
    with xr.open_dataset(path, engine="h5netcdf", group=group) as ds:
        return ds.load()


def _histogram(ds: xr.Dataset, q: str, prefix: str) -> xr.Dataset:
    """/hops/Q or /hops_rebound/Q with its names prefixed; the bins become the coordinate `q`."""
    names = {"centres": q, "edges": f"{q}_edges", "bounds": f"{q}_bounds"}
    names.update({v: f"{prefix}{q}_{v}" for v in ds.data_vars if v not in names})
    ds = ds.rename(names)
    ds[q].attrs["bounds"] = f"{q}_bounds"
    return ds


def _joint(ds: xr.Dataset, name: str) -> xr.Dataset:
    x, y = ds.attrs["x"], ds.attrs["y"]
    ds = ds.drop_vars(["x_bounds", "y_bounds"]).rename({"x": x, "y": y, "x_edges": f"{x}_edges", "y_edges": f"{y}_edges"})
    ds = ds.rename({v: f"joint_{name}" if v == "counts" else f"joint_{name}_{v}" for v in ds.data_vars})
    ds.attrs = {}
    return ds


def _prefixed(ds: xr.Dataset, prefix: str, names=None) -> xr.Dataset:
    return ds.rename({v: (names or {}).get(v, f"{prefix}{v}") for v in ds.data_vars})


def _members(path: str, group: str):
    with h5py.File(path, "r") as f:
        return sorted(f[group]) if group in f else []


def _ensemble(path: str) -> xr.Dataset:
    parts = [_histogram(_group(path, f"hops/{q}"), q, "") for q in _members(path, "hops")]
    parts += [_histogram(_group(path, f"hops_rebound/{q}"), q, "rebound_").drop_vars(f"{q}_bounds")
              for q in _members(path, "hops_rebound")]
    parts += [_joint(_group(path, f"joint/{j}"), j) for j in _members(path, "joint")]
    parts.append(_prefixed(_group(path, "rest"), "rest_"))
    parts.append(_prefixed(_group(path, "velocity_flux"), "", {"value": "velocity_flux", "stderr": "velocity_flux_stderr"}))
    parts.append(_prefixed(_group(path, "outcomes"), "", {"hops": "outcomes"}))
    if _members(path, "samples"):
        parts.append(_prefixed(_group(path, "samples"), "sample_"))
    return parts


def _trajectory(path: str):
    return [_group(path, "trajectory").rename({"hop": "sample_hop"}), _group(path, "hops")]


def open_file(path, isolate: bool = False, timeout: float = None) -> xr.Dataset:
    """An ensemble or trajectory file as one Dataset (root attributes, /derived as variables), any other file
    the engine writes (a sweep index, a table) as its root group; loaded into memory, the file closed. An ensemble
    or trajectory file (and a sweep index) is first checked by the reader (saltation.read_file: its structure, then
    its data). With `isolate=True` both run in a child process, so that a file on which libhdf5 crashes or hangs
    raises SaltationFileError (after `timeout` seconds at most, as read_file)."""
    return read_isolated(_open, path, isolate, timeout)


def _open(path: str) -> xr.Dataset:
    try:
        with h5py.File(path, "r") as f:
            filetype = f.attrs.get("filetype")
            version = tuple(np.asarray(f.attrs.get("version", [0, 0])).tolist())
    except OSError as e:
        raise SaltationFileError(f"{path}: cannot open as HDF5 ({e})") from e
    filetype = filetype.decode() if isinstance(filetype, bytes) else filetype
    if filetype == sweep.FILETYPE:
        sweep.read_index(path)
    if filetype not in (ENSEMBLE_FILETYPE, TRAJECTORY_FILETYPE):
        return _group(path, "/")
    if version[0] < 3:
        raise SaltationFileError(f"{path}: version {list(version)} opens with saltation.read_file, not as a "
                                 "Dataset (version 3.0 and later)")
    read_file(path)  # the structure and data checks first: a damaged file is one SaltationFileError
    parts = _ensemble(path) if filetype == ENSEMBLE_FILETYPE else _trajectory(path)
    derived = _group(path, "derived")
    ds = xr.merge(parts + [derived], combine_attrs="override")  # each variable keeps its units and long name
    ds.attrs = dict(_group(path, "/").attrs, regime=derived.attrs.get("regime", ""))
    return ds
