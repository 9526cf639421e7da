"""Corrupted copies of an ensemble file and of a sweep index through the analysis command line (part 5 of
tests/stress/campaign.sh): `summary COPY` and `sweep DIR/index.h5 --csv`, called as main(argv, isolate=True) here
(each file read in a child process, as the command line reads) and, for every tenth copy, as
`python3 -m saltation.analysis` in its own process.
Each must exit 0 or 2 with at most one line on stderr: a signal, a hang (120 s), another exception or more lines is a
failure, printed with the copy's seed. Prints the counts.

    PYTHONPATH=python /usr/bin/python3 tests/stress/reader_fuzz.py ENSEMBLE.h5 SWEEP_DIR COPIES WORK_DIR
"""
import contextlib
import io
import os
import random
import shutil
import signal
import subprocess
import sys

from saltation.analysis.__main__ import main


def damage(raw: bytes, rng: random.Random) -> bytes:
    """One of: bytes set at random offsets (half of them in the first 4 KB: superblock, root header, symbol
    tables), 8 bytes of 0xFF, or the file cut."""
    data = bytearray(raw)
    kind = rng.randrange(3)
    if kind == 0:
        for _ in range(rng.randint(1, 8)):
            data[rng.randrange(min(4096, len(data)) if rng.random() < 0.5 else len(data))] = rng.randrange(256)
    elif kind == 1:
        at = rng.randrange(len(data) - 8)
        data[at:at + 8] = b"\xff" * 8
    else:
        del data[rng.randrange(len(data)):]
    return bytes(data)


def in_process(argv):
    """(exit code, stderr lines) of main(argv), or a failure text."""
    err = io.StringIO()
    signal.alarm(120)
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = main(argv, isolate=True)
    except Exception as e:  # noqa: BLE001 -- what the campaign looks for
        return None, f"{type(e).__name__}: {e}"
    finally:
        signal.alarm(0)
    return code, err.getvalue()


def as_command(argv):
    done = subprocess.run([sys.executable, "-m", "saltation.analysis", *argv], capture_output=True, text=True,
                          timeout=120)
    return done.returncode, done.stderr


def main_fuzz(ensemble: str, sweep_dir: str, copies: int, work: str) -> int:
    def hang(*_):
        raise TimeoutError("no answer within 120 s")
    signal.signal(signal.SIGALRM, hang)
    copy_dir = os.path.join(work, "sweep")
    os.makedirs(copy_dir, exist_ok=True)
    for name in os.listdir(sweep_dir):  # the point files next to the damaged index
        if name != "index.h5":
            shutil.copyfile(os.path.join(sweep_dir, name), os.path.join(copy_dir, name))
    sources = {"ensemble": open(ensemble, "rb").read(), "index": open(os.path.join(sweep_dir, "index.h5"), "rb").read()}
    counts, failures = {}, 0
    for seed in range(copies):
        rng = random.Random(seed)
        which = ("ensemble", "index")[seed % 2]
        path = os.path.join(work, "damaged.h5") if which == "ensemble" else os.path.join(copy_dir, "index.h5")
        open(path, "wb").write(damage(sources[which], rng))
        argv = ["summary", path] if which == "ensemble" else ["sweep", path, "--csv", os.path.join(work, "t.csv"),
                                                               "-o", os.path.join(work, "t.png")]
        code, err = (as_command if seed % 10 == 9 else in_process)(argv)
        for key in [f"{which} exit {code}"] + [f"{which}: libhdf5 {what}" for what in ("crashed", "was still reading")
                                                if f"libhdf5 {what}" in err]:
            counts[key] = counts.get(key, 0) + 1
        if code not in (0, 2) or err.count("\n") > 1:
            failures += 1
            print(f"FAIL: seed {seed} ({which}): exit {code}: {err[:300]!r}")
    print(f"reader fuzz: {copies} damaged copies ({sum(s % 10 == 9 for s in range(copies))} as commands): "
          + ", ".join(f"{k}: {v}" for k, v in sorted(counts.items())) + f"; failures: {failures}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main_fuzz(sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]))
