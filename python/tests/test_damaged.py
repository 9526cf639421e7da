"""Files on which libhdf5 itself crashes or never returns: the readers with isolate=True (a child process,
saltation/analysis/isolation.py) raise one SaltationFileError within a bounded time, and the command line (which
reads so) prints one line and exits 2. In the reading process these cases kill it (SIGSEGV, SIGABRT) or hang it.
"""
import dataclasses
import os
import re
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

import saltation
from saltation.analysis import isolation
from saltation.analysis.__main__ import main
from saltation.analysis.reader import SaltationFileError, read_ensemble, read_file
from saltation.analysis.sweep import read_index
from conftest import SITE
from test_reader import _attribute_message
from test_sweep import index  # noqa: F401 -- the module-scoped sweep fixture


def _damaged(src, dst, changes):
    raw = bytearray(open(src, "rb").read())
    for offset, value in changes:
        raw[offset] = value
    open(dst, "wb").write(bytes(raw))
    return str(dst)


def _heap_string_length(raw: bytes, text: bytes) -> int:
    """Offset of the second byte of the 8-byte size of the global heap object holding `text` (a variable-length
    string): set, the object claims ~48 KB beyond its collection, and libhdf5 1.10 reads and frees out of bounds."""
    found = re.search(re.escape(len(text).to_bytes(8, "little") + text), raw)
    assert found, f"no global heap object {text!r}"
    return found.start() + 1


def _cli(*args):
    done = subprocess.run([sys.executable, "-m", "saltation.analysis", *args], env=dict(os.environ, PYTHONPATH=SITE),
                          capture_output=True, text=True, timeout=60)
    return done.returncode, done.stdout, done.stderr


def test_an_index_on_which_libhdf5_crashes_is_one_error(index, tmp_path):  # noqa: F811
    """The units "deg" of the index's mean_takeoff_angle with a huge length: libhdf5 1.10 segfaults, aborts in
    free(), loops inside the attribute read or returns ~48 KB of the heap as the units, depending on the heap's
    state: each is one SaltationFileError. Or it returns "deg" and a NUL from the heap, and h5py the intact units:
    then the read is the sound file's. Every read below runs in a fresh child, on a heap of its own."""
    raw = open(index, "rb").read()
    bad = _damaged(index, tmp_path / "index.h5", [(_heap_string_length(raw, b"deg"), 0xBB)])
    start = time.monotonic()
    try:
        got = read_index(bad, isolate=True, timeout=5)
        assert _same(dataclasses.replace(got, path=index), read_index(index))
    except SaltationFileError as e:
        assert re.match(re.escape(bad) + r": corrupted or unreadable \(", str(e))
    assert time.monotonic() - start < 6
    csv, sound_csv = tmp_path / "t.csv", tmp_path / "sound.csv"
    code, out, err = _cli("sweep", bad, "--csv", str(csv))
    if code == 0:
        assert _cli("sweep", index, "--csv", str(sound_csv))[0] == 0 and csv.read_text() == sound_csv.read_text()
    else:
        assert (code, out) == (2, "")
        assert re.fullmatch(f"saltation.analysis: {re.escape(bad)}: corrupted or unreadable .*\n", err)
    try:
        assert saltation.open(bad, isolate=True).identical(saltation.open(index))
    except SaltationFileError as e:
        assert "corrupted or unreadable" in str(e)


def test_a_crash_inside_an_isolated_read_is_one_error(tmp_path):
    """A reader that dies of SIGSEGV in its child (as libhdf5 does on some damaged files) is one
    SaltationFileError naming the file and the signal."""
    path = str(tmp_path / "any.h5")
    open(path, "wb").close()
    with pytest.raises(SaltationFileError, match=re.escape(path) + r": corrupted or unreadable \(libhdf5 crashed "
                                                                     r"reading it: SIGSEGV\)"):
        isolation.read_isolated(lambda p: os.kill(os.getpid(), signal.SIGSEGV), path, True, timeout=5)


def test_a_units_attribute_of_kilobytes_is_a_damaged_index(index, tmp_path):  # noqa: F811
    """The read that libhdf5 survives: the units come back as kilobytes of heap, which no unit is."""
    bad = str(tmp_path / "index.h5")
    with open(index, "rb") as src, open(bad, "wb") as dst:
        dst.write(src.read())
    with h5py.File(bad, "r+") as f:
        f["mean_takeoff_angle"].attrs["units"] = "x" * 49152
    with pytest.raises(SaltationFileError, match=r"the units of /mean_takeoff_angle are 49152 characters, not a unit"):
        read_index(bad)


def test_a_read_that_never_returns_is_stopped_at_the_timeout(tmp_path, monkeypatch, capsys):
    """A FIFO without a writer: opening it blocks inside libhdf5 as a looping read does."""
    fifo = str(tmp_path / "index.h5")
    os.mkfifo(fifo)
    for reader in (read_index, read_ensemble, read_file, saltation.open):
        start = time.monotonic()
        with pytest.raises(SaltationFileError, match=re.escape(fifo) + r": .*still reading it after 0.2 s"):
            reader(fifo, isolate=True, timeout=0.2)
        assert time.monotonic() - start < 1.5
    monkeypatch.setattr(isolation, "BASE_TIMEOUT_S", 0.2)
    assert main(["sweep", fifo], isolate=True) == 2
    assert main(["summary", fifo], isolate=True) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and all("still reading it after 0.2 s" in line for line in err)


def _header_offsets(path):
    """Offsets of superblock fields and of the first bytes of three object headers (root, a group, a dataset)."""
    with h5py.File(path, "r") as f:
        headers = [h5py.h5o.get_info(f[name].id).addr for name in ("/", "/hops", "/hops/length/counts")]
    return list(range(8, 40, 8)) + [addr + k for addr in headers for k in (0, 8)]


def test_damaged_superblock_and_object_headers_are_one_error(run, tmp_path, capsys):
    """A byte of the superblock or of an object header inverted, the version byte of the root's hops_per_grain
    attribute message set to 0xFF (libhdf5 1.10 segfaults on it after some reads), or the file cut inside an object header: one
    SaltationFileError naming the file (or the undamaged data), never a crash, a hang or another exception."""
    path, _ = run
    raw = open(path, "rb").read()
    offsets = _header_offsets(path)
    errors = 0
    for offset in offsets:
        bad = _damaged(path, tmp_path / "bad.h5", [(offset, raw[offset] ^ 0xFF)])
        try:
            assert "length" in read_file(bad, isolate=True, timeout=10).quantities
        except SaltationFileError as e:
            assert str(e).startswith(bad + ": ")
            errors += 1
    assert errors >= len(offsets) - 2
    crash = _damaged(path, tmp_path / "crash.h5", [(_attribute_message(raw, b"hops_per_grain"), 0xFF)])
    with pytest.raises(SaltationFileError, match=re.escape(crash) + r": corrupted or unreadable \("):
        read_ensemble(crash, isolate=True)  # a crash in a forked child; an HDF5 error in a fresh process
    cut = tmp_path / "cut.h5"
    cut.write_bytes(raw[:offsets[-1]])
    for damaged in (crash, str(cut)):
        assert main(["summary", damaged], isolate=True) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and err.startswith(f"saltation.analysis: {damaged}: ")


def _same(a, b) -> bool:
    if dataclasses.is_dataclass(a):
        return type(a) is type(b) and _same(dataclasses.asdict(a), dataclasses.asdict(b))
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and np.array_equal(a, b, equal_nan=a.dtype.kind == "f")
    return a == b or (a != a and b != b)  # NaN statistics of failed points


def test_a_sound_file_reads_the_same_in_the_child_and_in_process(run, index):  # noqa: F811
    assert _same(read_ensemble(run[0], isolate=True), read_ensemble(run[0]))
    assert _same(read_index(index, isolate=True), read_index(index))
    ens = read_ensemble(run[0])
    assert not _same(ens.quantities["length"], ens.quantities["height"])
