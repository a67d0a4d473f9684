"""The allocator settings the animeditor command applies (cli.allocator)."""

import ctypes
import ctypes.util
import sys

import pytest

from animeditor.cli.allocator import tune_allocator


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's mallopt")
def test_tune_allocator_applies_once_on_glibc():
    libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
    if not hasattr(libc, "mallopt"):
        pytest.skip("not glibc")
    assert tune_allocator() is True
    assert tune_allocator() is True   # idempotent: the second call changes nothing


def test_the_command_tunes_the_allocator_before_anything(monkeypatch, capsys):
    import importlib

    from animeditor.cli import allocator

    cli_main = importlib.import_module("animeditor.cli.main")

    calls = []
    monkeypatch.setattr(allocator, "tune_allocator", lambda: calls.append(1) or True)
    assert cli_main.main(["check", "no-such-file.animproj"]) == 1
    assert calls == [1]
    assert "no-such-file.animproj" in capsys.readouterr().out   # check lists the problems
