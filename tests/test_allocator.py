"""The console script keeps freed arrays in malloc's heap (glibc), and says when it cannot."""

import ctypes
import platform

import pytest

from castline import allocator, cli


@pytest.mark.skipif(platform.libc_ver()[0] != "glibc", reason="mallopt is glibc's")
def test_01_glibc_takes_the_settings():
    assert allocator.keep_freed_memory() is True


def test_02_a_c_library_without_mallopt_changes_nothing(monkeypatch):
    monkeypatch.setattr(ctypes, "CDLL", lambda name: object())
    assert allocator.keep_freed_memory() is False


def test_03_the_console_script_sets_it_before_a_command_runs(monkeypatch):
    order = []
    monkeypatch.setattr(cli, "keep_freed_memory", lambda: order.append("allocator"))
    monkeypatch.setattr(cli, "_scenes", lambda args: order.append("command"))
    assert cli.main(["scenes"]) == 0
    assert order == ["allocator", "command"]
