"""Everyday CLI polish: --version, completion, colour only on terminals, --quiet, progress, examples in --help."""

import os
import pty
import re
import select
import shlex
import subprocess

import pytest
import typer

from conftest import _command
from coning import __version__, cli

BOX = re.compile("[\u2500-\u257f]")  # box drawing
ESC = "\x1b["


def _env(tmp_path, **extra):
    env = dict(os.environ, XDG_CONFIG_HOME=str(tmp_path / "config"), COLUMNS="200")
    env.pop("NO_COLOR", None)
    env.update(extra)
    return env


def _in_pty(args, env, stream, cwd):
    """Run coning with ``stream`` ("stdout" or "stderr") on a pseudo-terminal; the other one piped.

    Returns (return code, what the terminal got, what the pipe got).
    """
    master, slave = pty.openpty()
    other = open(os.path.join(cwd, "other.txt"), "w+b")
    kw = {"stdout": slave, "stderr": other} if stream == "stdout" else {"stdout": other, "stderr": slave}
    proc = subprocess.Popen(_command() + [str(a) for a in args], stdin=subprocess.DEVNULL, env=env, cwd=cwd, **kw)
    os.close(slave)
    got = b""
    while True:
        ready, _, _ = select.select([master], [], [], 60)
        if not ready:
            proc.kill()
            break
        try:
            chunk = os.read(master, 65536)
        except OSError:  # EIO: the child closed its end
            break
        if not chunk:
            break
        got += chunk
    rc = proc.wait(timeout=60)
    os.close(master)
    other.seek(0)
    piped = other.read()
    other.close()
    return rc, got.decode("utf-8", "replace"), piped.decode("utf-8", "replace")


def test_version(coning):
    for args in (["--version"], ["--version", "table"]):
        p = coning(*args)
        assert p.returncode == 0 and p.stdout == f"coning {__version__}\n" and p.stderr == ""


def test_a_group_alone_shows_its_help_as_it_reads(coning):
    """`coning` or `coning profile` with nothing after it: the group's help, line by line as --help prints it
    (not folded into one error line), on stderr with exit 2, nothing on stdout."""
    for args, commands in (((), ("table", "wez", "chrono")), (("profile",), ("new", "show", "import"))):
        p = coning(*args)
        assert p.returncode == 2 and p.stdout == ""
        lines = p.stderr.splitlines()
        assert lines[0].startswith("Usage: coning") and "Commands:" in lines
        listed = {line.split()[0] for line in lines[lines.index("Commands:") + 1 :] if line.strip()}
        assert set(commands) <= listed


def test_completion_script_and_answers(coning, tmp_path):
    script = coning("--show-completion", "bash")
    assert script.returncode == 0 and "_coning_completion" in script.stdout and "complete " in script.stdout
    env = {"_CONING_COMPLETE": "complete_bash", "COMP_WORDS": "coning ca", "COMP_CWORD": "1"}
    assert coning(env_extra=env).stdout.split() == ["card"]
    env.update(COMP_WORDS="coning profile ", COMP_CWORD="2")
    assert {"list", "validate", "new", "show"} <= set(coning(env_extra=env).stdout.split())
    home = tmp_path / "home"
    home.mkdir()
    p = coning("--install-completion", "bash", env_extra={"HOME": str(home), "SHELL": "/bin/bash"})
    assert p.returncode == 0, p.stderr
    installed = home / ".bash_completions" / "coning.sh"
    assert installed.is_file() and str(installed) in (home / ".bashrc").read_text()


def test_piped_output_is_plain(coning):
    p = coning("table")
    assert p.returncode == 0 and ESC not in p.stdout and not BOX.search(p.stdout)
    assert p.stdout.splitlines()[0].startswith("paper-308-168:")


def test_terminal_gets_rich_and_no_color_turns_it_off(tmp_path):
    rc, tty, _ = _in_pty(["table", "--range", "100,200"], _env(tmp_path), "stdout", tmp_path)
    assert rc == 0 and BOX.search(tty), tty[:300]
    for extra in ({"NO_COLOR": "1"}, {"TERM": "dumb"}):
        rc, tty, _ = _in_pty(["table", "--range", "100,200"], _env(tmp_path, **extra), "stdout", tmp_path)
        assert rc == 0 and ESC not in tty and not BOX.search(tty), (extra, tty[:300])
        assert "range" in tty and " yd " in tty


def test_quiet_leaves_data_only(coning, tmp_path):
    loud = coning("table", "--range", "100,200").stdout
    p = coning("-q", "table", "--range", "100,200")
    assert p.returncode == 0
    assert "degF" in loud and "crosswind jump:" in loud
    assert "degF" not in p.stdout and "crosswind jump:" not in p.stdout and "transonic" not in p.stdout
    assert [line for line in p.stdout.splitlines() if re.match(r"^\s+\d+\s+\d", line)] == [
        line for line in loud.splitlines() if re.match(r"^\s+\d+\s+\d", line)
    ]
    out = tmp_path / "c.html"
    p = coning("--quiet", "card", "--out", out)
    assert p.returncode == 0 and p.stdout == "" and p.stderr == "" and out.is_file()
    p = coning("-q", "profile", "new", "mine", "--from", "paper-308-168")
    assert p.returncode == 0 and p.stdout == "" and p.stderr == ""
    p = coning("-q", "profile", "validate", "mine")
    assert p.returncode == 0 and p.stdout == ""
    loud = coning("card", "--out", tmp_path / "d.html")
    assert loud.stderr == f"wrote {tmp_path / 'd.html'}\n"  # stderr is not a terminal: no progress


def test_quiet_works_after_the_command_too(coning, tmp_path):
    before = coning("-q", "table", "--range", "100,200")
    for args in (["table", "-q", "--range", "100,200"], ["table", "--range", "100,200", "--quiet"]):
        p = coning(*args)
        assert p.returncode == 0 and p.stdout == before.stdout, args
    p = coning("profile", "new", "mine", "--from", "paper-308-168", "-q")
    assert p.returncode == 0 and p.stdout == "" and p.stderr == ""
    p = coning("montecarlo", "--range", "500", "--shots", "100", "--mv-sd", "5", "--seed", "3", "-q")
    assert "hit probability" in p.stdout and "seed 3" in p.stdout  # -q never hides the result or the seed


def test_out_extension_must_agree_with_the_format(coning, tmp_path):
    for args, flag in (
        (["card", "--out", tmp_path / "x.png", "--format", "pdf"], "--out"),
        (["card", "--out", tmp_path / "x.md", "--format", "html"], "--out"),
        (["plot", "--out", tmp_path / "x.jpg"], "--out"),
        (["profile", "new", "x", "--from", "paper-308-168", "--out", tmp_path / "x.json"], "--out"),
        (["simulate", "--plot", tmp_path / "x.pdf"], "--plot"),
        (["simulate", "--csv", tmp_path / "x.json"], "--csv"),
    ):
        p = coning(*args)
        assert (
            p.returncode == 2
            and p.stderr.startswith(f"coning: error: {flag} ")
            and "extension" in p.stderr
            or "a plot is written as" in p.stderr
        ), (args, p.stderr)
        assert p.stderr.count("\n") == 1 and not any(tmp_path.glob("x.*")), args


def test_quiet_drops_the_title(coning):
    lines = coning("-q", "table", "--range", "100,200").stdout.splitlines()
    assert lines[0].startswith("range") and lines[1].lstrip().startswith("yd") and len(lines) == 5


def test_progress_only_on_a_terminal_and_not_quiet(tmp_path):
    pytest.importorskip("matplotlib")
    env = _env(tmp_path, CONING_PROGRESS_DELAY="0")
    rc, tty, piped = _in_pty(["card", "--out", tmp_path / "a.png"], env, "stderr", tmp_path)
    assert rc == 0 and "computing the card" in tty, tty
    assert piped == ""
    rc, tty, _ = _in_pty(["-q", "card", "--out", tmp_path / "b.png"], env, "stderr", tmp_path)
    assert rc == 0 and tty == "", tty
    rc, tty, _ = _in_pty(["plot", "--out", tmp_path / "c.png"], env, "stderr", tmp_path)
    assert rc == 0 and "drawing the plot" in tty
    # the default delay is one second: a quick command shows none
    rc, tty, _ = _in_pty(
        ["card", "--range", "100", "--winds", "10", "--out", tmp_path / "d.md"], _env(tmp_path), "stderr", tmp_path
    )
    assert rc == 0 and "computing" not in tty


def _commands():
    root = typer.main.get_command(cli.full_app())
    out = []

    def walk(group, path):
        for name, cmd in group.commands.items():
            if getattr(cmd, "commands", None):
                out.append(path + [name])
                walk(cmd, path + [name])
            else:
                out.append(path + [name])

    walk(root, [])
    return out


@pytest.mark.parametrize("path", [[]] + _commands(), ids=lambda p: " ".join(p) or "coning")
def test_every_help_shows_an_example(coning, path):
    p = coning(*path, "--help", env_extra={"COLUMNS": "80"})
    assert p.returncode == 0, p.stderr
    examples = re.findall(r"^  Example: (coning .*)$", p.stdout, re.M)
    assert examples, f"`coning {' '.join(path)} --help` has no example:\n{p.stdout}"
    words = shlex.split(examples[0])
    assert words[1 : 1 + len(path)] == path or not path, examples[0]


@pytest.mark.parametrize("path", [["card"], ["plot"], ["profile", "new"], ["profile", "show"]])
def test_field_examples_run(coning, tmp_path, path):
    if path == ["plot"]:
        pytest.importorskip("matplotlib")
    example = re.search(r"^  Example: (coning .*)$", coning(*path, "--help").stdout, re.M).group(1)
    p = coning(*shlex.split(example)[1:])
    assert p.returncode == 0, (example, p.stderr)


def test_terminal_tables_keep_bracketed_key_names(tmp_path):
    """Rich must not read "[bullet.aero]" in a source column as markup and drop it."""
    rc, tty, _ = _in_pty(["stability", "-v"], _env(tmp_path), "stdout", tmp_path)
    assert rc == 0 and BOX.search(tty)
    assert "[bullet.aero]" in tty and "[bullet.inertia]" in tty
