"""The readers (saltation.analysis.reader) on files the engine writes, and every way a file can be wrong."""
import json
import os
import re
import struct
import subprocess
import sys

import h5py
import numpy as np
import pytest

from saltation.analysis.__main__ import main
from saltation.analysis.reader import SaltationFileError, read_ensemble, read_file, read_trajectory
from conftest import OLD_ENSEMBLE, SITE

# The quantities `saltation run` records (README `output`); the reader itself takes them from the file.
ENGINE_QUANTITIES = {"length", "height", "duration", "takeoff_angle", "incidence_angle", "collision_angle",
                     "velocity", "height_centre", "height_mean_bed"}


def test_reader_reads_what_the_run_summarised(run):
    path, summary = run
    ens = read_ensemble(path)
    assert ens.version == (3, 1)
    assert (ens.seed, ens.grains, ens.hops_per_grain, ens.burn_in) == (5, 300, 10, summary["burn_in"])
    assert "# --set ensemble.grains=300" in ens.scene
    assert set(ens.quantities) == ENGINE_QUANTITIES == set(summary["quantities"])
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
    assert read_file(path).quantities.keys() == ens.quantities.keys()
    assert all(q.nonfinite == s["nonfinite"] == 0 for q, s in
               ((ens.quantities[k], summary["quantities"][k]) for k in ens.quantities))
    assert ens.velocity_flux == dict(value=summary["velocity_flux"]["value"],
                                     stderr=summary["velocity_flux"]["stderr"], units="u*")
    assert ens.samples == {}  # only with run --samples


def test_reader_hops_rebound_and_rest(run, edited):
    """2.2: /hops_rebound is /hops over the hops that started with a rebound; /rest the rests before entrainment."""
    path, summary = run
    ens = read_ensemble(path)
    assert ens.quantities_rebound.keys() == ens.quantities.keys()
    for name, q in ens.quantities_rebound.items():
        whole = ens.quantities[name]
        assert np.array_equal(q.edges, whole.edges) and np.all(q.counts <= whole.counts)
        assert 0 < q.n < whole.n  # the entrained hops (first hops and re-entrainments) are left out
        assert int(q.counts.sum()) + q.underflow + q.overflow == q.n
    assert ens.rest["n"] == summary["rest_time"]["n"] == ens.outcomes["reentrainment"]
    assert ens.rest["mean_s"] == pytest.approx(ens.rest["mean_D_ustar"] * ens.rest["D_ustar_s"])
    assert ens.rest["stayed_at_rest"] == summary["rest_time"]["stayed_at_rest"]
    # A 2.1 file (no /hops_rebound, no /rest) still reads, with both empty.
    def as_2_1(f):
        f.attrs["version"] = np.array([2, 1], dtype=np.int64)
        del f["hops_rebound"], f["rest"]
    old = read_ensemble(edited(OLD_ENSEMBLE, as_2_1))
    assert old.version == (2, 1) and old.quantities_rebound == {} and old.rest is None
    # A /hops_rebound that is not a subset of /hops is malformed.
    def more_rebounds(f):
        _stat("hops_rebound/length", "n", np.uint64(10 ** 9))(f)
    with pytest.raises(SaltationFileError):
        read_ensemble(edited(path, more_rebounds, "bad.h5"))


def test_trajectory_reader(trajectory):
    path, summary = trajectory
    tr = read_trajectory(path)
    assert tr.version[0] == 3 and tr.seed == 1
    assert tr.outcomes == [h["outcome"] for h in summary["hops"]] and len(tr.outcomes) == 3
    assert tr.starts == [h["start"] for h in summary["hops"]] and tr.starts[0] == "entrainment"
    assert "outcome" not in tr.hops and "start" not in tr.hops
    assert set(tr.points) >= {"t", "x", "y", "u", "v", "hop", "step_end"}
    for name, column in tr.hops.items():
        assert column.tolist() == [h[name] for h in summary["hops"]]
    assert np.all(np.diff(tr.points["t"]) >= 0)
    assert set(np.unique(tr.points["hop"]).tolist()) == {0, 1, 2}
    assert isinstance(read_file(path), type(tr))
    with pytest.raises(SaltationFileError, match="filetype is 'saltation-trajectory'"):
        read_ensemble(path)
    with pytest.raises(SaltationFileError, match="filetype is 'saltation-ensemble'"):
        read_trajectory(run_path_of(path))


def run_path_of(trajectory_path):
    """An ensemble file for the filetype check of the trajectory reader."""
    path = os.path.join(os.path.dirname(trajectory_path), "tiny_ensemble.h5")
    with h5py.File(path, "w") as f:
        f.attrs["filetype"] = "saltation-ensemble"
        f.attrs["version"] = np.array([1, 0], dtype=np.int64)
    return path


def test_extra_quantity_and_attributes_are_read_from_the_file(run, edited):
    path, _ = run

    def add(f):
        g = f.create_group("hops/bounce_count")
        g["counts"] = np.array([1, 2, 3], dtype=np.uint64)
        g["edges"] = np.array([0.0, 1.0, 2.0, 3.0])
        g["centres"] = np.array([0.5, 1.5, 2.5])  # the version 2 layout
        g["bounds"] = np.array([[0.0, 1.0], [1.0, 2.0], [2.0, 3.0]])
        for name in ("counts", "edges", "centres", "bounds"):
            g[name].attrs.update({"long_name": "bounces", "units": "1"})
        for k, v in {"mean": 1.5, "std": 0.5, "stderr": 0.1}.items():  # the version 3 statistics
            g[k] = v
        for k, v in {"n": 7, "underflow": 1, "overflow": 0}.items():
            g[k] = np.uint64(v)
        f.attrs["scene_resolved"] = "[flow]\ndepth = 0.1\n"
        f.create_group("a_later_group").attrs["u_star"] = 0.05
    ens = read_ensemble(edited(path, add))
    assert set(ens.quantities) == ENGINE_QUANTITIES | {"bounce_count"}
    q = ens.quantities["bounce_count"]
    assert (q.units, q.n, q.underflow, q.mean) == ("1", 7, 1, 1.5)
    assert q.counts.tolist() == [1, 2, 3]
    assert ens.attrs["scene_resolved"].startswith("[flow]")

    def drop(f):
        del f["hops/velocity"]
    assert set(read_ensemble(edited(path, drop, "dropped.h5")).quantities) == ENGINE_QUANTITIES - {"velocity"}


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
        dst.attrs["version"] = np.array([4, 0], dtype=np.int64)
    with pytest.raises(SaltationFileError, match=r"version \[4, 0\] is not supported \(this reader reads 1.x, 2.x, 3.x\)"):
        read_ensemble(str(newer))

    text = tmp_path / "notes.h5"
    text.write_text("not hdf5")
    with pytest.raises(SaltationFileError, match="cannot open as HDF5"):
        read_ensemble(str(text))
    (tmp_path / "empty.h5").write_bytes(b"")
    for missing in (tmp_path / "empty.h5", tmp_path / "absent.h5", tmp_path):
        with pytest.raises(SaltationFileError, match="cannot open as HDF5"):
            read_file(str(missing))


def _set(obj, name, value):
    def edit(f):
        f[obj].attrs[name] = value
    return edit


def _stat(group, name, value):
    """Replaces the statistic `name` of `group` (a scalar dataset) with `value`."""
    def edit(f):
        del f[group][name]
        f[group][name] = value
    return edit


def _delete_attr(obj, name):
    def edit(f):
        del f[obj].attrs[name]
    return edit


def _delete(name):
    def edit(f):
        del f[name]
    return edit


def _replace(name, value):
    def edit(f):
        del f[name]
        f[name] = value
    return edit


# edit of a good ensemble file -> what the error names
BROKEN_ENSEMBLES = {
    "no filetype": (_delete_attr("/", "filetype"), "filetype is '<missing>'"),
    "no version": (_delete_attr("/", "version"), "has no attribute 'version'"),
    "version not a pair": (_set("/", "version", np.array([1], dtype=np.int64)), r"version \[1\] is not two integers"),
    "version as text": (_set("/", "version", "1.0"), "version '1.0' is not two integers"),
    "no seed": (_delete_attr("/", "seed"), "/ has no attribute 'seed'"),
    "grains as float": (_set("/", "grains", 300.5), "attribute 'grains' of / is float64"),
    "burn_in negative": (_set("/", "burn_in", np.int64(-1)), "'burn_in' of / is negative"),
    "scene not text": (_set("/", "scene", 3.0), "attribute 'scene' of / is not a string"),
    "filetype an array": (_set("/", "filetype", np.array([1, 2])), r"filetype is '\[1 2\]'"),
    "no /hops": (_delete("hops"), "missing group /hops"),
    "empty histogram": (lambda f: (_replace("hops/height/counts", np.zeros(0, np.uint64))(f),
                                   _replace("hops/height/edges", np.zeros(1))(f)), "/hops/height/counts is empty"),
    "no /outcomes": (_delete("outcomes"), "missing group /outcomes"),
    "/hops a dataset": (_replace("hops", np.zeros(3)), "/hops is not a group"),
    "empty /hops": (lambda f: [f["hops"].__delitem__(k) for k in list(f["hops"])], "/hops holds no quantity"),
    "quantity a dataset": (_replace("hops/length", np.zeros(3)), "/hops/length is not a group"),
    "no counts": (_delete("hops/height/counts"), "missing dataset /hops/height/counts"),
    "no edges": (_delete("hops/height/edges"), "missing dataset /hops/height/edges"),
    "counts as float": (_replace("hops/height/counts", np.zeros(110)), r"/hops/height/counts is float64\[110\]"),
    "counts 2-D": (_replace("hops/height/counts", np.zeros((10, 10), np.uint64)), r"counts is uint64\[10, 10\]"),
    "edges as integers": (_replace("hops/height/edges", np.arange(111, dtype=np.int64)), r"edges is int64\[111\]"),
    "edges as long as counts": (_replace("hops/height/edges", np.arange(110.0)), "edges has 110 values, expected 111"),
    "edges decreasing": (_replace("hops/height/edges", -np.arange(111.0)), "not 111 finite increasing values"),
    "no centres": (_delete("hops/height/centres"), "missing dataset /hops/height/centres"),
    "centres as integers": (_replace("hops/height/centres", np.arange(110)), r"centres is int64\[110\]"),
    "centres not midpoints": (_replace("hops/height/centres", np.arange(110.0)), "centres are not the midpoints"),
    "no bounds": (_delete("hops/height/bounds"), "missing dataset /hops/height/bounds"),
    "bounds 1-D": (_replace("hops/height/bounds", np.zeros(220)), r"bounds is float64\[220\], expected float \[110, 2\]"),
    "bounds not edges": (_replace("hops/height/bounds", np.ones((110, 2))), "bounds are not the pairs of edges"),
    "no units on centres": (_delete_attr("hops/height/centres", "units"),
                            "/hops/height/centres has no attribute 'units'"),
    "no long_name on counts": (_delete_attr("hops/height/counts", "long_name"),
                               "/hops/height/counts has no attribute 'long_name'"),
    "units_si_factor text": (_set("hops/length/centres", "units_si_factor", "5e-4"),
                             "attribute 'units_si_factor' of /hops/length/centres is <U4"),
    "no mean": (_delete("hops/length/mean"), "/hops/length has no dataset or attribute 'mean'"),
    "mean as text": (_stat("hops/length", "mean", "8.5"), "'mean' of /hops/length is |S3"),
    "no n": (_delete("hops/length/n"), "/hops/length has no dataset or attribute 'n'"),
    "n off by one": (lambda f: _stat("hops/length", "n", np.uint64(f["hops/length/n"][()] + 1))(f),
                     "counts \\+ underflow \\+ overflow = 3000, but n = 3001"),
    "outcomes two values": (_replace("outcomes/hops", np.zeros(2, np.uint64)), "/outcomes/hops has 2 values, expected 6"),
    "outcome labels missing": (_delete("outcomes/outcome"), "/outcomes/hops has 6 values, expected 1"),
    # moments that the counts contradict
    "mean far above the bins": (_stat("hops/height", "mean", 1e6), "/hops/height: mean 1e\\+06 is outside"),
    "mean below the bins": (_stat("hops/height", "mean", -1.0), "/hops/height: mean -1 is outside"),
    "mean NaN": (_stat("hops/velocity", "mean", np.nan), "/hops/velocity: mean is nan with n = 3000"),
    "std negative": (_stat("hops/velocity", "std", -0.5), "/hops/velocity: std is -0.5"),
    "std NaN with hops": (_stat("hops/velocity", "std", np.nan), "/hops/velocity: std is nan"),
    "stderr infinite": (_stat("hops/length", "stderr", np.inf), "/hops/length: stderr is inf"),
    "outcomes do not sum to hops_flown": (_replace("outcomes/hops", np.array([1, 0, 0, 0, 0, 0], np.uint64)),
                                          "/outcomes sum to .* but hops_flown = "),
    "more non-finite than hops": (_stat("hops/length", "nonfinite", np.uint64(10 ** 6)),
                                  "n \\+ nonfinite = 1003000, more than the 3000 recorded hops"),
    "joint edges decreasing": (_replace("joint/length_height/x_edges", -np.arange(125.0)),
                               "/joint/length_height/x_edges are not finite increasing"),
    "joint r above 1": (_stat("joint/incidence_takeoff", "r", 1.5), "r = 1.5 is not a correlation coefficient"),
    "joint counts as float": (_replace("joint/length_height/counts", np.zeros((124, 110))),
                              "/joint/length_height/counts is float64"),
    "scene_resolved not TOML": (_set("/", "scene_resolved", "[flow\ndepth = "), "scene_resolved is not TOML"),
    "counts renamed": (lambda f: f.move("hops/length/counts", "hops/length/count"),
                       "missing dataset /hops/length/counts"),
    "/outcomes renamed": (lambda f: f.move("outcomes", "outcome"), "missing group /outcomes"),
    "joint counts renamed": (lambda f: f.move("joint/incidence_takeoff/counts", "joint/incidence_takeoff/c"),
                             "missing dataset /joint/incidence_takeoff/counts"),
    "mean renamed": (lambda f: f.move("hops/duration/mean", "hops/duration/average"),
                     "/hops/duration has no dataset or attribute 'mean'"),
    "derived number as text": (_stat("derived", "transport_stage", "2.5"),
                               "'transport_stage' of /derived is |S3"),
    "warnings numbers": (_set("/", "warnings", np.array([1.0, 2.0])), "attribute 'warnings' of / is float64"),
}


@pytest.mark.parametrize("case", sorted(BROKEN_ENSEMBLES))
def test_broken_ensemble_raises_one_error_type(run, edited, capsys, case):
    edit, message = BROKEN_ENSEMBLES[case]
    path = edited(run[0], edit)
    with pytest.raises(SaltationFileError, match=message):
        read_ensemble(path)
    # Every subcommand that reads the file exits with code 2 and one line naming the problem.
    for command in (["summary", path], ["plot", path, "-o", os.path.dirname(path)], ["compare", path]):
        assert main(command) == 2, command
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and re.search(message, err), (command, err)


BROKEN_TRAJECTORIES = {
    "no /trajectory": (_delete("trajectory"), "missing group /trajectory"),
    "columns differ in length": (_replace("trajectory/x", np.zeros(3)), "datasets under /trajectory differ"),
    "column of text": (_replace("hops/length_D", np.array([b"a", b"b", b"c"])), "length_D is |S1"),
    "no outcomes": (_delete("hops/outcome"), "missing dataset /hops/outcome"),
    "outcomes too short": (_replace("hops/outcome", np.array([b"rebound"])), "/hops has 1 outcomes but columns of"),
    "outcomes numbers": (_replace("hops/outcome", np.zeros(3)), "/hops/outcome is float64"),
    "starts too short": (_replace("hops/start", np.array([b"rebound"])), "/hops has 1 starts but 3 outcomes"),
    "no seed": (_delete_attr("/", "seed"), "/ has no attribute 'seed'"),
    "time out of order": (lambda f: f["trajectory/t"].__setitem__(1, 1e3), "/trajectory/t is not in time order"),
    "y not finite": (lambda f: f["trajectory/y"].__setitem__(2, np.nan), "/trajectory/y holds non-finite values"),
    "sample of a hop not in the file": (lambda f: f["trajectory/hop"].__setitem__(-1, 7),
                                        "/trajectory/hop holds 7, but the file has 3 hops"),
    "scene_resolved not TOML": (_set("/", "scene_resolved", "= 1"), "scene_resolved is not TOML"),
    "x renamed": (lambda f: f.move("trajectory/x", "trajectory/x_m"), "missing dataset /trajectory/x$"),
    "no t, no hop": (lambda f: (f.__delitem__("trajectory/hop"), f.__delitem__("trajectory/t")),
                     "missing datasets /trajectory/t, /trajectory/hop"),
}


def _set_item(name, index, value):
    def edit(f):
        f[name][index] = value
    return edit


# edit of a good ensemble file with /samples -> what the error names
BROKEN_SAMPLES = {
    "grain out of order": (_set_item("samples/grain", 0, 59), "/samples/grain is not in grain order"),
    "grain beyond the grains": (_set_item("samples/grain", -1, 60), "/samples/grain is not in grain order"),
    "hop in the burn-in": (_set_item("samples/hop", 3, 0), r"/samples/hop holds a hop outside the recorded hops 5..14"),
    "centre not lowest point + D/2": (_set_item("samples/height_centre", 7, 0.25),
                                      r"/samples/height_centre is not /samples/height \+ 0.5 D"),
    "joint edges not the quantity's": (lambda f: f["joint/incidence_takeoff/y_edges"].__setitem__(0, -1.0),
                                       "/joint/incidence_takeoff/y_edges are not the edges of /hops/takeoff_angle"),
}


@pytest.mark.parametrize("case", sorted(BROKEN_SAMPLES))
def test_broken_samples_and_joint_bins(sampled, edited, capsys, case):
    edit, message = BROKEN_SAMPLES[case]
    assert read_ensemble(sampled).samples  # the unedited file reads
    path = edited(sampled, edit)
    with pytest.raises(SaltationFileError, match=message):
        read_ensemble(path)
    assert main(["summary", path]) == 2
    assert re.search(message, capsys.readouterr().err)


@pytest.mark.parametrize("case", sorted(BROKEN_TRAJECTORIES))
def test_broken_trajectory_raises_one_error_type(trajectory, edited, capsys, case):
    edit, message = BROKEN_TRAJECTORIES[case]
    path = edited(trajectory[0], edit)
    with pytest.raises(SaltationFileError, match=message):
        read_trajectory(path)
    for command in (["summary", path], ["plot", path, "-o", os.path.dirname(path)]):
        assert main(command) == 2, command
        assert re.search(message, capsys.readouterr().err)


@pytest.mark.parametrize("keep", [0.1, 0.5, 0.9, 0.999])
def test_truncated_file(run, trajectory, tmp_path, keep):
    for source, reader in ((run[0], read_ensemble), (trajectory[0], read_trajectory)):
        data = open(source, "rb").read()
        cut = tmp_path / "cut.h5"
        cut.write_bytes(data[:int(len(data) * keep)])
        with pytest.raises(SaltationFileError, match="cannot open as HDF5"):
            reader(str(cut))
        assert main(["summary", str(cut)]) == 2


def _overwrite(src, dst, offset, data):
    raw = bytearray(open(src, "rb").read())
    raw[offset:offset + len(data)] = data
    open(dst, "wb").write(bytes(raw))
    return str(dst)


def test_corrupted_data_is_detected(run, tmp_path):
    """Damaged bytes in the datasets fail their Fletcher32 checksum (or the counts and edges checks)."""
    path, _ = run
    with h5py.File(path, "r") as f:
        names = sorted(f["hops"])
        where = {(q, part): f[f"hops/{q}/{part}"].id.get_chunk_info(0).byte_offset
                 for q in names for part in ("counts", "edges")}
    assert set(names) == ENGINE_QUANTITIES
    for (q, part), offset in where.items():
        # a count of 2**63 (or a NaN edge) in the middle of the histogram
        bad = _overwrite(path, tmp_path / "bad.h5", offset + 8 * 5, b"\x00" * 7 + b"\xff")
        with pytest.raises(SaltationFileError, match="corrupted or unreadable .*Can't read data"):
            read_ensemble(bad)


def _attribute_message(raw, name):
    """Offset of the (version 1) attribute message named exactly `name`: version, reserved, name size incl.
    NUL (2 bytes), datatype and dataspace sizes (2 + 2), then the name."""
    found = re.search(rb"\x01\x00" + bytes([len(name) + 1]) + rb"\x00.{4}" + re.escape(name) + rb"\x00", raw, re.S)
    assert found, f"no attribute message '{name.decode()}'"
    return found.start()


def _rename(name):
    """Damage the name of an attribute in its object header (which h5py reports as a raw KeyError)."""
    return lambda raw: (_attribute_message(raw, name) + 8, name[:-2] + b"#!")


def _bad_message_version(name):
    """Damage the version byte of an attribute message."""
    return lambda raw: (_attribute_message(raw, name), b"\xff")


# damage -> the one-line message, each case through the command line in its own process. A bad version
# byte in the root's hops_per_grain attribute message makes libhdf5 1.10 itself segfault: test_damaged.py.
DAMAGED_METADATA = {
    "attribute name hops_per_grain": (_rename(b"hops_per_grain"), "has no attribute 'hops_per_grain'"),
    "attribute name program_version": (_rename(b"program_version"), "has no attribute 'program_version'"),
    "attribute name burn_in": (_rename(b"burn_in"), "has no attribute 'burn_in'"),
    "attribute message of units": (_bad_message_version(b"units"),
                                   r"corrupted or unreadable \(RuntimeError: .*bad version number"),
    "scene text not UTF-8": (lambda raw: (raw.index(b"# --set ensemble.grains=300"), b"\xff" * 4),
                             r"corrupted or unreadable \(UnicodeDecodeError"),
}


@pytest.mark.parametrize("case", sorted(DAMAGED_METADATA))
def test_damaged_metadata_is_one_error(run, tmp_path, case):
    damage, message = DAMAGED_METADATA[case]
    path, _ = run
    offset, data = damage(open(path, "rb").read())
    bad = _overwrite(path, tmp_path / "bad.h5", offset, data)
    env = dict(os.environ, PYTHONPATH=SITE)
    done = subprocess.run([sys.executable, "-m", "saltation.analysis", "summary", bad], env=env,
                          capture_output=True, text=True)
    assert (done.returncode, done.stdout) == (2, "")
    assert re.match(f"saltation.analysis: {re.escape(bad)}: .*{message}", done.stderr)
    assert done.stderr.count("\n") == 1


# ---- version 2: strings as str, histograms as netCDF (xarray) datasets; version 1 still read ----

def _string_attributes(path):
    """(object name, attribute, h5py string info, value) of every string attribute outside the
    dimension-scale bookkeeping (CLASS and NAME, fixed-length ASCII by the HDF5 specification)."""
    found = []

    def visit(obj):
        for name in obj.attrs:
            info = h5py.check_string_dtype(obj.attrs.get_id(name).dtype)
            if info is not None and name not in ("CLASS", "NAME"):
                found.append((obj.name, name, info, obj.attrs[name]))
    with h5py.File(path, "r") as f:
        visit(f)
        f.visititems(lambda _, obj: visit(obj))
    return found


def test_every_string_is_variable_length_utf8_and_reads_as_str(run, trajectory):
    for path in (run[0], trajectory[0]):
        found = _string_attributes(path)
        assert {(o, n) for o, n, _, _ in found} >= {("/", "filetype"), ("/", "scene"), ("/", "scene_resolved"),
                                                    ("/", "git_commit"), ("/derived", "regime")}
        for obj, name, info, value in found:
            assert (info.encoding, info.length) == ("utf-8", None), (obj, name)
            values = value.tolist() if isinstance(value, np.ndarray) else [value]
            # A list attribute may be empty (the root's `warnings` of a run without warnings).
            assert (values or (obj, name) == ("/", "warnings")) and all(type(v) is str for v in values), (
                obj, name, value)


def _units_in_si(units, factor):
    """The SI unit and scale of a coordinate's UDUNITS-2 units: "0.0005 m" -> ("m", 0.0005)."""
    number, _, unit = units.rpartition(" ")
    assert unit in ("m", "m/s", "s", "degree", "1"), units
    assert (float(number) if number else None) == factor, (units, factor)
    return unit


@pytest.mark.filterwarnings("ignore:numpy.ndarray size changed")  # netCDF4 built against another numpy
@pytest.mark.parametrize("engine", ["h5netcdf", "netcdf4"])
def test_xarray_opens_a_histogram_with_its_coordinate(run, engine):
    xr = pytest.importorskip("xarray")
    ens = read_ensemble(run[0])
    for name, q in ens.quantities.items():
        with xr.open_dataset(run[0], group=f"hops/{name}", engine=engine) as ds:
            assert ds.counts.dims == ("centres",)
            assert "centres" in ds.counts.coords
            assert np.array_equal(ds.centres.values, q.centres)
            assert np.array_equal(ds.counts.values, q.counts)
            assert ds.bounds.dims == ("centres", "nv") and "nv" not in ds.variables  # a dimension only
            assert np.array_equal(ds.bounds.values[:, 1], q.edges[1:])
            assert ds.centres.attrs["bounds"] == "bounds"
            assert ds.centres.attrs["long_name"] == q.long_name and q.long_name
            assert ds.counts.attrs["long_name"] == f"number of hops per bin of {q.long_name}"
            assert ds.counts.attrs["units"] == "1"
            assert ds["n"] == q.n and ds["mean"].attrs["units"] == ds.centres.attrs["units"]
            assert "units" not in ds.attrs  # once per variable
            unit = _units_in_si(ds.centres.attrs["units"], q.units_si_factor)
            assert unit == {"D": "m", "u*": "m/s", "s": "s", "deg": "degree"}[q.units]
    length = ens.quantities["length"]
    assert length.units_si_factor == 0.0005 and length.coordinate_units == "0.0005 m"  # default.toml: D = 0.5 mm
    with xr.open_dataset(run[0], group="hops/velocity", engine=engine) as ds:
        assert float(ds.counts.sum()) + ds["underflow"] + ds["overflow"] == ds["n"]


def test_xarray_opens_a_trajectory_along_t(trajectory):
    xr = pytest.importorskip("xarray")
    tr = read_trajectory(trajectory[0])
    with xr.open_dataset(trajectory[0], group="trajectory", engine="h5netcdf") as ds:
        assert ds.x.dims == ("t",) and np.array_equal(ds.t.values, tr.points["t"])
        assert (ds.t.attrs["units"], ds.u.attrs["units"], ds.y.attrs["units"]) == ("s", "m/s", "m")


def _as_version_1(src, dst):
    """A copy of a 2.x file in the version 1.0 layout: fixed-length byte strings, no centres, bounds or
    dimension scales, no long names."""
    dropped_datasets = ("centres", "bounds", "nv")
    dropped_attrs = ("CLASS", "NAME", "REFERENCE_LIST", "DIMENSION_LIST", "long_name", "units_si_factor", "bounds")

    def copy_attrs(a, b):
        for name, value in a.attrs.items():
            if name in dropped_attrs or (name == "units" and isinstance(a, h5py.Dataset)):
                continue
            if isinstance(value, str):
                value = np.bytes_(value.encode())
            elif isinstance(value, np.ndarray) and value.dtype.kind == "O":
                value = np.array([v.encode() for v in value])
            b.attrs[name] = value
    with h5py.File(src, "r") as f, h5py.File(dst, "w") as out:
        copy_attrs(f, out)
        out.attrs["version"] = np.array([1, 0], dtype=np.int64)

        def copy(name, obj):
            if name.split("/")[-1] in dropped_datasets and name.startswith("hops/") and isinstance(obj, h5py.Dataset):
                return
            if name in ("hops/hop", "samples/sample"):  # the dimension scales of version 3
                return
            if name.startswith("derived/"):  # before 3.0: attributes of /derived, each with its `_units`
                leaf = name.split("/")[-1]
                out["derived"].attrs[leaf] = obj[()]
                out["derived"].attrs[leaf + "_units"] = np.bytes_(obj.attrs["units"].encode())
                return
            if name in ("hops/outcome", "hops/start"):  # before 2.3: attributes `outcomes`, `starts` of /hops
                out.require_group("hops").attrs[name[5:] + "s"] = np.array([v.encode() for v in obj.asstr()[()]])
                return
            item = out.create_group(name) if isinstance(obj, h5py.Group) else out.create_dataset(name, data=obj[()])
            copy_attrs(obj, item)
        f.visititems(copy)
    return str(dst)


def test_version_1_files_are_read(run, trajectory, tmp_path):
    old = _as_version_1(OLD_ENSEMBLE, tmp_path / "v1.h5")
    with h5py.File(old, "r") as f:
        assert isinstance(f.attrs["scene"], bytes) and "centres" not in f["hops/length"]
    new, ens = read_ensemble(OLD_ENSEMBLE), read_ensemble(old)
    assert ens.version == (1, 0)
    assert ens.scene == new.scene and ens.program_version == new.program_version
    assert ens.attrs["git_commit"] == new.attrs["git_commit"]
    assert ens.outcomes == new.outcomes
    for name, q in ens.quantities.items():
        assert (q.units, q.n, q.mean, q.counts.tolist()) == (new.quantities[name].units, new.quantities[name].n,
                                                              new.quantities[name].mean,
                                                              new.quantities[name].counts.tolist())
        assert np.array_equal(q.centres, new.quantities[name].centres)
        assert (q.long_name, q.coordinate_units, q.units_si_factor) == ("", "", None)
    tr_old = read_trajectory(_as_version_1(trajectory[0], tmp_path / "t1.h5"))
    tr_new = read_trajectory(trajectory[0])
    assert tr_old.version == (1, 0)
    assert tr_old.outcomes == tr_new.outcomes and all(type(o) is str for o in tr_old.outcomes)
    assert tr_old.starts == tr_new.starts and len(tr_old.starts) == 3
    assert tr_old.hops.keys() == tr_new.hops.keys()
    # A version 1 file with a damaged histogram is still rejected.
    with h5py.File(old, "r+") as f:
        f["hops/length"].attrs.modify("n", f["hops/length"].attrs["n"] + 1)
    with pytest.raises(SaltationFileError, match="but n ="):
        read_ensemble(old)


def test_joint_histograms_and_samples(cli, tmp_path):
    """/joint: 2-D counts over both edge arrays, r as in --json; /samples: the first N recorded hops."""
    path = str(tmp_path / "joint.h5")
    done = subprocess.run([cli, "run", os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))), "experiments", "default.toml"), "--grains", "60", "--hops", "10", "--seed", "3",
        "--samples", "100", "-o", path, "--json", "-q"], check=True, capture_output=True, text=True)
    import json
    summary = json.loads(done.stdout)
    ens = read_ensemble(path)
    assert set(ens.joint) == {"incidence_takeoff", "length_height"} == set(summary["correlations"])
    it = ens.joint["incidence_takeoff"]
    assert (it.x, it.y, it.x_units, it.y_units) == ("incidence_angle", "takeoff_angle", "deg", "deg")
    assert it.counts.dtype == np.uint64 and it.counts.shape == (len(it.x_edges) - 1, len(it.y_edges) - 1)
    for name, j in ens.joint.items():
        assert j.r == summary["correlations"][name]
        assert int(j.counts.sum()) + j.outside == j.n > 0
    lh = ens.joint["length_height"]
    assert lh.n == ens.quantities["length"].n
    # The marginal of length x height over height is the length histogram (same binning, in range).
    length = ens.quantities["length"]
    assert np.array_equal(lh.x_edges, length.edges)
    if lh.outside == 0 and length.overflow == 0:
        assert np.array_equal(lh.counts.sum(axis=1), length.counts)
    s = ens.samples
    assert set(s) == set(ens.quantities) | {"grain", "hop", "start"}
    assert all(len(v) == 100 for v in s.values())
    assert np.all(np.diff(s["grain"].astype(np.int64)) >= 0)  # grain order
    assert s["hop"][0] == ens.burn_in and s["start"][0] in ("rebound", "entrainment")
    assert set(s["start"]) == {"rebound", "entrainment"}
    assert np.allclose(s["height_centre"], s["height"] + 0.5, rtol=0, atol=1e-12)
    # The CLI writes byte-identical files with --samples for 1 and 2 threads.
    files = []
    for threads in ("1", "2"):
        files.append(str(tmp_path / f"t{threads}.h5"))
        subprocess.run([cli, "run", done.args[2], "--grains", "60",
                        "--hops", "10", "--seed", "3", "--samples", "100", "--threads", threads, "-o", files[-1], "-q"],
                       check=True, capture_output=True)
    assert open(files[0], "rb").read() == open(files[1], "rb").read()
    with h5py.File(path, "r+") as f:
        del f["samples/start"]
        f["samples/start"] = np.array([b"rebound", b"landed"] * 50)
    with pytest.raises(SaltationFileError, match="start"):
        read_ensemble(path)


def _flip_each(path, offsets):
    """{offset: result} of flip_bytes.py over `offsets`, restarting it after a libhdf5 crash ("crash")."""
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "flip_bytes.py")
    env = dict(os.environ, PYTHONPATH=SITE)
    results, todo = {}, list(offsets)
    while todo:
        done = subprocess.run([sys.executable, script, path] + [str(o) for o in todo], env=env,
                              capture_output=True, text=True)
        for line in done.stdout.splitlines():
            r = json.loads(line)
            results[r["offset"]] = r["result"]
        todo = [o for o in todo if o not in results]
        if todo:  # the child died on todo[0]
            assert done.returncode < 0, done.stderr
            results[todo.pop(0)] = "crash"
    return results


@pytest.mark.parametrize("which, flips", [("ensemble", 30), ("trajectory", 60)])
def test_flipped_bytes_never_raise_a_raw_error(run, trajectory, which, flips):
    """One byte inverted at evenly spaced offsets over the whole file: the reader raises SaltationFileError or
    reads the file, never another exception. Damage inside float data (the trajectory's samples, a mean's
    low bits) cannot be seen without checksums (README "Analysis"), so "different" is allowed; libhdf5 1.10
    itself crashes on a few damaged object headers ("crash", the limit the README states)."""
    path = (run if which == "ensemble" else trajectory)[0]
    size = os.path.getsize(path)
    results = _flip_each(path, range(0, size, size // flips))
    raw = {o: r for o, r in results.items() if r.startswith("raw")}
    assert not raw
    counts = {kind: sum(r == kind for r in results.values()) for kind in ("error", "same", "different", "crash")}
    assert counts["error"] > 0 and counts["crash"] <= len(results) // 20, counts


@pytest.mark.parametrize("moment", ["mean", "std", "stderr"])
def test_flipped_sign_and_exponent_of_a_moment_is_detected(run, tmp_path, capsys, moment):
    """The top byte (sign and exponent) of each quantity's mean, std or stderr inverted in the file: the moments
    check catches it (a negative spread, or a mean outside the bounds its counts give), exit code 2."""
    path, _ = run
    raw = open(path, "rb").read()
    ens = read_ensemble(path)
    checked = 0
    for name, q in ens.quantities.items():
        value = struct.pack("<d", getattr(q, moment))
        assert raw.count(value) >= 1
        offset = raw.index(value) + 7
        if raw.count(value) > 1:  # the same number elsewhere (the three heights share std, stderr)
            continue
        bad = _overwrite(path, tmp_path / "flipped.h5", offset, bytes([raw[offset] ^ 0xFF]))
        with pytest.raises(SaltationFileError, match=f"{moment} .*(is|outside)"):
            read_ensemble(bad)
        assert main(["summary", bad]) == 2
        assert f"/{name}: {moment}" in capsys.readouterr().err
        checked += 1
    assert checked >= len(ens.quantities) - 3
