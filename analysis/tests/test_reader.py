"""The ensemble reader (analysis/saltation_h5.py) and the Nino-Garcia comparison on a small real run.
The CLI comes from $SALTATION_BUILD_DIR (default <repo>/build)."""
import contextlib
import io
import json
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(REPO, "analysis"))
import compare_nino_garcia  # noqa: E402
from saltation_h5 import QUANTITIES, Quantity, SaltationFileError, read_ensemble  # noqa: E402

BUILD = os.environ.get("SALTATION_BUILD_DIR", os.path.join(REPO, "build"))
SCENE = os.path.join(REPO, "experiments", "default.toml")


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    cli = os.path.join(BUILD, "saltation")
    if not os.access(cli, os.X_OK):
        pytest.fail(f"no saltation binary in {BUILD}: build first or set SALTATION_BUILD_DIR")
    path = str(tmp_path_factory.mktemp("ensemble") / "small.h5")
    done = subprocess.run([cli, "run", SCENE, "--grains", "300", "--hops", "10", "--seed", "5", "-o", path,
                           "--json"], check=True, capture_output=True, text=True)
    return path, json.loads(done.stdout)


def test_reader_reads_what_the_run_summarised(run):
    path, summary = run
    ens = read_ensemble(path)
    assert ens.version == (1, 0)
    assert (ens.seed, ens.grains, ens.hops_per_grain, ens.burn_in) == (5, 300, 10, summary["burn_in"])
    assert "# --set ensemble.grains=300" in ens.scene
    assert set(ens.quantities) == set(QUANTITIES)
    for name, q in ens.quantities.items():
        s = summary["quantities"][name]
        assert q.n == s["n"] > 0
        assert q.mean == s["mean"]  # the JSON numbers round-trip exactly
        assert q.stderr == s["stderr"]
        assert q.units == s["units"]
        assert q.counts.dtype == np.uint64
        assert len(q.edges) == len(q.counts) + 1
        assert int(q.counts.sum()) + q.underflow + q.overflow == q.n
        # The binned mean agrees with the exact mean to within a bin width.
        if q.underflow == q.overflow == 0:
            binned = float((q.counts * q.centres).sum() / q.counts.sum())
            assert abs(binned - q.mean) <= np.diff(q.edges).max()
        assert abs(q.density().sum() * np.diff(q.edges)[0] - (1 - (q.underflow + q.overflow) / q.n)) < 1e-9
    assert ens.outcomes == summary["outcomes"]
    assert sum(v for k, v in ens.outcomes.items() if k != "reentrainment") == ens.attrs["hops_flown"]


def test_reader_rejects_other_files(run, tmp_path):
    path, _ = run
    wrong_type = tmp_path / "trajectory.h5"
    with h5py.File(wrong_type, "w") as f:
        f.attrs["filetype"] = "saltation-trajectory"
        f.attrs["version"] = [1, 0]
    with pytest.raises(SaltationFileError, match="filetype is 'saltation-trajectory'"):
        read_ensemble(str(wrong_type))

    newer = tmp_path / "newer.h5"
    with h5py.File(path, "r") as src, h5py.File(newer, "w") as dst:
        for k, v in src.attrs.items():
            dst.attrs[k] = v
        dst.attrs["version"] = np.array([2, 0], dtype=np.int64)
    with pytest.raises(SaltationFileError, match=r"version \[2, 0\] is not supported"):
        read_ensemble(str(newer))

    text = tmp_path / "notes.h5"
    text.write_text("not hdf5")
    with pytest.raises(SaltationFileError, match="cannot open as HDF5"):
        read_ensemble(str(text))


def test_binned_quantile_and_fraction():
    q = Quantity(name="length", units="D", counts=np.array([10, 10, 10, 10], dtype=np.uint64),
                 edges=np.array([0.0, 1.0, 2.0, 3.0, 4.0]), mean=2.0, std=1.0, stderr=0.1, n=40, underflow=0,
                 overflow=0)
    assert compare_nino_garcia.quantile(q, 0.5) == pytest.approx(2.0)
    assert compare_nino_garcia.quantile(q, 0.05) == pytest.approx(0.2)
    assert compare_nino_garcia.fraction_inside(q, 1.5, 3.0) == pytest.approx(0.375)
    q.overflow = 40  # half the hops beyond the range
    assert compare_nino_garcia.fraction_inside(q, 0.0, 4.0) == pytest.approx(0.5)
    assert compare_nino_garcia.quantile(q, 0.9) == 4.0


def test_comparison_table_json_and_figure(run, tmp_path):
    path, _ = run
    png = tmp_path / "ng.png"
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert compare_nino_garcia.main([path, "-o", str(png), "--json"]) == 0
    report = json.loads(out.getvalue())
    rows = {r["quantity"]: r for r in report["rows"]}
    assert set(rows) == {"length", "height", "height_centre", "incidence_angle", "takeoff_angle"}
    assert rows["height_centre"]["mean"] == pytest.approx(rows["height"]["mean"] + 0.5)
    assert rows["height_centre"]["p95"] == pytest.approx(rows["height"]["p95"] + 0.5)
    assert rows["length"]["observed"] == [8.0, 12.0]
    assert rows["height"]["observed"] == [1.3, 1.8]
    for r in rows.values():
        assert r["p05"] <= r["mean"] <= r["p95"]
        assert 0.0 <= r["fraction_in_observed_range"] <= 1.0
    # Every hop rebounds downstream and up, so takeoff angles lie in (0, 90) deg.
    assert rows["takeoff_angle"]["p95"] < 90.0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    table = io.StringIO()
    with contextlib.redirect_stdout(table):
        compare_nino_garcia.main([path, "-o", str(tmp_path / "t.png")])
    assert "length" in table.getvalue() and "observed" in table.getvalue()
