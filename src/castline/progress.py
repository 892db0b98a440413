"""Progress bars that appear only where they help: on a terminal, for work that lasts.

A bar opens (and tqdm is imported) on the first update at least
:data:`DELAY` seconds after the work began, and only where stderr is a
terminal: a render that finishes sooner, or output into a pipe or a file,
shows nothing and pays nothing (importing tqdm costs about 30 ms, a tenth of
a warm ``castline render``).
"""

import sys
import time

DELAY = 0.5
"""Seconds of work before a bar is shown: shorter work ends before a reader could read it."""


class Progress:
    """A context manager counting work done, shown as a tqdm bar once the work has lasted :data:`DELAY`.

    Parameters
    ----------
    total : int or None
        The count when done (None: unknown).
    unit : str
    unit_scale : bool
        Show large counts with SI prefixes (``1.2M sample``).
    enabled : bool
        False: count nothing, show nothing.
    """

    def __init__(self, total, *, unit, unit_scale=False, enabled=True):
        self.total, self.unit, self.unit_scale = total, unit, unit_scale
        self.enabled = enabled and _terminal(sys.stderr)
        self.count, self.text, self._bar = 0, None, None
        self._start = time.monotonic()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        if self._bar is not None:
            self._bar.close()
        return False

    def update(self, count=1):
        """Count ``count`` more units done."""
        self.count += count
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.update(count)
        elif time.monotonic() - self._start >= DELAY:
            self._open()

    def set_postfix_str(self, text):
        """Say what is happening now (shown after the counts, from the next update)."""
        self.text = text
        if self._bar is not None:
            self._bar.set_postfix_str(text, refresh=False)

    def _open(self):
        from tqdm import tqdm

        self._bar = tqdm(total=self.total, initial=self.count, unit=self.unit, unit_scale=self.unit_scale,
                         postfix=self.text, leave=False, mininterval=0.25, file=sys.stderr)


def _terminal(stream):
    """Whether ``stream`` is a terminal (a replaced stream without ``isatty`` is not)."""
    isatty = getattr(stream, "isatty", None)
    return bool(isatty and isatty())
