"""Reading a BVH file: the ``HIERARCHY`` as joints, the ``MOTION`` block as one (frames, channels) array.

:func:`read_bvh` checks the whole file before anything uses it and raises :class:`BvhFormatError`
naming the file and line of the first problem (missing or extra braces, an ``OFFSET`` without three
numbers, a ``CHANNELS`` count that does not match the names after it, an unknown channel name, a
channel named twice in a joint, a ``Frames:`` count the motion lines do not hold, a motion line
with the wrong number of values, a value that is not a finite number). The motion block is parsed
in one pass by numpy's C text reader (``np.loadtxt`` over the whole block, which also refuses lines
of different lengths), not line by line in Python; only a block that fails to read as exactly
``Frames`` lines of the hierarchy's channel count of finite numbers is looked at line by line, to say
where.
"""

from __future__ import annotations

import io
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

CHANNEL_NAMES: tuple[str, ...] = ("Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation")
_CHANNEL_OF = {name.lower(): name for name in CHANNEL_NAMES}
_BAD_NAME = re.compile(r"[/\[\]]")
MAX_JOINTS = 10_000
MAX_FRAMES = 10_000_000
MAX_VALUE = 1e9      # offsets, positions and angles past this are refused (a project holds at most 1e12)


class BvhFormatError(ValueError):
    """A BVH file that cannot be read; the message names the file and line."""


@dataclass(frozen=True, slots=True)
class BvhJoint:
    """One ``ROOT`` or ``JOINT``: its offset from the parent's head, its channels (names as in
    :data:`CHANNEL_NAMES`, in file order), the columns of the motion block they fill, and the end
    site's offset (None without one)."""

    name: str
    parent: int | None
    offset: tuple[float, float, float]
    channels: tuple[str, ...]
    columns: tuple[int, ...]
    end_site: tuple[float, float, float] | None
    line: int

    @property
    def rotation_channels(self) -> tuple[str, ...]:
        return tuple(c for c in self.channels if c.endswith("rotation"))

    @property
    def position_channels(self) -> tuple[str, ...]:
        return tuple(c for c in self.channels if c.endswith("position"))

    def column(self, channel: str) -> int | None:
        return self.columns[self.channels.index(channel)] if channel in self.channels else None


@dataclass(frozen=True, slots=True, eq=False)
class BvhFile:
    """A whole file: joints (parents before children, file order), the frame time in seconds and
    the motion values (frames, channels), in the file's units and degrees."""

    joints: tuple[BvhJoint, ...]
    frame_time_s: float
    motion: np.ndarray
    source: str = ""
    children: dict[int, list[int]] = field(default_factory=dict)

    @property
    def frame_count(self) -> int:
        return int(self.motion.shape[0])

    @property
    def channel_count(self) -> int:
        return int(self.motion.shape[1])


class _Tokens:
    """Whitespace-separated tokens of the hierarchy with their line numbers (braces split off)."""

    def __init__(self, lines: list[str], where: str) -> None:
        self.items: list[tuple[str, int]] = []
        for number, line in enumerate(lines, start=1):
            for tok in re.findall(r"[{}]|[^\s{}]+", line):
                self.items.append((tok, number))
        self.i = 0
        self.where = where

    def error(self, text: str, line: int | None = None) -> BvhFormatError:
        if line is None:
            line = self.items[min(self.i, len(self.items) - 1)][1] if self.items else 1
        return BvhFormatError(f"{self.where}:{line}: {text}")

    def peek(self) -> tuple[str, int] | None:
        return self.items[self.i] if self.i < len(self.items) else None

    def take(self, what: str) -> tuple[str, int]:
        if self.i >= len(self.items):
            last = self.items[-1][1] if self.items else 1
            raise BvhFormatError(f"{self.where}:{last}: the file ends where {what} was expected")
        tok = self.items[self.i]
        self.i += 1
        return tok

    def expect(self, word: str) -> int:
        tok, line = self.take(f"'{word}'")
        if tok.lower() != word.lower():
            raise self.error(f"expected '{word}'; found {tok!r}", line)
        return line

    def numbers(self, count: int, what: str) -> tuple[float, ...]:
        out = []
        first_line = self.peek()[1] if self.peek() else None
        for _ in range(count):
            tok, line = self.take(f"{count} numbers after {what}")
            if first_line is not None and line != first_line:
                raise self.error(f"{what} expects {count} numbers on its line; found {len(out)}", first_line)
            try:
                value = float(tok)
            except ValueError:
                raise self.error(f"{what} expects {count} numbers; found {tok!r}", line) from None
            if not abs(value) <= MAX_VALUE:
                raise self.error(f"{what}: {tok!r} is not a finite number of magnitude at most {MAX_VALUE:g}", line)
            out.append(value)
        return tuple(out)


def _decode(data: bytes, where: str) -> str:
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        return data.decode("latin-1")


def read_bvh(path: str | Path) -> BvhFile:
    """Read and check a whole BVH file (see the module docstring); raises :class:`BvhFormatError`."""
    path = Path(path)
    where = str(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise BvhFormatError(f"{where}: cannot read ({exc.strerror or exc})") from None
    return parse_bvh(data, where)


def parse_bvh(data: bytes | str, where: str = "<bvh>") -> BvhFile:
    """Parse BVH text (bytes or str); ``where`` names it in errors."""
    text = _decode(data, where) if isinstance(data, (bytes, bytearray)) else data
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    m = re.search(r"^[ \t]*MOTION[ \t]*$", text, flags=re.MULTILINE | re.IGNORECASE)
    if m is None:
        head_lines = text.split("\n")
        motion_line = None
    else:
        head_lines = text[:m.start()].split("\n")
        motion_line = len(head_lines)
    tokens = _Tokens(head_lines, where)
    joints: list[dict] = []
    _hierarchy(tokens, joints)
    if motion_line is None:
        last = tokens.items[-1][1] if tokens.items else 1
        raise BvhFormatError(f"{where}:{last}: no MOTION section after the hierarchy")
    # MOTION header: "Frames: N" and "Frame Time: dt" on the next non-empty lines
    rest = text[m.end():]
    header, body_offset, body_line = _motion_header(rest, motion_line, where)
    frames, frame_time = header
    body = rest[body_offset:]
    width = sum(len(j["channels"]) for j in joints)
    motion = _motion(body, body_line, frames, width, where)
    out = []
    column = 0
    for j in joints:
        n = len(j["channels"])
        out.append(BvhJoint(j["name"], j["parent"], j["offset"], tuple(j["channels"]),
                            tuple(range(column, column + n)), j["end_site"], j["line"]))
        column += n
    children: dict[int, list[int]] = {}
    for i, j in enumerate(out):
        if j.parent is not None:
            children.setdefault(j.parent, []).append(i)
    return BvhFile(tuple(out), frame_time, motion, where, children)


def _hierarchy(tokens: _Tokens, joints: list[dict]) -> None:
    tok = tokens.peek()
    if tok is None or tok[0].upper() != "HIERARCHY":
        raise tokens.error("a BVH file starts with HIERARCHY" + (f"; found {tok[0]!r}" if tok else ""),
                           tok[1] if tok else 1)
    tokens.take("HIERARCHY")
    names: set[str] = set()
    if tokens.peek() is None or tokens.peek()[0].upper() != "ROOT":
        raise tokens.error("HIERARCHY expects a ROOT joint" + (f"; found {tokens.peek()[0]!r}" if tokens.peek() else ""))
    while tokens.peek() is not None:
        tok, line = tokens.peek()
        if tok.upper() != "ROOT":
            raise tokens.error(f"expected ROOT (or MOTION) after the hierarchy's closing brace; found {tok!r}", line)
        _joint(tokens, joints, None, names)


def _joint(tokens: _Tokens, joints: list[dict], parent: int | None, names: set[str]) -> None:
    kind, line = tokens.take("ROOT or JOINT")
    name_parts = []
    while tokens.peek() is not None and tokens.peek()[0] != "{" and tokens.peek()[1] == line:
        name_parts.append(tokens.take("a name")[0])
    if not name_parts:
        raise tokens.error(f"{kind.upper()} needs a name", line)
    # Blender's importer joins a name with spaces by underscores; '/', '[' and ']' cannot be in bone names.
    name = _BAD_NAME.sub("_", "_".join(name_parts))
    base, k = name, 1
    while name in names:
        name = f"{base}.{k:03d}"
        k += 1
    names.add(name)
    if len(joints) >= MAX_JOINTS:
        raise tokens.error(f"more than {MAX_JOINTS} joints", line)
    tokens.expect("{")
    tokens.expect("OFFSET")
    offset = tokens.numbers(3, "OFFSET")
    chan_line = tokens.expect("CHANNELS")
    count_tok, count_line = tokens.take("the number of channels")
    try:
        count = int(count_tok)
    except ValueError:
        raise tokens.error(f"CHANNELS expects a count; found {count_tok!r}", count_line) from None
    if not 0 <= count <= 6:
        raise tokens.error(f"CHANNELS {count}: a joint has 0 to 6 channels", count_line)
    channels: list[str] = []
    while tokens.peek() is not None and tokens.peek()[1] == chan_line:
        tok, tline = tokens.take("a channel name")
        canonical = _CHANNEL_OF.get(tok.lower())
        if canonical is None:
            raise tokens.error(f"unknown channel {tok!r}; channels are {', '.join(CHANNEL_NAMES)}", tline)
        if canonical in channels:
            raise tokens.error(f"channel {canonical} is listed twice for joint {name!r}", tline)
        channels.append(canonical)
    if len(channels) != count:
        raise tokens.error(f"CHANNELS {count} names {len(channels)} channel(s) for joint {name!r}", chan_line)
    index = len(joints)
    entry = {"name": name, "parent": parent, "offset": offset, "channels": channels, "end_site": None, "line": line}
    joints.append(entry)
    while True:
        tok = tokens.peek()
        if tok is None:
            raise tokens.error(f"joint {name!r} (line {line}) has no closing '}}' before MOTION")
        word, wline = tok
        if word == "}":
            tokens.take("}")
            return
        if word.upper() == "JOINT":
            _joint(tokens, joints, index, names)
        elif word.upper() == "END":
            tokens.take("End")
            site, sline = tokens.take("Site")
            if site.lower() != "site":
                raise tokens.error(f"expected 'End Site'; found 'End {site}'", sline)
            while tokens.peek() is not None and tokens.peek()[0] != "{" and tokens.peek()[1] == wline:
                tokens.take("a name")   # some files name end sites; the name is not used
            tokens.expect("{")
            tokens.expect("OFFSET")
            end = tokens.numbers(3, "OFFSET")
            tokens.expect("}")
            if entry["end_site"] is None:
                entry["end_site"] = end
        elif word == "{":
            raise tokens.error("an opening '{' without ROOT, JOINT or End Site before it", wline)
        else:
            raise tokens.error(f"expected JOINT, End Site or '}}' in joint {name!r}; found {word!r}", wline)


def _motion_header(rest: str, motion_line: int, where: str) -> tuple[tuple[int, float], int, int]:
    """(frames, frame time), the offset in ``rest`` where the values start, and that line's number."""
    pos = 0
    line = motion_line
    got: list[tuple[str, int]] = []
    # "rest" starts right after the word MOTION (the remainder of its line first)
    while len(got) < 2:
        end = rest.find("\n", pos)
        chunk = rest[pos:] if end < 0 else rest[pos:end]
        if chunk.strip():
            got.append((chunk.strip(), line))
        if end < 0:
            pos = len(rest)
            break
        pos = end + 1
        line += 1
    if len(got) < 1:
        raise BvhFormatError(f"{where}:{motion_line}: MOTION needs a 'Frames: N' line after it")
    m = re.fullmatch(r"frames\s*:\s*(\S+)", got[0][0], flags=re.IGNORECASE)
    if m is None:
        raise BvhFormatError(f"{where}:{got[0][1]}: expected 'Frames: N'; found {got[0][0][:60]!r}")
    try:
        frames = int(m.group(1))
    except ValueError:
        raise BvhFormatError(f"{where}:{got[0][1]}: Frames: expects a whole number; found {m.group(1)!r}") from None
    if not 0 <= frames <= MAX_FRAMES:
        raise BvhFormatError(f"{where}:{got[0][1]}: Frames: {frames} is not between 0 and {MAX_FRAMES}")
    if len(got) < 2:
        raise BvhFormatError(f"{where}:{got[0][1]}: expected a 'Frame Time: SECONDS' line after Frames:")
    m = re.fullmatch(r"frame\s+time\s*:\s*(\S+)", got[1][0], flags=re.IGNORECASE)
    if m is None:
        raise BvhFormatError(f"{where}:{got[1][1]}: expected 'Frame Time: SECONDS'; found {got[1][0][:60]!r}")
    try:
        frame_time = float(m.group(1))
    except ValueError:
        frame_time = float("nan")
    if not (np.isfinite(frame_time) and 1e-6 <= frame_time <= 3600.0):
        raise BvhFormatError(f"{where}:{got[1][1]}: Frame Time: expects a positive number of seconds "
                             f"(at most one hour); found {m.group(1)!r}")
    return (frames, frame_time), pos, line


_SPACE = np.zeros(256, dtype=bool)
_SPACE[[9, 10, 11, 12, 13, 32]] = True


def _motion(body: str, first_line: int, frames: int, width: int, where: str) -> np.ndarray:
    """The motion values (frames, width): parsed in one pass by numpy's C reader; a block that does
    not read as exactly ``frames`` lines of ``width`` finite numbers is looked at line by line to
    say where it goes wrong."""
    values = None
    if frames and width:
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                values = np.loadtxt(io.BytesIO(body.encode("utf-8", errors="replace")), dtype=np.float64,
                                    comments=None, ndmin=2)
        except ValueError:
            values = None
    if values is None or values.shape != (frames, width) or not np.all(np.abs(values) <= MAX_VALUE):
        _explain(body, first_line, frames, width, where)
        values = np.zeros((frames, width))
    values.setflags(write=False)
    return values


def _explain(body: str, first_line: int, frames: int, width: int, where: str) -> None:
    """Raise the error of a motion block that did not read (the slow path, for bad files only);
    returns only for an empty block of zero frames or zero channels that is right as it is."""
    raw = np.frombuffer(body.encode("latin-1", errors="replace"), dtype=np.uint8)
    space = _SPACE[raw]
    starts = ~space
    if raw.size:
        starts[1:] &= space[:-1]
    newline = raw == 10
    line_of = np.cumsum(newline)[starts] if raw.size else np.zeros(0, np.intp)
    per_line = np.bincount(line_of, minlength=1) if line_of.size else np.zeros(0, np.intp)
    used = np.flatnonzero(per_line)
    if width == 0 and used.size == 0:
        return
    if used.size != frames:
        if used.size < frames:
            last = first_line + (int(used[-1]) if used.size else -1)
            raise BvhFormatError(f"{where}:{max(last, first_line - 1)}: the motion ends after {used.size} of the "
                                 f"{frames} frames that 'Frames:' declares")
        raise BvhFormatError(f"{where}:{first_line + int(used[frames])}: the motion has more lines than the "
                             f"{frames} frames that 'Frames:' declares")
    wrong = used[per_line[used] != width]
    if wrong.size:
        k = int(wrong[0])
        raise BvhFormatError(f"{where}:{first_line + k}: a motion line holds {int(per_line[k])} values; the "
                             f"hierarchy's CHANNELS add up to {width}")
    if frames == 0:
        return
    _locate_bad_value(body, first_line, where)


def _locate_bad_value(body: str, first_line: int, where: str) -> None:
    """Raise the error naming the first motion value that is not a finite number (the slow path,
    only for a file already known to be bad)."""
    for k, line in enumerate(body.split("\n")):
        for n, token in enumerate(line.split()):
            try:
                ok = abs(float(token)) <= MAX_VALUE
            except ValueError:
                ok = False
            if not ok:
                raise BvhFormatError(f"{where}:{first_line + k}: motion value {n + 1} is {token!r}, not a finite number "
                                     f"of magnitude at most {MAX_VALUE:g}")
    raise BvhFormatError(f"{where}:{first_line}: the motion block cannot be read as numbers")


__all__ = ["BvhFile", "BvhFormatError", "BvhJoint", "CHANNEL_NAMES", "parse_bvh", "read_bvh"]
