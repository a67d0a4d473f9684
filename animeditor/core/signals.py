"""Signals for the model: ``Signal(*types)`` class attributes, ``connect`` / ``disconnect`` / ``emit``.

The design names psygnal for this; its import (through ``importlib.metadata``) cost ~37 ms of the
editor's start-up, more than the rest of the model together, and the model uses only this much of
it, with psygnal's semantics kept:

* bound methods (Python ones, and methods of Qt objects) are held weakly: connecting never keeps a
  widget alive, and a receiver that is gone is dropped silently; plain functions and lambdas are
  held strongly;
* a slot may take fewer arguments than the signal carries: it gets the first ones;
* slots run in connection order; one disconnected while the signal is being emitted (by an earlier
  slot) is not called any more; an exception in a slot propagates from ``emit``.
"""

from __future__ import annotations

import inspect
import threading
import weakref
from typing import Any, Callable


def _max_args(slot: Callable) -> int | None:
    """How many positional arguments ``slot`` takes (None: any number, or it cannot be told)."""
    try:
        parameters = inspect.signature(slot).parameters.values()
    except (TypeError, ValueError):  # builtins without a signature: give them everything
        return None
    count = 0
    for p in parameters:
        if p.kind is p.VAR_POSITIONAL:
            return None
        if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD):
            count += 1
    return count


class _Slot:
    """One connection: the callable (weakly for bound methods) and how many arguments it takes."""

    __slots__ = ("_strong", "_method", "_owner", "_name", "nargs", "connected")

    def __init__(self, slot: Callable) -> None:
        self._strong = self._method = self._owner = self._name = None
        owner = getattr(slot, "__self__", None)
        if inspect.ismethod(slot):
            self._method = weakref.WeakMethod(slot)
        elif owner is not None and not inspect.ismodule(owner) and hasattr(slot, "__name__"):
            try:  # a method of an extension type (a Qt widget's ``update``): the object weakly
                self._owner = weakref.ref(owner)
                self._name = slot.__name__
            except TypeError:
                self._strong = slot
        else:
            self._strong = slot
        self.nargs = _max_args(slot)
        self.connected = True

    def resolve(self) -> Callable | None:
        if self._strong is not None:
            return self._strong
        if self._method is not None:
            return self._method()
        owner = self._owner()
        return None if owner is None else getattr(owner, self._name, None)

    def matches(self, slot: Callable) -> bool:
        if self._owner is not None:
            return self._owner() is getattr(slot, "__self__", None) and self._name == getattr(slot, "__name__", None)
        return self.resolve() == slot


class SignalInstance:
    """A signal bound to one object."""

    __slots__ = ("name", "types", "_slots", "_lock", "__weakref__")

    def __init__(self, name: str, types: tuple) -> None:
        self.name = name
        self.types = types
        self._slots: list[_Slot] = []
        self._lock = threading.Lock()

    def connect(self, slot: Callable) -> Callable:
        """Call ``slot`` on every emission (returns it, so this works as a decorator)."""
        if not callable(slot):
            raise TypeError(f"{self.name}: cannot connect {slot!r}, it is not callable")
        entry = _Slot(slot)
        with self._lock:
            self._slots.append(entry)
        return slot

    def disconnect(self, slot: Callable | None = None) -> None:
        """Disconnect ``slot`` (every connection of it), or everything when None; not an error when
        it is not connected."""
        with self._lock:
            keep = []
            for entry in self._slots:
                if slot is None or entry.matches(slot):
                    entry.connected = False
                else:
                    keep.append(entry)
            self._slots = keep

    def emit(self, *args: Any) -> None:
        """Call the connected slots with ``args`` (each with as many as it takes)."""
        dead = False
        for entry in tuple(self._slots):
            if not entry.connected:
                continue
            slot = entry.resolve()
            if slot is None:
                dead = True
                continue
            slot(*(args if entry.nargs is None else args[:entry.nargs]))
        if dead:
            with self._lock:
                self._slots = [e for e in self._slots if e.resolve() is not None]

    def __len__(self) -> int:
        return len(self._slots)

    def __repr__(self) -> str:
        return f"<SignalInstance {self.name}{self.types} with {len(self._slots)} slots>"


class Signal:
    """A class attribute declaring a signal; on an instance it is that instance's ``SignalInstance``."""

    def __init__(self, *types: type) -> None:
        self.types = types
        self.name = "signal"

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name

    def __get__(self, instance: Any, owner: type | None = None):
        if instance is None:
            return self
        bound = instance.__dict__.get(self.name)
        if bound is None:  # setdefault: two threads asking at once still share one instance
            bound = instance.__dict__.setdefault(self.name, SignalInstance(self.name, self.types))
        return bound


__all__ = ["Signal", "SignalInstance"]
