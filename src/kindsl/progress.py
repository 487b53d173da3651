"""Progress on a terminal: one updating line on stderr, and nothing when stderr is not one
(pipes, files and tests stay quiet)."""

from __future__ import annotations

import sys


class Progress:
    """Call it with each step's name; `note` prints a line that stays; `done` clears."""

    def __init__(self, enabled: bool = True) -> None:
        self.enabled = enabled and sys.stderr.isatty()
        self.count = 0

    def __call__(self, step: str) -> None:
        if self.enabled:
            self.count += 1
            sys.stderr.write(f"\r\033[K[{self.count}] {step}")
            sys.stderr.flush()

    def note(self, line: str) -> None:
        if self.enabled:
            sys.stderr.write(f"\r\033[K{line}\n")
            sys.stderr.flush()

    def done(self) -> None:
        if self.enabled:
            sys.stderr.write("\r\033[K")
            sys.stderr.flush()
