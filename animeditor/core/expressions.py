"""Typed number expressions, as Blender's number fields read them: ``1+1``, ``2*pi``, ``90deg``,
``sqrt(2)/2``, ``--1``, ``1.5m + 20cm``.

:func:`evaluate_expression` parses the text with Python's own grammar (``ast.parse`` in ``eval``
mode) and walks the tree itself: only numbers, the four operations, ``%``, ``**`` (and ``^``, read
as a power as people write it), unary signs, the constants ``pi``, ``e``, ``tau`` and a fixed set of
math functions are allowed, so nothing is ever executed. Every literal is a float (``9**9**9``
overflows at once instead of building a huge integer), and a result must be finite.

Units are suffixes of a number or a parenthesised group (``90deg``, ``90°``, ``(1+1)m``, ``3 cm``):
the caller says which units its field knows and what each is worth in the field's own display
unit (:data:`ANGLE_UNITS` for a field shown in degrees, :data:`LENGTH_UNITS`, :func:`frame_units`).
A unit the field does not know is an error naming the unit.

Every problem is an :class:`ExpressionError` whose message says what is wrong and where (column).
Pure Python: no imports but the standard library.
"""

from __future__ import annotations

import ast
import keyword
import math
import re
from typing import Callable, Mapping

MAX_LENGTH = 256

ANGLE_UNITS: Mapping[str, float] = {"deg": 1.0, "°": 1.0, "rad": 180.0 / math.pi}
"""Units of a field shown in degrees: a plain number is degrees, ``1.5708rad`` is 90°."""
LENGTH_UNITS: Mapping[str, float] = {"m": 1.0, "cm": 0.01, "mm": 0.001, "km": 1000.0}
"""Units of a field shown in metres."""


def frame_units(fps: float) -> dict[str, float]:
    """Units of a field shown in frames: ``f`` / ``frames`` (1), ``s`` and ``ms`` at ``fps``."""
    return {"f": 1.0, "frames": 1.0, "s": float(fps), "ms": float(fps) / 1000.0}


def seconds_units(fps: float) -> dict[str, float]:
    """Units of a field shown in seconds: ``s`` (1), ``ms``, ``f`` / ``frames`` at ``fps``."""
    return {"s": 1.0, "ms": 0.001, "f": 1.0 / float(fps), "frames": 1.0 / float(fps)}


CONSTANTS: Mapping[str, float] = {"pi": math.pi, "e": math.e, "tau": math.tau}

FUNCTIONS: Mapping[str, Callable[..., float]] = {
    "sqrt": math.sqrt, "sin": math.sin, "cos": math.cos, "tan": math.tan, "asin": math.asin,
    "acos": math.acos, "atan": math.atan, "atan2": math.atan2, "exp": math.exp, "log": math.log,
    "log10": math.log10, "log2": math.log2, "abs": abs, "floor": math.floor, "ceil": math.ceil,
    "round": round, "min": min, "max": max, "pow": math.pow, "radians": math.radians,
    "degrees": math.degrees, "hypot": math.hypot,
}

_ARITY: Mapping[str, tuple[int, int]] = {"atan2": (2, 2), "pow": (2, 2), "log": (1, 2), "round": (1, 2),
                                         "min": (1, 16), "max": (1, 16), "hypot": (1, 16)}


class ExpressionError(ValueError):
    """A typed text that is not a number: ``str(error)`` says what is wrong and where."""

    def __init__(self, message: str, column: int | None = None) -> None:
        self.reason = message
        self.column = column
        super().__init__(message if column is None else f"{message} (at column {column})")


# A unit is a word (or °) right after a number, a constant or a closing parenthesis: "90deg", "(1+1) m", "pi rad".
_NUMBER = r"(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_UNIT_AFTER = re.compile(r"(?P<lead>" + _NUMBER + r"|\)|\b(?:pi|tau|e)\b)\s*(?P<unit>°|[A-Za-z_]\w*)")
_UNIT_NAME = "__unit_{}__"


def _mark_units(text: str, units: Mapping[str, float]) -> tuple[str, dict[str, float], dict[str, int]]:
    """Rewrite ``90deg`` as ``90*__unit_0__`` (and remember what each marker is worth)."""
    values: dict[str, float] = {}
    columns: dict[str, int] = {}
    out: list[str] = []
    pos = 0
    for m in _UNIT_AFTER.finditer(text):
        unit = m.group("unit")
        if unit not in units:
            # "1e5" is a number, not 1 in unit "e5"; constants, functions and keywords are left to
            # the parser (which refuses "2pi" and "1 if 1 else 2" with its own reason)
            if re.fullmatch(r"[eE]\d*", unit) or unit in CONSTANTS or unit in FUNCTIONS or keyword.iskeyword(unit):
                continue
            known = ", ".join(units) if units else "none"
            raise ExpressionError(f"unknown unit {unit!r} (this field knows: {known})", m.start("unit") + 1)
        name = _UNIT_NAME.format(len(values))
        values[name] = float(units[unit])
        columns[name] = m.start("unit") + 1
        out.append(text[pos:m.start("unit")])
        out.append(f"*{name}")
        pos = m.end("unit")
    out.append(text[pos:])
    return "".join(out), values, columns


def evaluate_expression(text: str, *, units: Mapping[str, float] | None = None,
                        names: Mapping[str, float] | None = None) -> float:
    """The value of ``text`` (see the module docstring); raises :class:`ExpressionError`.

    ``units``: the suffixes this field accepts and their worth in its display unit; ``names``: extra
    named values (they shadow nothing: a name that is a constant or function is refused).
    """
    units = dict(units or {})
    extra = dict(names or {})
    if not isinstance(text, str):
        raise ExpressionError("expected text")
    source = text.strip()
    if not source:
        raise ExpressionError("empty: type a number or an expression such as 1+1")
    if len(source) > MAX_LENGTH:
        raise ExpressionError(f"too long ({len(source)} characters; at most {MAX_LENGTH})")
    source = source.replace("^", "**").replace("×", "*").replace("÷", "/").replace("−", "-")
    marked, unit_values, _ = _mark_units(source, units)
    try:
        tree = ast.parse(marked, mode="eval")
    except SyntaxError as error:
        column = error.offset if error.offset and not unit_values else None  # markers shift columns
        raise ExpressionError(f"not a number or an expression: {source!r}", column) from None
    env = {**CONSTANTS, **extra, **unit_values}
    try:
        value = _eval(tree.body, env)
    except ExpressionError:
        raise
    except OverflowError:
        raise ExpressionError("the result is too large") from None
    except ZeroDivisionError:
        raise ExpressionError("division by zero") from None
    except (ValueError, TypeError) as error:
        raise ExpressionError(f"math error: {error}") from None
    if isinstance(value, complex) or not math.isfinite(value):
        raise ExpressionError("the result is not a finite number")
    return float(value)


def _column(node: ast.AST) -> int | None:
    offset = getattr(node, "col_offset", None)
    return None if offset is None else offset + 1


_BINARY = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b, ast.Mult: lambda a, b: a * b,
           ast.Div: lambda a, b: a / b, ast.Mod: lambda a, b: math.fmod(a, b) if b else a / b,
           ast.Pow: lambda a, b: math.pow(a, b), ast.FloorDiv: lambda a, b: math.floor(a / b)}
_UNARY = {ast.UAdd: lambda a: +a, ast.USub: lambda a: -a}


def _eval(node: ast.AST, env: Mapping[str, float]) -> float:
    if isinstance(node, ast.Constant):
        if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
            raise ExpressionError(f"{node.value!r} is not a number", _column(node))
        return float(node.value)
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        left, right = _eval(node.left, env), _eval(node.right, env)
        result = _BINARY[type(node.op)](left, right)
        if isinstance(result, complex):
            raise ExpressionError("the result is not a real number", _column(node))
        return result
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
        return _UNARY[type(node.op)](_eval(node.operand, env))
    if isinstance(node, ast.Name):
        if node.id in env:
            return env[node.id]
        if node.id in FUNCTIONS:
            raise ExpressionError(f"{node.id} is a function: write {node.id}(...)", _column(node))
        raise ExpressionError(f"unknown name {node.id!r}", _column(node))
    if isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
            name = node.func.id if isinstance(node.func, ast.Name) else "this"
            raise ExpressionError(f"unknown function {name!r}", _column(node))
        if node.keywords:
            raise ExpressionError(f"{node.func.id}() takes no named arguments", _column(node))
        low, high = _ARITY.get(node.func.id, (1, 1))
        if not low <= len(node.args) <= high:
            want = str(low) if low == high else f"{low} to {high}"
            raise ExpressionError(f"{node.func.id}() takes {want} argument{'s' if high > 1 else ''}, "
                                  f"got {len(node.args)}", _column(node))
        args = [_eval(a, env) for a in node.args]
        if node.func.id == "round" and len(args) == 2:
            args[1] = int(args[1])
        return float(FUNCTIONS[node.func.id](*args))
    what = {ast.Compare: "a comparison", ast.BoolOp: "and/or", ast.Attribute: "an attribute",
            ast.Subscript: "indexing", ast.Tuple: "a list of values", ast.Lambda: "a lambda", ast.IfExp: "if/else"}
    kind = next((text for cls, text in what.items() if isinstance(node, cls)), type(node).__name__)
    raise ExpressionError(f"{kind} is not allowed in a number", _column(node))


__all__ = ["ANGLE_UNITS", "CONSTANTS", "ExpressionError", "FUNCTIONS", "LENGTH_UNITS", "MAX_LENGTH",
           "evaluate_expression", "frame_units", "seconds_units"]
