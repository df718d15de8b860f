"""Writing the user's files: atomically, and never over an existing file without ``force``.

A crash, a full disk or a failing renderer leaves either the old file or the new one,
never half of one: the data goes to a temporary file in the destination's directory,
is flushed and fsynced, and then takes the destination's name in one step
(``os.link`` when the file must not be replaced, which fails if the name was taken in
the meantime; ``os.replace`` with ``force``).

``what`` names the file in messages: the library argument it came from (``"out"``, the default, ``"csv"``,
``"plot"``) or ``"profile"``; errors carry it as their ``key`` (``ConingError.about``), and the CLI writes
the option's name in its place (``cli/flags.py``). An existing file's error has ``values["exists"]``.
"""

from __future__ import annotations

import errno
import os
import tempfile
from pathlib import Path
from typing import BinaryIO, Callable

from .errors import IOFailure, OutputError  # noqa: F401 (re-exported)

# The environment failed (exit 1); other OS errors on a path mean the path cannot be used as given (exit 2).
_ENVIRONMENT = {errno.ENOSPC, errno.EIO, errno.EDQUOT, errno.EFBIG, errno.ENOMEM}


def _shown(p: Path) -> str:
    text = str(p)
    return text if len(text) <= 255 else f"{text[:60]}... ({len(text)} characters)"


def _error(cls, what: str, detail: str, **values):
    return cls.about(what, detail, sep=" ", **values)


def _exists(what: str, shown: str) -> OutputError:
    return _error(OutputError, what, f"{shown}: file exists", exists=True, path=shown)


def _os_failure(what: str, p: Path, exc: OSError, doing: str = "cannot write"):
    """An OS error on an output path as one line naming it: an IOFailure for a full disk or a failing
    device, an OutputError for a path that cannot be used (too long, not allowed, read-only)."""
    reason = "the name is too long" if exc.errno == errno.ENAMETOOLONG else (exc.strerror or "input/output error")
    cls = IOFailure if exc.errno in _ENVIRONMENT else OutputError
    return _error(cls, what, f"{_shown(p)}: {doing}: {reason}", path=_shown(p))


def check_writable(path: str | os.PathLike, *, force: bool = False, what: str = "out") -> Path:
    """Fail early (before any work) when ``path`` exists and ``force`` is off, or its folder is missing."""
    p = Path(path)
    if not str(path).strip() or "\x00" in str(path):
        raise _error(OutputError, what, f"{str(path)!r}: not a file name")
    try:
        if p.is_dir():
            raise _error(OutputError, what, f"{_shown(p)}: is a directory; give a file name")
        if p.exists() and not p.is_file():  # a device, a pipe or a socket is never replaced by a file
            raise _error(OutputError, what, f"{_shown(p)}: not a regular file (a device or a pipe); give a file name")
        if p.exists() and not force:
            raise _exists(what, _shown(p))
        if not p.parent.is_dir():
            raise _error(OutputError, what, f"{_shown(p)}: folder {_shown(p.parent)} does not exist")
        if any(len(part.encode("utf-8", "replace")) > 255 for part in p.parts):
            raise _error(OutputError, what, f"{_shown(p)}: the name is too long for a file")
    except OSError as exc:
        raise _os_failure(what, p, exc, "cannot use it") from None
    return p


def is_folder(path: str | os.PathLike) -> bool:
    try:
        return Path(path).is_dir()
    except OSError:
        return False


def make_folder(folder: str | os.PathLike, what: str) -> Path:
    """Create ``folder`` (and its parents) for a file about to be written; one line if that fails."""
    p = Path(folder)
    try:
        p.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        raise OutputError.about(
            what, f"cannot make the folder {_shown(p)}: a file of that name is in the way"
        ) from None
    except OSError as exc:
        raise _os_failure(what, p, exc, "cannot make the folder") from None
    return p


def _new_file_mode() -> int:
    # mkstemp makes 0600 files; a written card or profile should get the user's usual mode.
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass  # some filesystems cannot fsync a directory; the rename is still atomic
    finally:
        os.close(fd)


def write_atomic(
    path: str | os.PathLike, writer: Callable[[BinaryIO], None], *, force: bool = False, what: str = "out"
) -> Path:
    """Write a file by calling ``writer(binary_file)``; the destination changes only if it returns.

    Without ``force`` an existing file is never replaced (:class:`OutputError`). Any error of
    ``writer`` propagates after the temporary file is removed; the original file is untouched.
    OS errors become one line naming the file: :class:`IOFailure` (exit 1) for a full disk or a failing device,
    :class:`OutputError` (exit 2) for a path that cannot be used (permissions, a read-only place).
    """
    dest = Path(path)
    if dest.is_symlink() and force:
        dest = Path(os.path.realpath(dest))  # replace the file the link points to, keep the link
    check_writable(dest, force=force, what=what)
    folder = dest.parent
    try:
        fd, tmp_name = tempfile.mkstemp(prefix=f".{dest.name[:100]}.", suffix=".tmp", dir=folder)
    except OSError as exc:
        raise _os_failure(what, dest, exc, f"cannot write in {_shown(folder)}") from None
    tmp = Path(tmp_name)
    try:
        with os.fdopen(fd, "wb") as fh:
            writer(fh)
            fh.flush()
            os.fsync(fh.fileno())
        mode = (dest.stat().st_mode & 0o7777) if dest.exists() else _new_file_mode()
        os.chmod(tmp, mode)
        if force:
            os.replace(tmp, dest)
        else:
            _link_new(tmp, dest, what)
        _fsync_dir(folder)
    except OSError as exc:
        _remove(tmp)
        raise _os_failure(what, dest, exc) from None
    except BaseException:
        _remove(tmp)
        raise
    return dest


def _link_new(tmp: Path, dest: Path, what: str) -> None:
    """Give ``tmp`` the name ``dest`` only if that name is free (no check-then-replace race)."""
    try:
        os.link(tmp, dest)
    except FileExistsError:
        _remove(tmp)
        raise _exists(what, str(dest)) from None
    except OSError as exc:
        if exc.errno not in (errno.EPERM, errno.ENOTSUP, errno.EOPNOTSUPP, errno.EXDEV, errno.EMLINK):
            raise
        # A filesystem without hard links (FAT, some network mounts): checked above, replace now.
        if dest.exists():
            _remove(tmp)
            raise _exists(what, str(dest)) from None
        os.replace(tmp, dest)
        return
    _remove(tmp)


def _remove(p: Path) -> None:
    try:
        p.unlink()
    except FileNotFoundError:
        pass
    except OSError:
        pass


def write_text(path: str | os.PathLike, text: str, *, force: bool = False, what: str = "out") -> Path:
    """:func:`write_atomic` for UTF-8 text."""
    data = text.encode("utf-8")
    return write_atomic(path, lambda fh: fh.write(data), force=force, what=what)
