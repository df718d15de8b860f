"""The README documents what the program really does."""

import re
from pathlib import Path

README = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")


def test_setup_commands_come_first():
    head = README.split("## What it does")[0]
    assert "make run" in head and "make test" in head


def test_documented_help_is_current(coning):
    block = re.search(r"<!-- help:table -->\n```text\n(.*?)```\n<!-- /help:table -->", README, re.S)
    assert block, "README lacks the help:table block"
    real = coning("table", "--help", env_extra={"COLUMNS": "100"})
    assert real.returncode == 0
    assert block.group(1) == real.stdout, "README's `coning table --help` is stale: regenerate it"
