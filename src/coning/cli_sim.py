"""Commands registered on the main app (filled in by its issue)."""

from __future__ import annotations


def register(app, profile_app) -> None:
    """Add this module's commands to the Typer apps."""
