"""Errors a user can cause. The CLI prints them as one line and exits non-zero."""

import traceback


class CoopSAError(Exception):
    """Base class of every error a user can cause (bad spec, map, level, action, plugin, log)."""


class SpecError(CoopSAError):
    """A model spec (TOML file or Python construction) is malformed."""


class PluginError(CoopSAError):
    """A game, operator or arbiter name does not resolve, or the object does not fit."""


def raised_at(exc: BaseException, omit_empty: bool = False) -> str:
    """``ValueError: bad value at FILE:LINE``: an exception's type, message and the line it
    was raised at (the last frame of its traceback), for the one line of a ``PluginError``.
    With ``omit_empty`` an exception without a message gives ``ValueError at FILE:LINE``."""
    frame = traceback.extract_tb(exc.__traceback__)[-1]
    text = str(exc)
    message = f": {text}" if text or not omit_empty else ""
    return f"{type(exc).__name__}{message} at {frame.filename}:{frame.lineno}"


class ParameterError(CoopSAError, ValueError):
    """A solver, game or command parameter is out of range."""


class DisplayError(CoopSAError):
    """A game window was asked for but there is no display (or no pygame) to open it on."""


class SessionAborted(Exception):
    """The person closed the game window or pressed Esc: the episode in flight ends here.

    Not a ``CoopSAError``: quitting is no mistake. The recorder marks the episode aborted
    and ``play`` exits 0 with one line saying so."""
