"""The ``coning`` command: parse flags, call the library, render. No physics here.

The app and the entry point. Commands live in one module per family (``core``, ``field``, ``profiles``,
``stats``, ``sim``); a core command named on the command line is added alone (the others not even decorated),
the rest only when the command line needs them, so start-up of ``table`` or ``jump`` does not pay for the card,
Monte Carlo or 6-DoF code.
"""

import contextvars
import os
import sys
from typing import Annotated, Optional

import typer

from .. import __version__
from . import cache as _cache
from .common import command_words, new_session, session

APP_SETTINGS = dict(
    name="coning",
    rich_markup_mode=None,
    add_completion=True,
    no_args_is_help=True,
    context_settings={"help_option_names": ["-h", "--help"]},
    help="Ballistic calculator with Boatright's coning-theory corrections: crosswind jump, spin drift "
    "(ScF) and hyper-stable twist.\n\nExample: coning table --wind 10 --wind-from 9oclock",
)
app = typer.Typer(**APP_SETTINGS)
profile_app = typer.Typer(
    rich_markup_mode=None,
    no_args_is_help=True,
    help="Create, show, validate and list profiles.\n\nExample: coning profile list",
)
app.add_typer(profile_app, name="profile")


def _version(value: bool):
    if value:
        typer.echo(f"coning {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Print the version and exit.")
    ] = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No titles, notes or progress; data only.")] = False,
):
    session().quiet = quiet


from . import core as _core  # noqa: E402  (the core commands: added to the full app first, or one alone)

CORE_COMMANDS = _core.COMMANDS
_REGISTERED: list[str] = []


def full_app() -> typer.Typer:
    """The app with every command: the card, plot, profile, Monte Carlo and 6-DoF commands live in
    their own modules, added here (start-up of the core commands does not pay for them)."""
    if not _REGISTERED:
        from . import (
            batch,
            chrono,
            compare,
            field,
            interop,
            pbr,
            profiles,
            reticle,
            schema,
            sim,
            stats,
            truewind,
            truing,
            wez,
        )

        modules = (field, profiles, stats, sim, interop, pbr, truing, truewind, chrono, wez, reticle, compare)
        for module in (_core, *modules, batch, schema):
            module.register(app, profile_app)
        _REGISTERED.append("all")
    return app


_SINGLE: dict[str, typer.Typer] = {}


def single_app(name: str) -> typer.Typer:
    """The app with one command (or group of commands, ``profile``): what ``coning table ...`` parses with
    (typer builds the click command of each registered command, so the others would only cost time). Shell
    completion is the full app's (``coning --install-completion``; completing a command line also uses the
    full app)."""
    if name not in _SINGLE:
        one = typer.Typer(**{**APP_SETTINGS, "add_completion": False})
        one.callback()(_main)
        if name in CORE_COMMANDS and not _REGISTERED:  # the full app not built: this command alone is decorated
            _core.add(one, name)
        elif name == "batch" and not _REGISTERED:  # a batch's requests add their own commands
            from . import batch

            batch.register(one, profile_app)
        else:
            one.registered_commands = [c for c in app.registered_commands if c.name == name]
            one.registered_groups = [g for g in app.registered_groups if g.name == name]
        _SINGLE[name] = one
    return _SINGLE[name]


def _app_for(args: list[str], every: bool = False) -> typer.Typer:
    """The app a command line parses with: a core command's own; ``coning batch``'s own, and with ``every`` (a
    batch's requests) any command's own, when the line starts with its name (the full click tree of some thirty
    commands was a third of a batch's start-up); else the full app."""
    first = next((a for a in args if not a.startswith("-")), None)
    # a batch's requests are never completed (a shell completing `coning batch` gets its answer before any)
    if not every and any(k.startswith("_CONING_COMPLETE") or k == "_TYPER_COMPLETE_ARGS" for k in os.environ):
        return full_app()
    if first in CORE_COMMANDS:
        return single_app(first)
    if first == "batch" and args[0] == first and not every:  # its requests name the commands they need
        return single_app(first)
    if every and args and args[0] == first and first in _names():
        return single_app(first)
    return full_app()


def _names() -> set[str]:
    """The names of the full app's commands and groups."""
    full_app()
    return {c.name for c in app.registered_commands} | {g.name for g in app.registered_groups}


_COMMANDS: dict[tuple[int, int], object] = {}


def command_of(typer_app: typer.Typer):
    """The click command of the app as registered now, built once per process (``coning batch`` runs many)."""
    key = (id(typer_app), len(_REGISTERED))
    if key not in _COMMANDS:
        cmd = typer.main.get_command(typer_app)
        _quiet_everywhere(cmd)
        _once_everywhere(cmd)
        _COMMANDS[key] = cmd
    return _COMMANDS[key]


# --- entry point ------------------------------------------------------------------------------


class _Closed:
    """Standard output when it was closed (``coning table >&-``): writing to it is an I/O failure, reported
    on stderr; a command that writes only to files still works."""

    encoding = "utf-8"

    def write(self, text: str) -> int:
        from ..errors import IOFailure

        raise IOFailure("cannot write to standard output: it is closed")

    def flush(self) -> None:
        pass

    def isatty(self) -> bool:
        return False


class _Sink(_Closed):
    """Standard error when it was closed: messages go nowhere, the exit code still tells."""

    def write(self, text: str) -> int:
        return len(text)


def _guard_streams() -> None:
    if sys.stdout is None:
        sys.stdout = _Closed()
    if sys.stderr is None:
        sys.stderr = _Sink()


def _silence_stdout() -> None:
    """After a broken pipe or a full disk, point standard output at /dev/null so that Python's own flush at
    exit finds nothing to complain about (the data is lost either way)."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, ValueError, OSError):
        return
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, fd)
        os.close(devnull)
    except OSError:
        pass


def _io_message(exc: OSError) -> str:
    """An OS error in the user's words: the file and the system's reason, no Python exception text."""
    reason = exc.strerror or "input/output error"
    if exc.filename:
        return f"{exc.filename}: {reason}"
    return f"cannot write to standard output: {reason}"


def main(argv: Optional[list[str]] = None) -> int:
    """Run one command line; returns the exit code (0, 2 for bad input, 1 for an I/O failure, 130 when
    interrupted). A broken pipe (``coning table | head -1``) ends quietly with 0."""
    args = sys.argv[1:] if argv is None else argv
    new_session()
    _cache.install()
    _guard_streams()
    try:
        code = _run(args)
        sys.stdout.flush()
        return code
    except BrokenPipeError:
        _silence_stdout()
        return 0
    except OSError as exc:  # standard output failed (a full disk): no traceback, exit 1
        _silence_stdout()
        session().failure = ("io", _io_message(exc), 1)
        return _fail(_io_message(exc), 1)


def _run(args: list[str]) -> int:
    from ..errors import ConingError, IOFailure

    try:
        cmd = command_of(_app_for(args, every=PARSED.get() is not None))
        session().command = ".".join(command_words(args, cmd))
        rv = _main_of(cmd, args)
        return rv if isinstance(rv, int) else 0
    except typer.Exit as exc:
        return exc.exit_code
    except (typer.TyperException, ConingError) as exc:
        if type(exc).__name__ == "NoArgsIsHelpError":  # `coning` or `coning profile` alone: the help, as it reads
            session().failure = ("usage", " ".join(exc.format_message().split()), 2)
            sys.stderr.write(exc.format_message().rstrip("\n") + "\n")
            return 2
        code, message, exit_code = failure(exc)
        session().failure = (code, message, exit_code)
        if isinstance(exc, IOFailure):
            _silence_stdout()
        return _fail(message, exit_code)
    except typer.Abort:
        sys.stderr.write("coning: aborted\n")
        return 130
    except RecursionError:  # a hostile input (TOML arrays nested 1000 deep) read by a recursive parser
        message = "an input is nested too deeply to read (arrays or tables hundreds of levels deep)"
        session().failure = ("input", message, 2)
        return _fail(message, 2)


# ``coning batch``: each command line parsed before in this process -> (the app's own parameters, the command,
# its parameters), as click parsed and converted them; a request seen again calls the command with them.
PARSED: contextvars.ContextVar[list | None] = contextvars.ContextVar("coning_parsed", default=None)
_PARSED: dict[tuple, tuple] = {}
PARSED_SIZE = 1024  # command lines remembered (the oldest goes first)


def _main_of(cmd, args: list[str]):
    """``cmd.main`` on ``args``; inside ``coning batch`` (``PARSED`` set) a command line parsed before is not
    parsed again (a request's click parse and contexts were a fifth of it): the app's callback and the command's
    are called with the values click gave them, as click calls them, and its exceptions become what click's
    ``main`` makes of them. Only a parse that ran no callback of an option given is remembered (``-q``,
    ``--help``, ``--sg``: they are parsed every time); the callbacks of the options not given do nothing with
    their defaults (tests/test_commands.py)."""
    record = PARSED.get()
    if record is None:
        return cmd.main(args=args, prog_name="coning", standalone_mode=False)
    key = (cmd, tuple(args))
    hit = _PARSED.get(key)
    if hit is not None:
        return _invoke_parsed(cmd, *hit)
    planned = _planned(cmd, args)
    if planned is not None:
        return _invoke_parsed(cmd, *planned)
    record.clear()
    try:
        return cmd.main(args=args, prog_name="coning", standalone_mode=False)
    finally:
        if len(record) == 1:  # the command's parse succeeded (whatever the command did then)
            root_params, command, params, plan = record[0]
            _remember(_PARSED, key, (root_params, command, params))
            if plan is not None and args[:1] == [command.name]:
                _OPTIONS[command] = plan[0]
                _remember(_PLANS, (cmd, command.name, plan[1]), (root_params, command, plan[2], plan[3]))
        record.clear()


def _remember(table: dict, key, value) -> None:
    if len(table) >= PARSED_SIZE:
        table.pop(next(iter(table)))
    table[key] = value


# A request's shape: its tokens after the command's name, an option's name as it is and any other word (a value,
# the profile) as "". Requests of one shape parse alike in all but the words, when every word is a string taken
# as it is (click's STRING): (the app, the command's name, the shape) -> (the app's parameters, the command,
# where each word goes, the other parameters' values).
_PLANS: dict[tuple, tuple] = {}
_OPTIONS: dict = {}  # command -> its option names (those of the options given a callback too)


def _shape(tokens, options) -> tuple | None:
    shape = []
    for token in tokens:
        if token in options:
            shape.append(token)
        elif token[:1] == "-":  # -5, --range=300, -r300, --, -: click's own parse
            return None
        else:
            shape.append("")
    return tuple(shape)


def _planned(cmd, args: list[str]):
    """(the app's parameters, the command, its parameters) for ``args`` from the plan of its shape, if one was
    made; else None (click parses it)."""
    command = getattr(cmd, "commands", {}).get(args[0]) if args else None
    options = _OPTIONS.get(command)
    if options is None:
        return None
    shape = _shape(args[1:], options)
    plan = _PLANS.get((cmd, args[0], shape)) if shape is not None else None
    if plan is None:
        return None
    root_params, command, slots, base = plan
    return root_params, command, _fill(base, slots, args[1:])


def _fill(base: dict, slots, tokens) -> dict:
    params = dict(base)
    for at, name, multiple in slots:
        params[name] = params[name] + (tokens[at],) if multiple else tokens[at]
    return params


def _plan(command, ctx, tokens: list[str]):
    """How ``tokens`` (a command's own, as given) became ``ctx.params``, as (its option names, the shape, the
    slots: (token index, parameter, multiple), the values of the parameters no word sets); None unless every
    word is a string option's value or a string argument, every option given has no callback, and the plan
    gives back click's values for ``tokens`` themselves."""
    options = {}
    arguments = []
    for param in command.get_params(ctx):
        if param.param_type_name == "argument":
            arguments.append(param)
        for name in (*param.opts, *getattr(param, "secondary_opts", ())):
            if param.param_type_name == "option":
                options[name] = param
    shape = _shape(tokens, options)
    if shape is None:
        return None

    def plain(param) -> bool:
        return param.nargs == 1 and type(param.type).__name__ == "StringParamType" and param.callback is None

    slots = []
    positional = iter(arguments)
    at = 0
    while at < len(tokens):
        token = tokens[at]
        if token in options:
            param = options[token]
            if param.callback is not None:
                return None
            if param.is_flag:
                at += 1
                continue
            if not plain(param) or at + 1 >= len(tokens) or shape[at + 1] != "":
                return None
            slots.append((at + 1, param.name, bool(param.multiple)))
            at += 2
        else:
            param = next(positional, None)
            if param is None or not plain(param):
                return None
            slots.append((at, param.name, False))
            at += 1
    base = dict(ctx.params)
    for _, name, multiple in slots:
        base[name] = () if multiple else None
    if _fill(base, slots, tokens) != ctx.params:
        return None
    return options, shape, tuple(slots), base


def _invoke_parsed(group, root_params: dict, command, params: dict):
    """What click's ``main`` and the group's ``invoke`` do with a parsed command line, without the parse:
    the group's callback, then the command's; an ``Exit`` is its exit code, Ctrl-C exit 130, end of input an
    abort (typer's ``_main``, standalone mode off)."""
    try:
        try:
            if group.callback is not None:
                group.callback(**root_params)
            return command.callback(**params)
        except EOFError as e:
            sys.stderr.write("\n")
            raise typer.Abort() from e
        except KeyboardInterrupt as e:
            raise typer.Exit(130) from e
    except typer.Exit as e:
        return e.exit_code


def failure(exc: Exception) -> tuple[str, str, int]:
    """(code, one-line message, exit status) of an error the user is told about (docs/json.md)."""
    from ..errors import ConingError, RangeNotReached

    if isinstance(exc, RangeNotReached):
        return exc.code, _not_reached(exc), exc.exit_code
    if isinstance(exc, ConingError):
        from .flags import message

        return exc.code, message(exc), exc.exit_code
    ctx = getattr(exc, "ctx", None)  # a usage error found by the parser
    hint = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
    return "usage", exc.format_message() + hint, 2


def _quiet_everywhere(group) -> None:
    """Give every command ``-q/--quiet`` too, so that it works after the command as well as before it."""
    from typer.core import TyperOption

    from .common import QUIET_HELP, set_quiet

    for sub in getattr(group, "commands", {}).values():
        _quiet_everywhere(sub)
        if not getattr(sub, "commands", None) and not any("--quiet" in p.opts for p in sub.params):
            sub.params.append(
                TyperOption(
                    param_decls=["--quiet", "-q"],
                    is_flag=True,
                    default=False,
                    expose_value=False,
                    is_eager=True,
                    callback=set_quiet,
                    help=QUIET_HELP,
                )
            )


REPEATABLE = ("quiet", "help")  # flags that say the same thing however often they are given


def _once_everywhere(group) -> None:
    """A single-valued option given twice is a usage error naming it (click would let the last one win
    silently: ``--range 100 --range 300``, ``--jump --no-jump``); options declared ``multiple`` (``--at``,
    ``--set``, ``--wind-zone``) repeat as documented. Every command's option parser is built once and
    reused (``coning batch`` parses many command lines)."""
    if not getattr(group, "_once", False):
        group.make_parser = _reused_parser(group.make_parser, None)
        group._once = True
    for sub in getattr(group, "commands", {}).values():
        if getattr(sub, "commands", None):
            _once_everywhere(sub)
        elif not getattr(sub, "_once", False):
            sub.make_parser = _reused_parser(sub.make_parser, _refuse_repeats)
            sub.parse_args = _defaults_kept(sub)
            sub._once = True


def _reused_parser(make_parser, check):
    """``make_parser`` built once per parsing setting and pointed at each new context (the parser keeps no
    state between parses: each parse has its own). ``check(ctx, order)`` runs on the options in the order
    given, after the parse and before any value is converted, as the first thing the command sees."""
    parsers: dict = {}

    def make(ctx):
        key = (ctx.allow_interspersed_args, ctx.ignore_unknown_options, ctx.token_normalize_func)
        parser = parsers.get(key)
        if parser is None:
            parser = parsers[key] = make_parser(ctx)
            if check is not None:
                parse = parser.parse_args

                def parse_checked(args):
                    opts, rest, order = parse(args=args)
                    if not parser.ctx.resilient_parsing:
                        check(parser.ctx, order)
                    return opts, rest, order

                parser.parse_args = parse_checked
        parser.ctx = ctx
        return parser

    return make


def _fixed(value) -> bool:
    return (
        value is None
        or type(value) in (str, bool, int, float)
        or (type(value) is tuple and all(_fixed(v) for v in value))
    )


def _defaults_kept(command):
    """click's ``Command.parse_args`` for ``command``, with the value of an option not given taken from the
    first parse that processed it (``coning batch``: a request names a few of a command's 40-odd options;
    converting every default again was a sixth of a request). Only an option whose default is all there is
    to it is kept: no callback, environment variable, prompt or callable default, and an immutable value;
    completion and a context with a default map parse as click does. The options given, and the others, are
    processed by click in click's order; the command's parameters are listed once per set of help names."""
    original = command.parse_args
    kept: dict[str, object] = {}
    listed: dict[tuple, list] = {}

    def keepable(param) -> bool:
        return (
            param.expose_value
            and param.callback is None
            and param.envvar is None
            and getattr(param, "prompt", None) is None
            and not param.required
            and not callable(param.default)
        )

    def parse_args(ctx, args):
        given = list(args)  # click's parser consumes the list it parses
        if ctx.resilient_parsing or ctx.default_map is not None or ctx.auto_envvar_prefix is not None:
            return original(ctx, args)
        if not args and command.no_args_is_help:
            return original(ctx, args)
        default = sys.modules[type(ctx).__module__].ParameterSource.DEFAULT  # click's own (typer vendors it)
        names = tuple(ctx.help_option_names)
        params = listed.get(names)
        if params is None:
            params = listed[names] = command.get_params(ctx)
        parser = command.make_parser(ctx)
        opts, args, order = parser.parse_args(args=args)
        first: dict[int, int] = {}
        for i, param in enumerate(order):
            first.setdefault(id(param), i)
        inf = float("inf")
        todo = sorted(
            (p for p in params if p.name not in kept or id(p) in first),
            key=lambda p: (not p.is_eager, first.get(id(p), inf)),
        )
        processed = set()
        for param in todo:
            name = param.name
            _, args = param.handle_parse_result(ctx, opts, args)
            processed.add(name)
            if (
                id(param) not in first
                and ctx.get_parameter_source(name) is default
                and keepable(param)
                and _fixed(ctx.params.get(name))
            ):
                kept[name] = ctx.params[name]
        if args and not ctx.allow_extra_args:  # an error: click's own parse says it, in its words
            return original(ctx, given)
        for name, value in kept.items():
            if name not in processed:
                ctx.set_parameter_source(name, default)
                ctx.params[name] = value
        ctx.args = args
        ctx._opt_prefixes.update(parser._opt_prefixes)
        record = PARSED.get()
        if record is not None:
            _record_parse(record, ctx, command, order, default, given)
        return args

    return parse_args


def _record_parse(record: list, ctx, command, order, default, tokens: list[str]) -> None:
    """Note a command's parse for ``_main_of``: a command of the app itself, the app given none of its own
    options, no option given that has a callback, no value read from the environment, every value immutable;
    with the plan of its shape when it has one."""
    root = ctx.parent
    if root is None or root.parent is not None or ctx.args:
        return
    if any(root.get_parameter_source(n) is not default for n in root.params):
        return
    if any(getattr(p, "callback", None) is not None for p in order):
        return
    if any(getattr(p, "envvar", None) for p in command.params) or not all(map(_fixed, ctx.params.values())):
        return
    if not all(map(_fixed, root.params.values())):
        return
    record.append((dict(root.params), command, dict(ctx.params), _plan(command, ctx, tokens)))


def _refuse_repeats(ctx, order) -> None:
    seen: set[str] = set()
    for param in order:
        if (
            getattr(param, "param_type_name", None) != "option"  # typer's options are its own click's
            or getattr(param, "multiple", False)
            or getattr(param, "count", False)
            or param.name in REPEATABLE
        ):
            continue
        if param.name in seen:
            names = "/".join(param.opts + param.secondary_opts)
            ctx.fail(f"{names} is given more than once; it takes one value (give it once)")
        seen.add(param.name)


def _not_reached(exc) -> str:
    from .common import output_units

    out = output_units(session().system)
    unit = out.unit("range")
    last = (
        f"the last requested range reached is {out('range', exc.last_reached):.0f} {unit}"
        if exc.last_reached is not None
        else "no requested range is reached"
    )
    return (
        f"range {out('range', exc.requested):.0f} {unit} is not reached: the bullet slows below the "
        f"solver's minimum velocity at about {out('range', exc.stopped_at):.0f} {unit}; {last}"
    )


def _fail(message: str, code: int = 2) -> int:
    """One line on stderr (a message never spans lines); returns the exit code."""
    line = " ".join(message.split())
    try:
        sys.stderr.write(f"coning: error: {line}\n")
        sys.stderr.flush()
    except OSError:
        pass
    return code


if __name__ == "__main__":
    raise SystemExit(main())
