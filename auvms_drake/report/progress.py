"""A one-line progress report for batches: runs done, failed, and the time left.

On a terminal the line is redrawn in place; otherwise (CI logs, files) a line is printed
at every 10 % of the batch or every 30 s, whichever comes first. Written to stderr so
stdout stays the command's result.
"""

from __future__ import annotations

import sys
import time


def _clock(seconds: float) -> str:
    seconds = int(round(seconds))
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    def __init__(self, label: str, total: int, already: int = 0, failed: int = 0, enabled: bool = True, stream=None):
        self.label, self.total = label, total
        self.done, self.failed = already, failed
        self._already = already
        self._start = time.monotonic()
        self._last_print = -1e9
        self._last_fraction = -1.0
        self.stream = stream or sys.stderr
        self.enabled = enabled and total > 0
        self._tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        if self.enabled and already:
            self._print(force=True)

    def line(self) -> str:
        elapsed = time.monotonic() - self._start
        ran = self.done - self._already
        left = self.total - self.done
        eta = f", ~{_clock(elapsed / ran * left)} left" if ran and left else ""
        width = 24
        filled = int(width * self.done / self.total)
        bar = "#" * filled + "." * (width - filled)
        return f"{self.label} [{bar}] {self.done}/{self.total} runs, {self.failed} failed, {_clock(elapsed)} elapsed{eta}"

    def _print(self, force=False):
        now = time.monotonic()
        fraction = self.done / self.total
        if self._tty:
            self.stream.write("\r" + self.line())
            self.stream.flush()
        elif force or fraction - self._last_fraction >= 0.1 or now - self._last_print >= 30 or self.done == self.total:
            self.stream.write(self.line() + "\n")
            self.stream.flush()
            self._last_print, self._last_fraction = now, fraction

    def update(self, ok: bool):
        self.done += 1
        self.failed += 0 if ok else 1
        if self.enabled:
            self._print()

    def close(self):
        if self.enabled and self._tty:
            self.stream.write("\n")
            self.stream.flush()
