"""coning: a ballistic calculator with Boatright's coning-theory corrections."""

__version__ = "0.1.0"
