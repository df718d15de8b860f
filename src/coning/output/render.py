"""Rendering: tabular results to a terminal table, plain text, CSV, JSON or Markdown.

Values arrive already in the user's units (the command converts SI once); this module
only lays them out. Rich is imported only when a human table goes to a terminal, so
scripts reading JSON or CSV never pay for it.

Tables that fit: a human table is laid out here, for a width (the terminal's, or 80 columns when the
output is piped), before anything is printed. A number is never cut, wrapped or ellipsized: a column
either fits whole or is left out, and the table then says which columns it left out and how to get them
back. Which columns are shown comes from each :class:`Column`'s ``priority``: ``LABEL`` (the row's name:
always shown), ``CORE`` (shown by default) and higher numbers (extras, added in that order while they fit).
A command adding a column only gives it a priority. Text columns marked ``wrap`` (notes, sources) wrap at
spaces; headers wrap at spaces too. CSV and JSON always carry every column.
"""

from __future__ import annotations

import functools
import math
import os
import re
import shutil
import sys
import textwrap
from dataclasses import field
from typing import Any

from ..errors import InputError, RenderError  # noqa: F401 (re-exported)
from ..records import dataclass

FORMATS = ("table", "csv", "json", "markdown")
PIPE_WIDTH = 80  # columns of plain text written to a pipe or a file
LABEL, CORE = -1, 0  # column priorities: the row's label; shown by default; larger = an extra, dropped first
PLAIN_GAP, RICH_GAP = 2, 3  # characters between two columns: spaces; rich's " │ "
WRAP_ROOM = 30  # characters a wrapping note column keeps before an extra column is added
LABEL_ROOM = 24  # characters of a row label kept on one line before an extra column is added
LONG_WORD = 16  # a word in wrapping text longer than this (a path) may break; no number is this long


@dataclass(frozen=True)
class Column:
    key: str  # machine name (CSV header, JSON key, the name a user chooses columns by)
    header: str  # human header, with its unit; wraps at spaces when the column is narrower
    digits: int | None = 2  # decimals; None = text
    align: str = "right"
    json_digits: int | None = None  # decimals in JSON when finer than on screen
    priority: int = CORE  # LABEL, CORE, or an extra's rank (1 = the first added when there is room)
    wrap: bool = False  # text that may wrap at spaces (a note); numbers and other cells never wrap

    @property
    def data_digits(self) -> int | None:
        return self.json_digits if self.json_digits is not None else self.digits

    @property
    def core(self) -> bool:
        """Shown by default (and the label, always)."""
        return self.priority <= CORE


@dataclass
class Tabular:
    title: str
    columns: list[Column]
    rows: list[dict[str, Any]]
    subtitle: list[str] = field(default_factory=list)
    footer: list[str] = field(default_factory=list)
    # result lines kept when the output is quiet (a hit probability, a seed)
    essential: list[str] = field(default_factory=list)
    quiet: bool = False  # quiet output: no title, notes or hints; data and essential lines only


# --- numbers ----------------------------------------------------------------------------------


def clean(value: Any, digits: int | None) -> Any:
    """Round for output; refuse NaN and infinities (an impossible state is an error, never printed)."""
    if isinstance(value, float):
        if not math.isfinite(value):
            raise RenderError("a result is not a finite number (NaN or infinity); refusing to print it")
        if digits is not None:
            value = round(value, digits)
        return 0.0 if value == 0 else value  # never -0.0
    return value


@functools.cache
def _negative_zero() -> re.Pattern:
    """Compiled at its first use, not at every start: a JSON document never uses it."""
    return re.compile(r"(?<![\w.\-+])-(0(?:\.0+)?(?:[eE][-+]?\d+)?%?)(?![\w.])")


def no_negative_zero(text: str) -> str:
    """``-0.00`` (a small negative number rounded for print) is written ``0.00``: a zero has no sign."""
    return _negative_zero().sub(r"\1", text)


def fixed(value: float, digits: int, sign: bool = False) -> str:
    """``value`` with ``digits`` decimals (``+`` for positive ones with ``sign``), never ``-0.00``."""
    v = clean(float(value), digits)
    return f"{v:+.{digits}f}" if sign and v != 0 else f"{v:.{digits}f}"


def _text(value: Any, digits: int | None) -> str:
    if value is None:
        return "-"
    if isinstance(value, float) and digits is not None:
        return f"{clean(value, digits):.{digits}f}"
    return no_negative_zero(str(value))


def check_finite(obj: Any) -> Any:
    if isinstance(obj, float) and not math.isfinite(obj):
        raise RenderError("a result is not a finite number (NaN or infinity); refusing to print it")
    if isinstance(obj, dict):
        for v in obj.values():
            check_finite(v)
    elif isinstance(obj, (list, tuple)):
        for v in obj:
            check_finite(v)
    return obj


def _positive_zeros(obj: Any) -> Any:
    if isinstance(obj, float):
        return 0.0 if obj == 0 else obj
    if isinstance(obj, dict):
        return {k: _positive_zeros(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_positive_zeros(v) for v in obj]
    return obj


def to_json(doc: dict) -> str:
    import json

    return json.dumps(json_value(doc), indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def json_value(doc: dict) -> Any:
    """The document as ``to_json`` writes it, as Python values (finite, no negative zero, lists)."""
    return _positive_zeros(check_finite(doc))


_PLAIN = (str, int, float, bool, type(None))


def plain_json(obj: Any) -> bool:
    """Whether ``json.loads(json.dumps(obj))`` gives ``obj`` back (text keys, JSON's own types only)."""
    if type(obj) in _PLAIN:
        return True
    if type(obj) is dict:
        return all(type(k) is str and plain_json(v) for k, v in obj.items())
    if type(obj) is list:
        return all(plain_json(v) for v in obj)
    return False


def plain_json_value(doc: dict) -> Any:
    """``json_value(doc)`` when ``plain_json`` holds for it, else None, in one walk of the document instead
    of three (``coning batch`` hands each request's document on as values): the same checks (a NaN or an
    infinity anywhere raises ``RenderError``), the same values."""
    plain = True
    isfinite = math.isfinite

    def walk(obj: Any) -> Any:
        nonlocal plain
        kind = type(obj)
        if kind is float:
            if not isfinite(obj):
                raise RenderError("a result is not a finite number (NaN or infinity); refusing to print it")
            return 0.0 if obj == 0 else obj
        if kind is str or kind is int or kind is bool or obj is None:
            return obj
        # The common containers first, their floats and atoms taken here (a call per value was half the walk);
        # the same as the general branches below.
        if kind is dict:
            out = {}
            for k, v in obj.items():
                if type(k) is not str:
                    plain = False
                vk = type(v)
                if vk is float:
                    if not isfinite(v):
                        raise RenderError("a result is not a finite number (NaN or infinity); refusing to print it")
                    out[k] = 0.0 if v == 0 else v
                elif vk is str or vk is int or vk is bool or v is None:
                    out[k] = v
                else:
                    out[k] = walk(v)
            return out
        if kind is list:
            items = []
            for v in obj:
                vk = type(v)
                if vk is float:
                    if not isfinite(v):
                        raise RenderError("a result is not a finite number (NaN or infinity); refusing to print it")
                    items.append(0.0 if v == 0 else v)
                elif vk is str or vk is int or vk is bool or v is None:
                    items.append(v)
                else:
                    items.append(walk(v))
            return items
        if isinstance(obj, float):
            value = 0.0 if obj == 0 else obj
            if not isfinite(obj):
                raise RenderError("a result is not a finite number (NaN or infinity); refusing to print it")
            if type(value) is not float:
                plain = False
            return value
        if isinstance(obj, dict):
            out = {}
            for k, v in obj.items():
                if type(k) is not str:
                    plain = False
                out[k] = walk(v)
            return out
        if isinstance(obj, (list, tuple)):
            return [walk(v) for v in obj]
        if kind not in _PLAIN:
            plain = False
        return obj

    value = walk(doc)
    return value if plain else None


def json_rows(tab: Tabular) -> list[dict[str, Any]]:
    """Each row's values of the columns, ``clean`` with each column's digits (a plain float's rounding
    written out here: the same values, without a call per cell)."""
    cols = [(c.key, c.data_digits) for c in tab.columns]
    isfinite = math.isfinite
    out = []
    for r in tab.rows:
        row = {}
        for key, digits in cols:
            if key not in r:
                continue
            value = r[key]
            if type(value) is float and isfinite(value):
                if digits is not None:
                    value = round(value, digits)
                row[key] = 0.0 if value == 0 else value
            else:
                row[key] = clean(value, digits)
        out.append(row)
    return out


def to_csv(tab: Tabular) -> str:
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow([c.key for c in tab.columns])
    for r in tab.rows:
        w.writerow(["" if r.get(c.key) is None else _text(r.get(c.key), c.data_digits) for c in tab.columns])
    return buf.getvalue()


# --- choosing the columns -------------------------------------------------------------------------


def column_names(tabs: list[Tabular]) -> list[str]:
    return list(dict.fromkeys(c.key for t in tabs for c in t.columns))


def resolve_columns(tabs: list[Tabular], text: str | None) -> list[str] | None:
    """A list of column names (the columns the user chose) -> column keys; ``all`` = every column; None = the default.

    A name is a column's key (its JSON key, ``elevation_mil``) or the start of exactly one key
    (``mach``, ``velocity``)."""
    if text is None:
        return None
    names = [n.strip() for n in text.split(",")]
    known = column_names(tabs)
    if not all(names):
        empty = "" if not any(names) else f"an empty item in {text!r}; "
        raise InputError(f"{empty}expected a list of column names or 'all'; columns: {', '.join(known)}")
    if names == ["all"]:
        return known
    chosen = []
    for n in names:
        if n in known:
            chosen.append(n)
            continue
        starts = [k for k in known if k.startswith(n + "_")]
        if len(starts) == 1:
            chosen.append(starts[0])
        elif starts:
            raise InputError(f"{n!r} could be {', '.join(starts)}; name one")
        else:
            raise InputError(f"no column {n!r}; columns: {', '.join(known)} (or all)")
    return list(dict.fromkeys(chosen))


@dataclass(frozen=True)
class Layout:
    """The columns of one table that fit a width, each with its width and header lines."""

    columns: tuple[Column, ...]
    widths: tuple[int, ...]
    headers: tuple[tuple[str, ...], ...]
    left_out: tuple[Column, ...]  # chosen (or core) columns that did not fit
    extras: tuple[Column, ...]  # extras the default choice had no room for
    gap: int

    @property
    def width(self) -> int:
        return sum(self.widths) + self.gap * max(len(self.widths) - 1, 0)


def _words(text: str) -> list[str]:
    return text.split() or [""]


def _cells(tab: Tabular) -> dict[str, list[str]]:
    return {c.key: [_text(r.get(c.key), c.digits) for r in tab.rows] for c in tab.columns}


def _min_width(c: Column, cells: list[str]) -> int:
    """The narrowest a column can be: its widest cell (a wrapping column: its longest word), and the
    longest word of its header."""
    head = max(len(w) for w in _words(c.header))
    if c.wrap:
        return max([head] + [min(len(w), LONG_WORD) for s in cells for w in _words(s)])
    return max([head] + [len(s) for s in cells])


def _wrap(text: str, width: int) -> list[str]:
    """Lines of at most ``width`` broken at spaces; only a word longer than LONG_WORD (and the width) breaks,
    and then at a boundary inside it (after ``.`` or ``/``, else after ``_`` or ``-``, or before ``(``:
    ``(stability.`` / ``spin_history)``), mid-word only where it has none."""
    words = text.split()
    if width < LONG_WORD or all(len(w) <= width for w in words):
        return textwrap.wrap(text, width, break_long_words=width >= LONG_WORD, break_on_hyphens=False) or [""]
    lines: list[str] = []
    cur = ""
    for w in words:
        while w:
            room = width - (len(cur) + 1 if cur else 0)
            if len(w) <= room:
                cur, w = (f"{cur} {w}" if cur else w), ""
            elif len(w) <= width and cur:
                lines.append(cur)
                cur = ""
            else:
                cut = _boundary(w, room)
                if cut is None and cur:
                    lines.append(cur)
                    cur = ""
                    continue
                cut = cut or room  # no boundary on an empty line: the word breaks where it must
                lines.append(f"{cur} {w[:cut]}" if cur else w[:cut])
                cur, w = "", w[cut:]
    return lines + ([cur] if cur else []) or [""]


def _boundary(word: str, most: int) -> int | None:
    """The longest head of ``word`` of at most ``most`` characters that ends at a boundary inside it."""
    for marks in ("./", "_-"):
        cuts = [k for k in range(1, min(most, len(word) - 1) + 1) if word[k - 1] in marks or word[k] == "("]
        if cuts:
            return cuts[-1]
    return None


def layout(tab: Tabular, width: int | None, wanted: list[str] | None = None, gap: int = PLAIN_GAP) -> Layout:
    """Choose the columns of ``tab`` that fit ``width`` (None: no limit) and size them.

    ``wanted`` (the columns the user chose) replaces the default choice (label and core columns, then extras by
    priority while they fit). Columns that do not fit are left out whole, the lowest priority first, and
    listed in ``left_out``; a number is never cut. Spare width goes to wrapping columns, then to headers
    that would otherwise take more lines."""
    cells = _cells(tab)
    index = {c.key: k for k, c in enumerate(tab.columns)}
    mins = {c.key: _min_width(c, cells[c.key]) for c in tab.columns}
    labels = [c for c in tab.columns if c.priority == LABEL]
    if wanted is None:
        base = [c for c in tab.columns if c.priority == CORE]
        extras = sorted((c for c in tab.columns if c.priority > CORE), key=lambda c: (c.priority, index[c.key]))
    else:
        base = [c for c in tab.columns if c.key in wanted and c.priority != LABEL]
        extras = []

    def total(cols) -> int:
        return sum(mins[c.key] for c in cols) + gap * max(len(cols) - 1, 0)

    shown = labels + base
    left_out: list[Column] = []
    if width is not None:
        order = {c.key: (wanted.index(c.key) if wanted else c.priority, index[c.key]) for c in base}
        while total(shown) > width and any(c.priority != LABEL for c in shown):
            drop = max((c for c in shown if c.priority != LABEL), key=lambda c: order[c.key])
            shown.remove(drop)
            left_out.append(drop)
    # an extra is added only if wrapping text keeps some room beside it: row labels on one line (up to
    # LABEL_ROOM characters), notes at least WRAP_ROOM wide
    full = {
        c.key: max(
            mins[c.key],
            min(LABEL_ROOM if c.priority == LABEL else WRAP_ROOM, max(len(x) for x in cells[c.key] + [c.header])),
        )
        if c.wrap
        else mins[c.key]
        for c in tab.columns
    }

    def roomy(cols) -> int:
        return sum(full[c.key] for c in cols) + gap * max(len(cols) - 1, 0)

    skipped = []
    for c in extras:
        if width is None or roomy(shown + [c]) <= width:
            shown.append(c)
        else:
            skipped.append(c)
    shown.sort(key=lambda c: index[c.key])
    widths = {c.key: mins[c.key] for c in shown}
    spare = (width - total(shown)) if width is not None else 10**6
    wrapping = [c for c in shown if c.wrap]
    if wrapping and width is None:
        for c in wrapping:
            widths[c.key] = max(len(s) for s in cells[c.key] + [c.header])
    elif wrapping:  # the room left goes where it saves the most lines (a wrapped row label counts double)

        def height(w: dict) -> int:
            lines = 0
            for k in range(len(tab.rows)):
                per = [len(_wrap(cells[c.key][k], w[c.key])) for c in wrapping]
                lines += max(per) + sum(n - 1 for n, c in zip(per, wrapping) if c.priority == LABEL)
            return lines

        current = height(widths)
        while spare > 0:
            best = None
            for c in wrapping:
                longest = max(len(s) for s in cells[c.key] + [c.header])
                for add in range(1, min(spare, max(longest - widths[c.key], 0)) + 1):
                    trial = dict(widths, **{c.key: widths[c.key] + add})
                    h = height(trial)
                    if h < current:
                        gain = (current - h) / add
                        if best is None or gain > best[0]:
                            best = (gain, c.key, add, h)
                        break
            if best is None:
                break
            _, key, add, current = best
            widths[key] += add
            spare -= add

    def head(c: Column, w: int) -> list[str]:
        return _wrap(c.header, w)

    while spare > 0:  # then headers: take a line off the tallest ones while the room lasts
        height = max(len(head(c, widths[c.key])) for c in shown) if shown else 1
        if height <= 1:
            break
        need = {}
        for c in shown:
            w = widths[c.key]
            if len(head(c, w)) == height:
                while len(head(c, w)) >= height:
                    w += 1
                need[c.key] = w - widths[c.key]
        if sum(need.values()) > spare:
            break
        for k, add in need.items():
            widths[k] += add
        spare -= sum(need.values())
    cols = tuple(shown)
    return Layout(
        columns=cols,
        widths=tuple(widths[c.key] for c in cols),
        headers=tuple(tuple(head(c, widths[c.key])) for c in cols),
        left_out=tuple(sorted(left_out, key=lambda c: index[c.key])),
        extras=tuple(skipped),
        gap=gap,
    )


def _row_lines(tab: Tabular, lay: Layout) -> list[list[list[str]]]:
    """Each row as its cells' lines (a wrapping cell may take several)."""
    rows = []
    for r in tab.rows:
        cells = []
        for c, w in zip(lay.columns, lay.widths):
            text = _text(r.get(c.key), c.digits)
            cells.append(_wrap(text, w) if c.wrap else [text])
        rows.append(cells)
    return rows


def _headers(lay: Layout) -> list[list[str]]:
    """Header lines, bottom-aligned (the unit sits on the last line of every column)."""
    height = max((len(h) for h in lay.headers), default=1)
    return [[""] * (height - len(h)) + list(h) for h in lay.headers]


# How a reader chooses columns, in the caller's words (the CLI gives its flags: cli/flags.COLUMN_HINTS):
# (after "left out to fit N columns: ...; widen the terminal, ", inside "more columns: ... (...)").
COLUMN_HINTS = (
    "choose fewer, or use the csv or json format (every column)",
    "all of them, or a list; csv and json carry every column",
)


def _notes(
    tab: Tabular, lay: Layout, wanted: list[str] | None, width: int | None, hints: tuple[str, str] = COLUMN_HINTS
) -> tuple[list[str], list[str]]:
    """(lines kept under the quiet mode, footer lines) about the columns this layout does not show."""
    keep: list[str] = []
    foot: list[str] = []
    if lay.left_out:
        names = ", ".join(c.key for c in lay.left_out)
        keep.append(f"left out to fit {width} columns: {names}; widen the terminal, {hints[0]}")
    if lay.extras and wanted is None and not tab.quiet:
        foot.append(f"more columns: {', '.join(c.key for c in lay.extras)} ({hints[1]})")
    return keep, foot


def wrap_lines(lines: list[str], width: int | None) -> list[str]:
    """Notes wrap at spaces (continuation lines indented); a word, and so a number, never breaks."""
    if width is None:
        return list(lines)
    out = []
    for line in lines:
        out += textwrap.wrap(
            line, max(width, LONG_WORD), subsequent_indent="  ", break_long_words=True, break_on_hyphens=False
        ) or [""]
    return out


# --- plain text, markdown, rich ------------------------------------------------------------------


def _plain_table(tab: Tabular, lay: Layout) -> list[str]:
    def line(cells):
        parts = [v.rjust(w) if c.align == "right" else v.ljust(w) for v, w, c in zip(cells, lay.widths, lay.columns)]
        return (" " * lay.gap).join(parts).rstrip()

    heads = _headers(lay)
    out = [line([h[k] for h in heads]) for k in range(len(heads[0]) if heads else 0)]
    out.append((" " * lay.gap).join("-" * w for w in lay.widths))
    for cells in _row_lines(tab, lay):
        for k in range(max(len(c) for c in cells)):
            out.append(line([c[k] if k < len(c) else "" for c in cells]))
    return out


def to_plain(
    tab: Tabular,
    width: int | None = PIPE_WIDTH,
    wanted: list[str] | None = None,
    hints: tuple[str, str] = COLUMN_HINTS,
) -> str:
    """Aligned text with no colour and no box drawing: for pipes, files and NO_COLOR terminals."""
    lay = layout(tab, width, wanted, PLAIN_GAP)
    keep, foot = _notes(tab, lay, wanted, width, hints)
    text_width = width or PIPE_WIDTH  # notes wrap at 80 beside a table of chosen columns of any width
    head = wrap_lines(([tab.title] if tab.title else []) + tab.subtitle + tab.essential + keep, text_width)
    out = head + ([""] if head and tab.columns else []) + (_plain_table(tab, lay) if tab.columns else [])
    tail = wrap_lines(tab.footer + foot, text_width)
    if tail:
        out += [""] + tail
    return no_negative_zero("\n".join(out) + "\n")


def _md(text: str) -> str:
    return text.replace("|", "\\|")


def to_markdown(tab: Tabular, wanted: list[str] | None = None) -> str:
    """A document, not a terminal: every column unless the user chose some."""
    cols = [c for c in tab.columns if wanted is None or c.priority == LABEL or c.key in wanted]
    out = [f"**{tab.title}**", ""] if tab.title else []
    out += [f"{s}  " for s in tab.subtitle + tab.essential]
    if tab.subtitle or tab.essential:
        out.append("")
    if cols:
        out.append("| " + " | ".join(_md(c.header) for c in cols) + " |")
        out.append("|" + "|".join("---:" if c.align == "right" else ":---" for c in cols) + "|")
    for r in tab.rows:
        out.append("| " + " | ".join(_md(_text(r.get(c.key), c.digits)) for c in cols) + " |")
    if tab.footer:
        out.append("")
        out += [f"- {f}" for f in tab.footer]
    return no_negative_zero("\n".join(out) + "\n")


def use_rich(stream=None) -> bool:
    stream = stream or sys.stdout
    if os.environ.get("NO_COLOR") or os.environ.get("TERM") == "dumb":
        return False
    return hasattr(stream, "isatty") and stream.isatty()


def terminal_width(stream=None) -> int | None:
    """The width to lay human output out for: the terminal's, or PIPE_WIDTH for a pipe or a file."""
    stream = stream or sys.stdout
    try:
        tty = stream.isatty()
    except (AttributeError, ValueError, OSError):
        tty = False
    if not tty:
        return PIPE_WIDTH
    return shutil.get_terminal_size((PIPE_WIDTH, 24)).columns


def print_rich(
    tabs: list[Tabular],
    wanted: list[str] | None = None,
    width: int | None = None,
    hints: tuple[str, str] = COLUMN_HINTS,
) -> None:
    from rich import box
    from rich.console import Console
    from rich.table import Table
    from rich.text import Text

    console = Console(width=width) if width else Console()
    width = console.width
    for n, tab in enumerate(tabs):  # Text, not str: "[bullet.aero]" is data here, not rich markup
        lay = layout(tab, width, wanted, RICH_GAP)
        keep, foot = _notes(tab, lay, wanted, width, hints)
        t = Table(
            box=box.MINIMAL_HEAVY_HEAD,
            show_edge=False,
            pad_edge=False,
            padding=(0, 1),
            header_style="bold",
            expand=False,
        )
        for c, w, h in zip(lay.columns, lay.widths, _headers(lay)):
            t.add_column(Text("\n".join(h)), justify=c.align, width=w, no_wrap=True)
        for cells in _row_lines(tab, lay):
            t.add_row(*[Text(no_negative_zero("\n".join(c))) for c in cells])
        if n:
            console.print()
        if tab.title:
            for line in wrap_lines([tab.title], width):
                console.print(Text(no_negative_zero(line), style="bold"), no_wrap=True, crop=False)
        for line in wrap_lines(tab.subtitle + tab.essential + keep, width):
            console.print(Text(no_negative_zero(line)), no_wrap=True, crop=False)
        if tab.columns:
            if tab.title or tab.subtitle or tab.essential or keep:
                console.print()
            console.print(t)
        tail = wrap_lines(tab.footer + foot, width)
        if tail:
            console.print()
        for line in tail:
            console.print(Text(no_negative_zero(line)), no_wrap=True, crop=False)


def strip_for_quiet(tabs: list[Tabular]) -> None:
    """Quiet output: data only; a result line (``essential``) stays."""
    for t in tabs:
        t.title, t.subtitle, t.footer, t.quiet = "", [], [], True


def emit(
    tabs: list[Tabular],
    fmt: str,
    json_doc: dict | None = None,
    out=None,
    columns: str | None = None,
    quiet: bool = False,
    hints: tuple[str, str] = COLUMN_HINTS,
) -> str | None:
    """Render ``tabs`` in ``fmt``; JSON uses ``json_doc``. Returns the text, or prints with rich.

    ``columns`` is the reader's choice of columns (None: the default choice); ``out`` a stream the text is
    meant for (default: standard output), which decides the width; ``hints`` how the reader chooses columns
    (``COLUMN_HINTS``), in the caller's words."""
    wanted = resolve_columns(tabs, columns)
    if fmt == "json":
        return to_json(json_doc if json_doc is not None else {"rows": json_rows(tabs[0])})
    if fmt == "csv":  # one table per stream: the main one; the rest are in the JSON
        return to_csv(tabs[0]) if tabs[0].columns else ""
    for t in tabs:  # validate before printing anything
        for r in t.rows:
            for c in t.columns:
                clean(r.get(c.key), c.digits)
    if quiet:
        strip_for_quiet(tabs)
    if fmt == "markdown":
        return "\n".join(to_markdown(t, wanted) for t in tabs)
    stream = out or sys.stdout
    if out is None and use_rich(stream):
        print_rich(tabs, wanted, hints=hints)
        return None
    # chosen columns to a pipe: all of them, whatever the width; else the terminal's width, or 80 for a pipe
    width = None if columns is not None and not _is_tty(stream) else terminal_width(stream)
    return "\n".join(to_plain(t, width, wanted, hints) for t in tabs)


def _is_tty(stream) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False
