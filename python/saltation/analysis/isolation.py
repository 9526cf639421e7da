"""Reads a file in a forked child process with a timeout (docs/file_format.md, "Reading a damaged file").

libhdf5 1.10 can crash (SIGSEGV, SIGABRT) or loop forever on damaged metadata, inside calls h5py cannot guard. With
`isolate=True` (the command line's choice) a reader runs in a child: the parent gets the child's result (pickled
through a pipe) or its SaltationFileError, and a child that crashes or outlasts the timeout becomes a
SaltationFileError naming the file. The fork and the child's first writes to the parent's memory cost 10-100 ms a
read (more the larger the calling process), so the API reads in-process unless asked. With other Python threads
running fork is unsafe and the read is in-process.
"""
from __future__ import annotations

import faulthandler
import gc
import os
import pickle
import select
import signal
import threading
import time

from .errors import SaltationFileError

BASE_TIMEOUT_S = 10.0    # a small file reads in milliseconds
BYTES_PER_SECOND = 20e6  # plus the time to read the whole file at this rate


def default_timeout(path: str) -> float:
    try:
        size = os.path.getsize(path)
    except OSError:
        size = 0
    return BASE_TIMEOUT_S + size / BYTES_PER_SECOND


def _child(read, path: str, out: int) -> None:
    """In the child: read(path) or its exception, pickled to `out`; then exit without the parent's cleanup."""
    try:
        gc.disable()  # a collection would write to every object's page, copying the parent's memory
        faulthandler.disable()  # a crash here is the parent's one-line error, not a traceback
        os.dup2(os.open(os.devnull, os.O_WRONLY), 2)  # libhdf5's own messages before a crash
        try:
            payload = (True, read(path))
        except BaseException as e:  # noqa: BLE001 -- handed to the parent, which raises it
            payload = (False, e)
        with os.fdopen(out, "wb") as pipe:
            try:
                data = pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL)
            except Exception as e:  # noqa: BLE001 -- an exception that does not pickle
                data = pickle.dumps((False, RuntimeError(f"{type(payload[1]).__name__}: {e}")))
            pipe.write(data)
    finally:
        os._exit(0)


def _receive(fd: int, timeout: float):
    """Everything the child writes, or None when it is still writing after `timeout` seconds."""
    chunks, deadline = [], time.monotonic() + timeout
    while True:
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([fd], [], [], left)[0]:
            return None
        chunk = os.read(fd, 1 << 20)
        if not chunk:
            return b"".join(chunks)
        chunks.append(chunk)


def read_isolated(read, path: str, isolate: bool, timeout: float = None):
    """read(path): with `isolate`, in a child process: its result, or its exception raised here; SaltationFileError
    when the child crashes or is still reading after `timeout` seconds (default: default_timeout(path))."""
    path = str(path)
    if not isolate or not hasattr(os, "fork") or threading.active_count() > 1:
        return read(path)
    if timeout is None:
        timeout = default_timeout(path)
    fd_in, fd_out = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(fd_in)
        _child(read, path, fd_out)
    os.close(fd_out)
    data = None
    try:
        data = _receive(fd_in, timeout)
    finally:
        os.close(fd_in)
        if data is None:  # timed out, or interrupted (Ctrl-C) here
            os.kill(pid, signal.SIGKILL)
        status = os.waitpid(pid, 0)[1]
    if data is None:
        raise SaltationFileError(f"{path}: corrupted or unreadable (libhdf5 was still reading it after {timeout:.3g} s)")
    if os.WIFSIGNALED(status):
        name = signal.Signals(os.WTERMSIG(status)).name
        raise SaltationFileError(f"{path}: corrupted or unreadable (libhdf5 crashed reading it: {name})")
    ok, value = pickle.loads(data)
    if not ok:
        raise value
    return value
