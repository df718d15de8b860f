"""Finding and reading a profile's text: the user's and the bundled profiles, a file named by path, and the
small files a profile names (a drag table); every way reading can fail is one problem naming the file."""

from __future__ import annotations

import errno
import os
from pathlib import Path

from .errors import ProfileError
from .profile_reader import close_match

DEFAULT_PROFILE = "paper-308-168"


def user_dir() -> Path:
    return Path(_user_dir_text())


def _user_dir_text() -> str:
    base = os.environ.get("XDG_CONFIG_HOME") or os.path.join(os.path.expanduser("~"), ".config")
    return os.path.join(base, "coning", "profiles")


BUNDLED = Path(__file__).absolute().parent / "profiles"  # package data (pyproject.toml)
_BUNDLED_TEXT = str(BUNDLED)


def bundled_names() -> list[str]:
    """The bundled profiles' names (package data: read from the folder once per process)."""
    global _BUNDLED_NAMES
    if _BUNDLED_NAMES is None:
        # the folder's names, not Path.glob (its pattern compiled and a Path made per file, at every start)
        _BUNDLED_NAMES = tuple(sorted(n[: -len(".toml")] for n in os.listdir(BUNDLED) if n.endswith(".toml")))
    return list(_BUNDLED_NAMES)


_BUNDLED_NAMES: tuple[str, ...] | None = None


def user_names() -> list[str]:
    d = user_dir()
    try:
        return sorted(p.stem for p in d.glob("*.toml")) if d.is_dir() else []
    except OSError:  # an unreadable folder holds no profiles coning can use
        return []


MAX_REF = 255  # bytes in a file name on common file systems; longer is no profile name


def _shown(ref: str) -> str:
    """A user's reference as it goes into a message: a very long one is shortened."""
    return ref if len(ref) <= 255 else f"{ref[:60]}... ({len(ref)} characters)"


def _read_file(path: Path, shown: str) -> str:
    """A profile file's text; every way reading it can fail is one line naming the file."""
    try:
        special = path.exists() and not path.is_file() and not path.is_dir()
    except OSError:
        special = False
    if special:  # a pipe or a device: reading it could wait for ever
        raise ProfileError([f"{shown}: not a regular file (a pipe or a device); give a profile .toml file"])
    try:
        size = path.stat().st_size if path.is_file() else 0
        if size > MAX_FILE_BYTES:
            raise ProfileError([too_large(shown, size, "a profile")])
        data = path.read_bytes()
    except FileNotFoundError:
        raise ProfileError([f"{shown}: no such file"]) from None
    except IsADirectoryError:
        raise ProfileError([f"{shown}: is a directory; give a profile .toml file or a profile name"]) from None
    except PermissionError:
        raise ProfileError([f"{shown}: cannot read it (permission denied)"]) from None
    except OSError as exc:
        reason = "the name is too long" if exc.errno == errno.ENAMETOOLONG else (exc.strerror or "cannot read it")
        raise ProfileError([f"{shown}: cannot read it ({reason})"]) from None
    if len(data) > MAX_FILE_BYTES:
        raise ProfileError([too_large(shown, len(data), "a profile")])
    if data.startswith(b"\xef\xbb\xbf"):  # a UTF-8 byte-order mark (some Windows editors write one)
        data = data[3:]
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ProfileError(
            [
                f"{shown}: not a UTF-8 text file (byte 0x{data[exc.start]:02x} at position "
                f"{exc.start}); a profile is TOML text"
            ]
        ) from None
    if "\x00" in text:
        raise ProfileError([f"{shown}: not a text file (it holds NUL bytes); a profile is TOML text"])
    return text


def read_text(ref: str | None) -> tuple[str, str]:
    """Resolve a profile reference to (source label, TOML text).

    None -> the embedded default; a path (has a separator or ends in .toml) -> that
    file; otherwise a name, looked up in the user directory, then the bundled set.
    """
    if ref is None:
        ref = DEFAULT_PROFILE
    shown = _shown(ref)
    if not ref.strip() or "\x00" in ref:
        raise ProfileError([f"{shown!r}: not a profile name or file"])
    looks_like_path = ref.endswith(".toml") or os.sep in ref or "/" in ref
    if looks_like_path:
        return str(Path(ref)), _read_file(Path(ref), shown)
    if len(ref.encode("utf-8", "replace")) > MAX_REF:
        raise ProfileError([f"{shown}: no such profile (the name is too long for a file)"])
    user = os.path.join(_user_dir_text(), f"{ref}.toml")  # paths as strings here: a request's hot path
    if os.path.isfile(user):  # False for a path that cannot be looked at too
        path = Path(user)
        return str(path), _read_file(path, str(path))
    if ref in bundled_names():
        with open(os.path.join(_BUNDLED_TEXT, f"{ref}.toml"), encoding="utf-8") as fh:
            return f"bundled:{ref}", fh.read()
    names = bundled_names()
    close = close_match(ref, names + user_names())
    hint = f" Did you mean {close[0]!r}?" if close else ""
    raise ProfileError(
        [
            f"{shown}: no such profile.{hint} Bundled profiles: {', '.join(names)}"
            + (f"; user profiles ({user_dir()}): {', '.join(user_names())}" if user_names() else "")
        ]
    )


MAX_FILE_BYTES = 1 << 20  # a profile, drag table or observations file: a few kB in practice
MAX_NESTING = 16  # tables and arrays within each other in a profile: [truing.covariance] matrix is 4 deep


def too_large(shown: str, size: int, what: str) -> str:
    return f"{shown}: too large ({size / (1 << 20):.1f} MiB); {what} is at most {MAX_FILE_BYTES >> 20} MiB"


def read_small_text(path: Path, what: str) -> str:
    """The text of a small file a profile names or a flag is given (a drag table, an observations file): UTF-8,
    a byte-order mark skipped (spreadsheets write one), at most ``MAX_FILE_BYTES`` read. ValueError with the
    reason for a missing file, a directory, a pipe or a device (reading one could wait for ever or never
    end), a larger file, bytes that are not UTF-8 or another OS error."""
    try:
        if path.exists() and not path.is_file():
            raise ValueError("is a directory" if path.is_dir() else "not a regular file (a pipe or a device)")
        with open(path, "rb") as fh:
            data = fh.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise ValueError("no such file") from None
    except OSError as exc:
        raise ValueError(exc.strerror or str(exc)) from None
    if len(data) > MAX_FILE_BYTES:
        raise ValueError(f"too large (over {MAX_FILE_BYTES >> 20} MiB); {what} is at most {MAX_FILE_BYTES >> 20} MiB")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"not UTF-8 text (byte 0x{data[exc.start]:02x} at position {exc.start})") from None


def decode(source: str, text: str) -> dict:
    """A profile's TOML text -> its tables; invalid, too large or too deeply nested TOML is one problem."""
    import tomllib  # here: a profile decoded before (``memo.stored``) needs no TOML parser

    if len(text) > MAX_FILE_BYTES:
        raise ProfileError([too_large(source, len(text.encode("utf-8", "replace")), "a profile")])
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ProfileError([f"{source}: invalid TOML: {exc}"]) from None
    except RecursionError:
        raise ProfileError([f"{source}: arrays or tables nested too deeply (at most {MAX_NESTING} levels)"]) from None
    where = _too_deep(data)
    if where is not None:
        raise ProfileError([f"{source}: {where}: nested more than {MAX_NESTING} levels deep"])
    return data


def _too_deep(data: dict) -> str | None:
    """The dotted key of the first value nested deeper than ``MAX_NESTING``, else None (no recursion)."""
    stack = [(data, "", 1)]
    while stack:
        node, key, depth = stack.pop()
        if depth > MAX_NESTING:
            return key or "(top)"
        items = node.items() if isinstance(node, dict) else enumerate(node)
        for k, v in items:
            if isinstance(v, (dict, list)):
                child = f"{key}[{k}]" if isinstance(k, int) else (f"{key}.{k}" if key else k)
                stack.append((v, child, depth + 1))
    return None
