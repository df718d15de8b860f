"""One ``coning batch`` request line -> its answer: the document the command line prints with ``--format json`` on
its own, plus the request's ``id``, or the error it is refused with (docs/json.md). ``batch`` reads the lines
and writes the answers, in one process or with workers (``batch_pool``); both answer each line here.

Each request runs through ``cli.main``, the entry point of a single run, with its own session and its
standard streams captured, and ``--format json`` forced: its document is exactly what the same command line
prints on its own. Only the start-up (Python, typer, coning's modules, the click command tree) is paid once.
"""

from __future__ import annotations

import contextlib
import contextvars
import io
import json
import traceback
from typing import Any

from ..errors import IOFailure
from .common import DOCUMENTS, command_words, takes_json

BAD_REQUEST = "bad_request"
UNSUPPORTED = "unsupported"
NO_DOCUMENT = "no_document"
INTERNAL = "internal"
INTERRUPTED = 130

MAX_LINE = 1 << 20  # bytes in one request line; a command line is a few hundred
MAX_DEPTH = 32  # nesting of an id; JSON nested deeper is refused before it is parsed
READ_SIZE = 1 << 16  # bytes of standard input read at a time


def _lines(stream):
    """(line number, text) of each line of standard input, read as UTF-8 bytes (``Lines``), each line as soon
    as it has come (a program may wait for an answer before it writes its next line)."""
    if stream is None:
        raise IOFailure("cannot read standard input: it is closed")
    raw = getattr(stream, "buffer", None)
    read1 = getattr(raw, "read1", None)

    def read() -> bytes:
        try:
            if raw is None:  # a text stream (in-process tests)
                return stream.read(READ_SIZE).encode("utf-8", "surrogatepass")
            return read1(READ_SIZE) if read1 is not None else raw.readline(MAX_LINE + 1)
        except (OSError, ValueError) as exc:  # closed or failing (EIO); ValueError: a closed file object
            raise IOFailure(f"cannot read standard input: {getattr(exc, 'strerror', None) or exc}") from None

    lines = Lines()
    while True:
        data = read()
        yield from lines.feed(data, end=not data)
        if not data:
            return


class Lines:
    """Standard input's bytes, fed in chunks of any size -> (line number, text) or (line number, (problem,)),
    so that one bad line is answered on its own: a line whose newline is not within ``MAX_LINE + 1`` bytes is
    one problem (skipped, not held), and so is one that is not UTF-8. One process and the workers' batch both
    read with it."""

    def __init__(self):
        self.buffer = bytearray()
        self.number = 0
        self.skipping = False  # inside a line too long to hold

    def feed(self, data: bytes, end: bool = False) -> list:
        out = []
        self.buffer += data
        while True:
            at = self.buffer.find(b"\n")
            if at < 0:
                if self.skipping or len(self.buffer) > MAX_LINE:
                    self.buffer.clear()
                    self.skipping = True
                if end and (self.buffer or self.skipping):
                    out.append(self._line(bytes(self.buffer), too_long=self.skipping))
                    self.buffer.clear()
                    self.skipping = False
                return out
            chunk = bytes(self.buffer[: at + 1])
            del self.buffer[: at + 1]
            out.append(self._line(chunk, too_long=self.skipping or len(chunk) > MAX_LINE + 1))
            self.skipping = False

    def _line(self, chunk: bytes, too_long: bool):
        self.number += 1
        if too_long:
            return self.number, (f"longer than {MAX_LINE // 1024} KiB; a request is one command line",)
        try:
            return self.number, chunk.decode("utf-8")
        except UnicodeDecodeError as exc:
            return self.number, (f"not UTF-8 (byte {exc.start + 1} of the line)",)


def _dumps(doc: dict, number: int) -> str:
    try:
        text = json.dumps(doc, ensure_ascii=False, allow_nan=False)
        text.encode("utf-8")
        return text
    except UnicodeEncodeError:  # a lone surrogate (never: requests are checked): escaped, still JSON
        return json.dumps(doc, allow_nan=False)
    except (ValueError, TypeError, RecursionError):  # never: ids are checked; a bug is still answered
        return json.dumps(_error(None, INTERNAL, f"line {number}: the answer is not JSON", 1, number))


def _not_text(value) -> bool:
    """Whether ``value`` (the id or args, checked for nesting already) holds a lone surrogate such as
    ``"\\ud800"``: JSON can escape one, but it is no character and cannot be written as UTF-8."""
    try:
        json.dumps(value, ensure_ascii=False).encode("utf-8")
    except UnicodeEncodeError:
        return True
    return False


def _nesting(line: str) -> int:
    """How deep brackets nest in ``line`` outside strings (a cheap scan, before json.loads recurses)."""
    depth = most = 0
    in_string = escaped = False
    for ch in line:
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
            most = max(most, depth)
        elif ch in "]}":
            depth -= 1
    return most


def _constant(name: str):
    raise ValueError(f"{name} is not a JSON number")


def _finite(text: str) -> float:
    value = float(text)
    if value in (float("inf"), float("-inf")):
        raise ValueError(f"{text[:20]} is beyond a double's range")
    return value


def run_line(line: str, number: int = 1) -> tuple[dict, int, str]:
    """One request line -> (output document, exit status, notes the command wrote to stderr)."""
    if len(line) > MAX_LINE:
        return _error(None, BAD_REQUEST, f"line {number}: longer than {MAX_LINE // 1024} KiB", 2, number), 2, ""
    if line.count("[") + line.count("{") > MAX_DEPTH and _nesting(line) > MAX_DEPTH:  # few brackets: not deep
        return (
            _error(
                None, BAD_REQUEST, f"line {number}: nested more than {MAX_DEPTH} deep; a request is flat", 2, number
            ),
            2,
            "",
        )
    try:
        request = json.loads(line, parse_constant=_constant, parse_float=_finite)
    except (ValueError, RecursionError) as exc:
        return _error(None, BAD_REQUEST, f"line {number}: not JSON ({exc})", 2, number), 2, ""
    if not isinstance(request, dict):
        return (
            _error(
                None,
                BAD_REQUEST,
                f'line {number}: expected an object such as {{"id": 1, "args": ["table"]}}',
                2,
                number,
            ),
            2,
            "",
        )
    if (not line.isascii() or "\\u" in line) and _not_text(request):  # plain ASCII holds no lone surrogate
        message = f"line {number}: a string holds a lone surrogate (such as \\ud800), not a character"
        return _error(None, BAD_REQUEST, message, 2, number), 2, ""
    rid = request.get("id")
    unknown = sorted(set(request) - {"id", "args"})
    if unknown:
        return (
            _error(
                rid, BAD_REQUEST, f"line {number}: unknown key {unknown[0][:40]!r} (expected id and args)", 2, number
            ),
            2,
            "",
        )
    args = request.get("args")
    if not isinstance(args, list) or not args or not all(isinstance(a, str) for a in args):
        return (
            _error(
                rid,
                BAD_REQUEST,
                f"line {number}: args must be a non-empty list of strings, the command "
                'line without "coning", such as ["table", "--range", "1000"]',
                2,
                number,
            ),
            2,
            "",
        )
    if any("\x00" in a for a in args):
        return _error(rid, BAD_REQUEST, f"line {number}: an argument holds a NUL character", 2, number), 2, ""
    doc, code, notes = run(args, rid)
    if code and doc.get("schema") == "coning.error":
        doc["line"] = number
    return doc, code, notes


def run(args: list[str], rid: Any = None) -> tuple[dict, int, str]:
    """One command line, in-process, as ``coning ARGS --format json`` -> (document + id, exit status, notes)."""
    from . import PARSED, _app_for, command_of, main

    root = command_of(_app_for(args, every=True))
    words = command_words(args, root)
    target = root
    for word in words:
        target = target.get_command(None, word)
    named = words and not hasattr(target, "get_command")
    if words and not named:  # a group alone (`profile`): its help is no answer
        shown = ", ".join(f"{' '.join(words)} {c}" for c in sorted(target.commands))
        return _error(rid, "usage", f"`{' '.join(words)}` needs a command: {shown}", 2), 2, ""
    if named and not takes_json(target):
        return (
            _error(
                rid,
                UNSUPPORTED,
                f"`{' '.join(words)}` prints no JSON document; batch runs the commands that take --format json",
                2,
            ),
            2,
            "",
        )
    forced = list(args)
    if named:
        forced = _without_format(forced)
        at = _after(forced, words)  # right after the command's name: no option of the request can take it
        forced[at:at] = ["--format", "json"]  # a --format in the request is replaced
    out, err = io.StringIO(), io.StringIO()
    context = contextvars.copy_context()  # the request's session stays in it

    documents: list = []

    def invoke() -> int:
        DOCUMENTS.set(documents)
        PARSED.set([])  # a command line seen before is not parsed again
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                return main(forced)
            except SystemExit as exc:
                return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)

    try:
        exit_code = context.run(invoke)
    except Exception:  # a bug in coning: its traceback on stderr, this request reported, the stream goes on
        return (
            _error(rid, INTERNAL, "internal error (a bug in coning; the traceback is on stderr)", 1),
            1,
            err.getvalue() + traceback.format_exc(),
        )
    if exit_code:
        reported = _session_failure(context)
        if reported is not None:
            code, message, _ = reported
            return _error(rid, code, message, exit_code), exit_code, ""
        message = err.getvalue().strip().splitlines()
        return _error(rid, "failed", message[-1] if message else f"exit status {exit_code}", exit_code), exit_code, ""
    if documents and not out.getvalue():  # the document emit made, as printing and reading it back gives
        doc = documents[0]
    else:
        from ..output.render import to_json

        try:
            doc = json.loads("".join(to_json(d) for d in documents) + out.getvalue())
        except ValueError:
            doc = None
    if not isinstance(doc, dict):
        return _error(rid, NO_DOCUMENT, "the command printed no JSON document", 2), 2, err.getvalue()
    return {"id": rid, **doc}, 0, err.getvalue()


def _after(args: list[str], words: list[str]) -> int:
    """The index in ``args`` just after the last of the command's ``words`` (``profile show``)."""
    k = 0
    for i, arg in enumerate(args):
        if arg == words[k]:
            k += 1
            if k == len(words):
                return i + 1
    return len(args)


def _without_format(args: list[str]) -> list[str]:
    """``args`` without its ``--format X`` / ``-f X`` / ``--format=X`` (before a ``--``)."""
    out: list[str] = []
    rest = iter(args)
    for arg in rest:
        if arg == "--":
            out += [arg, *rest]
            break
        if arg in ("--format", "-f"):
            next(rest, None)
        elif not (arg.startswith("--format=") or (arg.startswith("-f") and not arg.startswith("--"))):
            out.append(arg)
    return out


def _error(rid: Any, code: str, message: str, exit_code: int, line: int | None = None) -> dict:
    """A failed request's answer; ``line`` is its line number in the batch's input."""
    from ..output.schemas import stamp

    body: dict = {"error": {"code": code, "message": message}, "exit": exit_code}
    if line is not None:
        body["line"] = line
    return {"id": rid, **stamp("error", body)}


def _session_failure(context: contextvars.Context):
    from .common import _SESSION

    s = context.get(_SESSION)
    return s.failure if s is not None else None
