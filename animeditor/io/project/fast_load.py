"""The fast path of project loading: current-format files decoded by msgspec, keys straight into rows.

``json.load`` makes a dict per key (a million keys: a million dicts, then a pass to turn them into
columns). :func:`decode` instead has msgspec decode the file against the shape of a project, with
every curve and rotation-track key decoded straight into a typed row (:class:`KeyRow`,
:class:`QuaternionKeyRow`: the schema's types, names and enums checked in C), so the loader only
gathers columns. Everything else (objects, assets, view) decodes to the same plain values
``json.loads`` gives.

The fast path is all or nothing, and never decides what a file *means*: whenever it does not
apply — msgspec missing, any decode or type error, an older ``format_version`` (migrations work on
plain JSON), an integer literal of 20 digits or more (the standard path names it), a problem found
later — ``load.loads_project`` loads the file again through the standard library's parser, so
every error message and every accepted file is exactly what the standard path gives.

Imports numpy, msgspec (optional) and io.project.migrations only.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from animeditor.core import vocabulary as V
from animeditor.io.project.migrations import FORMAT_VERSION

try:
    import msgspec
except ImportError:  # pragma: no cover - msgspec is a dependency; without it the standard path runs
    msgspec = None  # type: ignore[assignment]

import numpy as np

# Integer literals of more digits are the standard path's OversizedNumber: leave them to it.
MAX_INTEGER_DIGITS = 19


def has_long_integer(data: bytes) -> bool:
    """Whether ``data`` holds a run of more than MAX_INTEGER_DIGITS digits that is an integer
    literal (not a fraction's or an exponent's digits, not a float's integer part); a run inside a
    string counts too, which only sends the file the standard way. Vectorised: one pass of numpy."""
    b = np.frombuffer(data, dtype=np.uint8)
    digit = (b - np.uint8(48)) < 10
    edges = np.flatnonzero(np.diff(digit.view(np.int8), prepend=np.int8(0), append=np.int8(0)))
    starts, ends = edges[0::2], edges[1::2]          # digit runs [start, end)
    for start, end in zip(starts[(ends - starts) > MAX_INTEGER_DIGITS].tolist(),
                          ends[(ends - starts) > MAX_INTEGER_DIGITS].tolist()):
        before = data[start - 1:start] if start else b""
        if before == b"-" and start > 1:
            before = b"-" + data[start - 2:start - 1]
        after = data[end:end + 1]
        if before[-1:] in (b".", b"e", b"E", b"+") or before[1:] in (b"e", b"E") or after in (b".", b"e", b"E"):
            continue
        return True
    return False


class KeyRows(list):
    """A curve's keys as decoded rows (so the loader's key hook knows them from plain dicts)."""

    __slots__ = ()


class QuaternionKeyRows(list):
    """A rotation track's keys as decoded rows."""

    __slots__ = ()


if msgspec is not None:
    _UNSET = msgspec.UNSET
    _Id = Annotated[str, msgspec.Meta(min_length=1)]
    _Interp = Literal[V.INTERPOLATIONS]  # type: ignore[valid-type]
    _Easing = Literal[V.EASINGS]  # type: ignore[valid-type]
    _Handle = Literal[V.HANDLE_TYPES]  # type: ignore[valid-type]
    _QuatInterp = Literal["constant", "slerp", "nlerp", "squad"]

    class KeyRow(msgspec.Struct, forbid_unknown_fields=True, gc=False):
        id: _Id
        t: float
        value: float
        interp: _Interp
        handle_left: tuple[float, float]
        handle_right: tuple[float, float]
        handle_left_type: _Handle
        handle_right_type: _Handle
        easing: _Easing = "auto"
        back: float = V.DEFAULT_BACK
        amplitude: float = V.DEFAULT_AMPLITUDE
        period: float = V.DEFAULT_PERIOD_S

    class QuaternionKeyRow(msgspec.Struct, forbid_unknown_fields=True, gc=False):
        id: _Id
        t: float
        value: tuple[float, float, float, float]
        interp: _QuatInterp

    class _Curve(msgspec.Struct, forbid_unknown_fields=True):
        target: Any = _UNSET
        extrapolation: Any = _UNSET
        auto_smoothing: Any = _UNSET
        mute: Any = _UNSET
        lock: Any = _UNSET
        hide: Any = _UNSET
        keys: list[KeyRow] = _UNSET

    class _Track(msgspec.Struct, forbid_unknown_fields=True):
        target: Any = _UNSET
        shortest_arc: Any = _UNSET
        mute: Any = _UNSET
        lock: Any = _UNSET
        hide: Any = _UNSET
        keys: list[QuaternionKeyRow] = _UNSET

    class _Action(msgspec.Struct, forbid_unknown_fields=True):
        name: Any = _UNSET
        frame_range: Any = _UNSET
        curves: dict[str, _Curve] = _UNSET
        rotation_tracks: dict[str, _Track] = _UNSET

    class _Project(msgspec.Struct, forbid_unknown_fields=True):
        format: Any = _UNSET
        format_version: Any = _UNSET
        fps: Any = _UNSET
        frame_range: Any = _UNSET
        preview_range: Any = _UNSET
        objects: Any = _UNSET
        curves: dict[str, _Curve] = _UNSET
        rotation_tracks: dict[str, _Track] = _UNSET
        actions: dict[str, _Action] = _UNSET
        assets: Any = _UNSET
        view: Any = _UNSET

    _DECODER = msgspec.json.Decoder(_Project)

    def _fields(struct) -> dict:
        out = {}
        for name in struct.__struct_fields__:
            value = getattr(struct, name)
            if value is not _UNSET:
                out[name] = value
        return out

    def _channel(struct, rows_type) -> dict:
        out = _fields(struct)
        if "keys" in out:
            out["keys"] = rows_type(out["keys"])
        return out

    def _channels(mapping, rows_type) -> dict:
        return {cid: _channel(c, rows_type) for cid, c in mapping.items()}


def decode(data: bytes | str) -> dict | None:
    """The project's raw form, keys as row lists, or None when the fast path does not apply."""
    if msgspec is None:
        return None
    if isinstance(data, str):
        data = data.encode("utf-8", "surrogatepass")
    if has_long_integer(data):
        return None
    try:
        project = _DECODER.decode(data)
    except (msgspec.DecodeError, msgspec.ValidationError, RecursionError, ValueError, OverflowError):
        return None
    version = project.format_version
    if isinstance(version, bool) or version != FORMAT_VERSION:
        return None
    raw = _fields(project)
    for name in ("curves", "rotation_tracks"):
        if name in raw:
            raw[name] = _channels(raw[name], KeyRows if name == "curves" else QuaternionKeyRows)
    if "actions" in raw:
        actions = {}
        for aid, action in raw["actions"].items():
            a = _fields(action)
            if "curves" in a:
                a["curves"] = _channels(a["curves"], KeyRows)
            if "rotation_tracks" in a:
                a["rotation_tracks"] = _channels(a["rotation_tracks"], QuaternionKeyRows)
            actions[aid] = a
        raw["actions"] = actions
    return raw


__all__ = ["KeyRows", "QuaternionKeyRows", "decode"]
