"""The Python API (saltation.Scene, run, sweep, open) over the extension saltation._core, on the installed
package; and every group of every file kind opened with xarray."""
import os
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest
import xarray as xr

import saltation
import saltation.api
from saltation.analysis import read_ensemble
from conftest import OLD_ENSEMBLE, SCENE, SITE


def test_the_package_and_its_extension_come_from_the_install():
    assert saltation.__file__.startswith(SITE) and saltation.api._core.__file__.startswith(SITE)


def test_scene_errors_name_the_key_and_its_range():
    scene = saltation.Scene.from_toml(SCENE)
    with pytest.raises(saltation.SceneError, match=r"bed\.restitution.*\[0, 1\]"):
        scene.set("bed.restitution", 2.0)
    assert scene.overrides == []  # a refused value leaves the scene as it was
    assert scene.set("bed.restitution", 0.7).to_dict()["bed"]["restitution"] == 0.7
    with pytest.raises(saltation.SceneError, match="bogus"):
        saltation.Scene.from_dict({"flow": {"transport_stage": 2.0}, "bogus": {"key": 1}})
    with pytest.raises(saltation.SceneError, match="no-such.toml"):
        saltation.Scene.from_toml("no-such.toml")
    assert isinstance(saltation.SceneError("x"), ValueError)
    check = saltation.Scene.from_dict({"flow": {"transport_stage": 2.0}}).check()
    assert check["derived"]["transport_stage"] == pytest.approx(2.0)


def test_run_is_the_cli_run_as_a_dataset(cli, tmp_path):
    scene = saltation.Scene.from_toml(SCENE).set("bed.restitution", 0.7)
    ds = saltation.run(scene, grains=30, hops=4, seed=3, threads=2, samples=10)
    path = str(tmp_path / "cli.h5")
    subprocess.run([cli, "run", SCENE, "--set", "bed.restitution=0.7", "--grains", "30", "--hops", "4", "--seed", "3",
                    "--samples", "10", "-q", "-o", path], check=True, capture_output=True)
    ens = read_ensemble(path)
    for name, q in ens.quantities.items():
        assert np.array_equal(ds[f"{name}_counts"].values, q.counts)
        assert np.array_equal(ds[name].values, q.centres) and ds[f"{name}_counts"].dims == (name,)
        assert ds[f"{name}_bounds"].dims == (name, "nv") and ds[name].attrs["bounds"] == f"{name}_bounds"
        assert float(ds[f"{name}_mean"]) == q.mean and float(ds[f"{name}_stderr"]) == q.stderr
        assert ds[f"{name}_mean"].attrs["units"] == q.coordinate_units
    assert {str(k): int(v) for k, v in zip(ds.outcome.values, ds.outcomes.values)} == \
        {k: v for k, v in ens.outcomes.items() if k != "reentrainment"}
    assert ds.joint_incidence_takeoff.dims == ("incidence_angle", "takeoff_angle")
    assert float(ds.joint_incidence_takeoff_r) == ens.joint["incidence_takeoff"].r
    assert float(ds.velocity_flux) == ens.velocity_flux["value"]
    assert np.array_equal(ds.sample_length.values, ens.samples["length"])
    assert ds.attrs["scene_resolved"] == ens.attrs["scene_resolved"]
    assert ds.attrs["git_commit"] == ens.attrs["git_commit"] and ds.attrs["Conventions"] == "CF-1.8"
    assert float(ds.transport_stage) == ens.derived["transport_stage"]


def test_sweep_is_a_grid_over_the_varied_keys():
    scene = saltation.Scene.from_toml(SCENE)
    grid = saltation.sweep(scene, vary={"bed.restitution": [0.6, 0.7], "flow.transport_stage": "2:3:1"},
                           grains=12, hops=3, seed=2)
    assert grid.length_mean.dims == ("bed.restitution", "flow.transport_stage")
    assert grid["bed.restitution"].values.tolist() == [0.6, 0.7]
    assert grid["flow.transport_stage"].values.tolist() == [2, 3]
    point = saltation.run(scene.copy().set("bed.restitution", 0.7).set("flow.transport_stage", 2), grains=12, hops=3,
                          seed=2)
    assert float(grid.length_mean.sel({"bed.restitution": 0.7, "flow.transport_stage": 2})) == float(point.length_mean)
    assert float(grid.velocity_flux.sel({"bed.restitution": 0.6, "flow.transport_stage": 3})) > 0
    with pytest.raises(saltation.SceneError, match="bogus"):
        saltation.sweep(scene, vary={"bogus.key": [1, 2]})


INTERRUPTED = r"""
import signal, sys, threading, time
import saltation
import saltation.api
# Ctrl-C as at a terminal, whatever the runner left: a background job of a non-interactive shell starts with
# SIGINT ignored, and Python then installs no handler for it.
signal.signal(signal.SIGINT, signal.default_int_handler)
ticks = [0]
def tick():
    while True:
        ticks[0] += 1
        time.sleep(0.01)
threading.Thread(target=tick, daemon=True).start()
scene = saltation.Scene.from_toml(sys.argv[1])
print("running", flush=True)
try:
    saltation.run(scene, grains=10**6, hops=50, threads=1)
except KeyboardInterrupt:
    print(f"interrupted {time.monotonic():.3f} ticks {ticks[0]}", flush=True)
"""


def test_ctrl_c_raises_keyboard_interrupt_within_a_second_and_writes_nothing(tmp_path):
    env = dict(os.environ, PYTHONPATH=SITE, TMPDIR=str(tmp_path))
    child = subprocess.Popen([sys.executable, "-c", INTERRUPTED, SCENE], env=env, stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline() == "running\n"
    time.sleep(1.0)  # the grains fly, the GIL released: the ticker thread runs
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=30)
    assert child.returncode == 0, out
    words = out.split()
    assert words[0] == "interrupted" and float(words[1]) - sent < 1.0
    assert int(words[3]) > 20
    assert os.listdir(tmp_path) == []  # no file, no scratch directory


def _groups(path):
    found = ["/"]
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: found.append(name) if isinstance(obj, h5py.Group) else None)
    return found


def _datasets(path, group):
    with h5py.File(path, "r") as f:
        return {k for k, v in f[group].items() if isinstance(v, h5py.Dataset)}


def test_every_group_of_every_file_kind_opens_with_xarray(run, sampled, trajectory):
    for path in (run[0], sampled, trajectory[0]):
        for group in _groups(path):
            with xr.open_dataset(path, engine="h5netcdf", group=group) as ds:  # without phony_dims
                names = set(ds.variables) | set(ds.dims)
                assert _datasets(path, group) <= names, (path, group)
                assert not [d for d in ds.dims if str(d).startswith("phony")]
                assert "units" not in ds.attrs, (path, group)  # units once, on the variables
                for name, v in ds.variables.items():
                    if v.dtype.kind in "fu" and name != "nv":
                        assert "units" in v.attrs, (path, group, name)
        root = xr.open_dataset(path, engine="h5netcdf")
        assert root.attrs["Conventions"] == "CF-1.8" and root.attrs["source"].startswith("saltation ")
        assert root.attrs["title"] and root.attrs["history"].startswith("saltation ")


def test_open_reads_every_file_kind(run, trajectory, cli, tmp_path):
    ens = saltation.open(run[0])
    assert float(ens.length_mean) == read_ensemble(run[0]).quantities["length"].mean
    tr = saltation.open(trajectory[0])
    assert tr.x.dims == ("t",) and tr.length_D.dims == ("hop",) and tr.sample_hop.dims == ("t",)
    table = str(tmp_path / "bed.h5")
    subprocess.run([cli, "bed", "--incidence", "20", "-o", table], check=True, capture_output=True)
    assert "takeoff_deg" in saltation.open(table).variables
    with pytest.raises(saltation.SaltationFileError, match="saltation.read_file"):
        saltation.open(OLD_ENSEMBLE)
