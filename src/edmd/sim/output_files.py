"""The files a run will write, checked and claimed before its first collision.

A run that would fail to write its result at the end (a directory, device, FIFO or socket
in the way, a read-only place, the checkpoint path equal to the output) is refused up front,
and two runs never write the same file: each location is locked with fcntl.flock on
`<file>.lock`, which the kernel releases when the process ends, so a lock left by a killed
run is never in the way. A file is written to `<file>.part` and renamed over `<file>`, so
only a regular file (or nothing) may be at `<file>`: a rename over /dev/null would replace
the device with a regular file.
"""

from __future__ import annotations

import fcntl
import os
import stat
from contextlib import ExitStack, contextmanager


class OutputError(OSError):
    """An output or checkpoint location cannot be used; the message names it."""


KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISCHR, "a character device"),
         (stat.S_ISBLK, "a block device"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
         (stat.S_ISSOCK, "a socket"))


def special_kind(path) -> str | None:
    """What is at `path` when it exists and is not a regular file ("a character device",
    ...), following symbolic links; None for a regular file or nothing."""
    try:
        mode = os.stat(path).st_mode
    except (FileNotFoundError, NotADirectoryError):
        return None
    if stat.S_ISREG(mode):
        return None
    for test, kind in KINDS:
        if test(mode):
            return kind
    return "not a regular file"


def refuse_special(path, what: str = "output") -> None:
    """OutputError when something other than a regular file is at `path`: it is never
    replaced (the check writes nothing)."""
    kind = special_kind(path)
    if kind == "a directory":
        raise OutputError(f"{os.fspath(path)}: the {what} path is a directory; name a file "
                          "inside it")
    if kind is not None:
        raise OutputError(f"{os.fspath(path)}: the {what} path is {kind}, not a regular "
                          f"file; name a regular file for the {what} (this one is left as "
                          "it is)")


def check_place(path, what: str = "output") -> None:
    """Only a regular file or nothing is at `path`, and its folder exists (it is created)."""
    path = os.fspath(path)
    refuse_special(path, what)
    folder = os.path.dirname(os.path.abspath(path))
    parent = folder
    while not os.path.exists(parent):
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent):
        raise OutputError(f"{path}: cannot create the {what} folder {folder} ({parent} is a "
                          "file)")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as err:
        raise OutputError(f"{path}: cannot create the {what} folder {folder} "
                          f"({err.strerror})") from None


def probe_writable(path, what: str = "output") -> None:
    """Its temporary `<path>.part` can be created here. Called with the lock held: the
    probe removes `<path>.part`, which may be the temporary of the run holding the lock."""
    probe = f"{os.fspath(path)}.part"
    try:
        fd = os.open(probe, os.O_WRONLY | os.O_CREAT, 0o644)
    except OSError as err:
        raise OutputError(f"{os.fspath(path)}: the {what} cannot be written here "
                          f"({err.strerror})") from None
    os.close(fd)
    os.remove(probe)


def check_writable(path, what: str = "output") -> None:
    """`path` can be created or replaced by this process (its folder is created)."""
    check_place(path, what)
    probe_writable(path, what)


def same_file(a, b) -> bool:
    a, b = os.fspath(a), os.fspath(b)
    if os.path.realpath(a) == os.path.realpath(b):
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


@contextmanager
def locked(path, what: str = "output"):
    """Hold `<path>.lock` for the duration; another holder raises OutputError."""
    lock = f"{os.fspath(path)}.lock"
    while True:
        try:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as err:  # a read-only folder: nothing can be written beside it
            raise OutputError(f"{os.fspath(path)}: the {what} cannot be written here "
                              f"({err.strerror})") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.read(fd, 32).decode(errors="replace").strip() or "?"
            os.close(fd)
            raise OutputError(f"{path}: the {what} is in use by another run (pid {holder}, "
                              f"lock {lock}); wait for it to finish or choose another path") from None
        # The holder before us may have removed the lock file after we opened it: then
        # ours is a lock on a deleted file, and we try again on the new one.
        try:
            if os.stat(lock).st_ino == os.fstat(fd).st_ino:
                break
        except FileNotFoundError:
            pass
        os.close(fd)
    try:
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        yield
    finally:
        try:
            os.remove(lock)
        except OSError:
            pass
        os.close(fd)


@contextmanager
def claimed(out=None, checkpoint=None):
    """Check and lock the output and checkpoint locations of one run (either may be None)."""
    if out is not None and checkpoint is not None and same_file(out, checkpoint):
        raise OutputError(f"{checkpoint}: the checkpoint cannot be the output file itself "
                          "(it is deleted when the run ends); choose another --checkpoint")
    with ExitStack() as stack:
        for path, what in ((out, "output"), (checkpoint, "checkpoint")):
            if path is not None:
                check_place(path, what)
                stack.enter_context(locked(path, what))
                probe_writable(path, what)
        yield


def exit_on_sigterm() -> None:
    """Turn SIGTERM (a batch system or `kill` ending the job) into SystemExit, so that the
    temporary files and locks of the run are cleaned up as on Ctrl-C."""
    import signal
    import sys

    def handler(signum, frame):
        sys.exit(128 + signum)

    signal.signal(signal.SIGTERM, handler)
