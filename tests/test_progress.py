"""The progress bar shows on a terminal once work has lasted, and costs nothing otherwise."""

import io
import sys

import pytest

from castline import progress
from castline.progress import DELAY, Progress


class Terminal(io.StringIO):
    def isatty(self):
        return True


@pytest.fixture
def clock(monkeypatch):
    now = [100.0]
    monkeypatch.setattr(progress.time, "monotonic", lambda: now[0])
    return now


def test_01_output_into_a_pipe_shows_nothing_and_never_imports_tqdm(monkeypatch, clock):
    monkeypatch.setattr(sys, "stderr", io.StringIO())
    monkeypatch.delitem(sys.modules, "tqdm", raising=False)
    with Progress(10, unit="sample") as bar:
        clock[0] += 10 * DELAY
        bar.update(5)
    assert bar._bar is None and "tqdm" not in sys.modules and sys.stderr.getvalue() == ""


def test_02_a_terminal_sees_no_bar_before_the_delay_and_then_the_count_so_far(monkeypatch, clock):
    monkeypatch.setattr(sys, "stderr", Terminal())
    with Progress(100, unit="sample") as bar:
        bar.set_postfix_str("first step")  # said before the bar opens: shown when it does
        bar.update(30)
        clock[0] += 0.9 * DELAY
        bar.update(10)
        assert bar._bar is None and sys.stderr.getvalue() == ""
        clock[0] += 0.2 * DELAY
        bar.update(20)  # the bar opens holding every unit counted: 60 of 100
        assert bar._bar is not None and bar._bar.n == 60 and "first step" in sys.stderr.getvalue()
        bar.set_postfix_str("third step")
        bar.update(1)
        assert bar._bar.n == 61 and bar._bar.postfix == "third step"
    assert "60/100" in sys.stderr.getvalue()


def test_03_disabled_counts_but_never_shows(monkeypatch, clock):
    monkeypatch.setattr(sys, "stderr", Terminal())
    with Progress(None, unit="render", enabled=False) as bar:
        clock[0] += 10 * DELAY
        bar.update(3)
    assert bar.count == 3 and bar._bar is None and sys.stderr.getvalue() == ""
