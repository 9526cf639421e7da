"""Shared fixtures: files the engine writes during the test session. The CLI comes from
$SALTATION_BUILD_DIR (default <repo>/build). The tests import the installed package: this file installs the
build's `python` component (`cmake --install BUILD --component python`) into a temporary prefix and puts it first
on sys.path, so that a file missing from the install rules fails here as it would for a user."""
import atexit
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile

import h5py
import pytest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("SALTATION_BUILD_DIR", os.path.join(REPO, "build"))
SCENE = os.path.join(REPO, "experiments", "default.toml")
# An ensemble file of version 2.3 (8 grains x 3 hops, 6 bins a histogram), for the reading of older versions.
OLD_ENSEMBLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "ensemble_v2_3.h5")


def _install_package():
    """The site directory of a fresh install of the package (removed at exit)."""
    prefix = tempfile.mkdtemp(prefix="saltation-install-")
    atexit.register(shutil.rmtree, prefix, True)
    subprocess.run(["cmake", "--install", BUILD, "--prefix", prefix, "--component", "python"], check=True,
                   stdout=subprocess.DEVNULL)
    return os.path.join(prefix, "lib", "saltation", "python")


# PYTHONPATH for the subprocesses a test starts.
SITE = _install_package()
sys.path.insert(0, SITE)


PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def png_dpi(path):
    """(x, y) resolution in dots per inch from the PNG's pHYs chunk (None without one)."""
    data = open(path, "rb").read()
    assert data[:8] == PNG_SIGNATURE, path
    at = 8
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        if kind == b"pHYs":
            x, y, unit = struct.unpack(">IIB", data[at + 8:at + 17])
            assert unit == 1  # pixels per metre
            return x * 0.0254, y * 0.0254
        at += 12 + length
    return None


def assert_png_200dpi(path):
    dpi = png_dpi(path)
    assert dpi is not None and min(dpi) >= 200 - 0.5, (path, dpi)


@pytest.fixture
def captured(monkeypatch):
    """The figures passed to style.save, as {file name: {"suptitle": ..., "axes": [(title, xlabel, ylabel, axes),
    ...], "figure": the figure}}."""
    from saltation.analysis import style
    seen = {}
    save = style.save

    def record(fig, path, pdf=False):
        seen[os.path.basename(path)] = dict(
            suptitle=fig._suptitle.get_text() if fig._suptitle else "",
            axes=[(ax.get_title(), ax.get_xlabel(), ax.get_ylabel(), ax) for ax in fig.axes if ax.get_visible()],
            figure=fig)
        return save(fig, path, pdf)
    monkeypatch.setattr(style, "save", record)
    return seen


def assert_readable(fig, legends_inside=False):
    """Every text of the figure is at least 8 pt at the saved size, and (unless allowed) no legend sits inside
    a panel, on the data."""
    import matplotlib.text
    for text in fig.findobj(matplotlib.text.Text):
        if text.get_visible() and text.get_text().strip():
            assert text.get_fontsize() >= 8, (text.get_text(), text.get_fontsize())
    if not legends_inside:
        assert all(ax.get_legend() is None for ax in fig.axes)


@pytest.fixture(scope="session")
def cli():
    path = os.path.join(BUILD, "saltation")
    if not os.access(path, os.X_OK):
        pytest.fail(f"no saltation binary in {BUILD}: build first or set SALTATION_BUILD_DIR")
    return path


@pytest.fixture(scope="session")
def run(cli, tmp_path_factory):
    """A small ensemble file and the JSON summary the CLI printed for it: every grain flies all its hops (the
    fixed restart: no grain stays at rest), so it records 300 x 10."""
    path = str(tmp_path_factory.mktemp("ensemble") / "small.h5")
    done = subprocess.run([cli, "run", SCENE, "--grains", "300", "--hops", "10", "--seed", "5", "-o", path,
                           "--set", "bed.entrainment=fixed", "--json"], check=True, capture_output=True, text=True)
    return path, json.loads(done.stdout)


@pytest.fixture(scope="session")
def sampled(cli, tmp_path_factory):
    """A small ensemble file with the per-hop records of its first 100 recorded hops (run --samples)."""
    path = str(tmp_path_factory.mktemp("sampled") / "sampled.h5")
    subprocess.run([cli, "run", SCENE, "--grains", "60", "--hops", "10", "--seed", "3", "--samples", "100", "-o", path,
                    "-q"], check=True, capture_output=True)
    return path


@pytest.fixture(scope="session")
def trajectory(cli, tmp_path_factory):
    """A three-hop trajectory file on the regular bed (the bed `plot` draws) and the JSON summary the CLI printed."""
    path = str(tmp_path_factory.mktemp("trajectory") / "hop.h5")
    done = subprocess.run([cli, "trajectory", SCENE, "--takeoff-ustar", "2,2", "--hops", "3", "--set",
                           "bed.geometry=regular", "-o", path, "--json"],
                          check=True, capture_output=True, text=True)
    return path, json.loads(done.stdout)


@pytest.fixture
def edited(tmp_path):
    """edited(src, edit) -> the path of a copy of src after edit(h5py.File opened r+) ran on it."""
    def make(src, edit, name="edited.h5"):
        dst = str(tmp_path / name)
        shutil.copyfile(src, dst)
        with h5py.File(dst, "r+") as f:
            edit(f)
        return dst
    return make
