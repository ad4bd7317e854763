"""Error types for bad input (scenario files, sweep specs, flags) and the CLI's exit codes."""

from __future__ import annotations

__all__ = ["InputError", "EXIT_BAD_INPUT", "EXIT_INTERRUPTED"]

#: Exit code of a command refused for bad input (:class:`InputError`).
EXIT_BAD_INPUT = 2
#: Exit code of a command stopped by Ctrl-C (128 + SIGINT, as shells report it).
EXIT_INTERRUPTED = 130


class InputError(ValueError):
    """Bad input named by its source, the offending key and the reason.

    ``str(err)`` is the one line the CLI prints: ``"<source>: <key>: <reason>"``.

    Parameters
    ----------
    source : str
        Where the input came from: a file path, ``"--a1"`` for a flag, ``"<dict>"``.
    key : str or None
        The key (or flag) that is wrong; ``None`` when the whole input is (malformed TOML,
        missing file).
    reason : str
        Why it is refused, in a few words.
    """

    def __init__(self, source: str, key: str | None, reason: str) -> None:
        self.source = str(source)
        self.key = key
        self.reason = reason
        parts = [self.source] + ([key] if key else []) + [reason]
        super().__init__(": ".join(parts))
