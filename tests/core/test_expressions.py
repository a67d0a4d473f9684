"""core.expressions: typed number expressions, evaluated by an AST walk (never eval)."""

import math

import pytest
from hypothesis import given, settings, strategies as st

from animeditor.core.expressions import (ANGLE_UNITS, LENGTH_UNITS, ExpressionError, evaluate_expression,
                                         frame_units)


@pytest.mark.parametrize("text, expected", [
    ("1+1", 2.0), ("2*pi", 2 * math.pi), ("-3", -3.0), ("--1", 1.0), ("-(-2)", 2.0), ("+-+2", -2.0),
    ("sqrt(2)", math.sqrt(2)), ("e", math.e), ("tau", math.tau), ("2^3", 8.0), ("2**-1", 0.5),
    ("1e3", 1000.0), ("2.5E-1", 0.25), (".5", 0.5), ("7 % 3", 1.0), ("7 // 2", 3.0),
    ("max(1, 4, 2)", 4.0), ("atan2(1, 1)", math.pi / 4), ("  3  ", 3.0), ("2 × 3", 6.0), ("−2", -2.0),
])
def test_plain_expressions(text, expected):
    assert evaluate_expression(text) == pytest.approx(expected, rel=1e-15, abs=0)


@pytest.mark.parametrize("text, expected", [
    ("90deg", 90.0), ("90°", 90.0), ("90 deg", 90.0), ("-45°", -45.0), ("(30+15)deg", 45.0),
    ("pi rad", 180.0), ("1rad", math.degrees(1.0)), ("90", 90.0), ("45° + 1rad", 45.0 + math.degrees(1)),
])
def test_angle_units_give_degrees(text, expected):
    assert evaluate_expression(text, units=ANGLE_UNITS) == pytest.approx(expected)


def test_length_and_time_units():
    assert evaluate_expression("1m + 20cm", units=LENGTH_UNITS) == pytest.approx(1.2)
    assert evaluate_expression("(1+1) mm", units=LENGTH_UNITS) == pytest.approx(0.002)
    assert evaluate_expression("1e3m", units=LENGTH_UNITS) == 1000.0
    assert evaluate_expression("2s + 3f", units=frame_units(24)) == 51.0


@pytest.mark.parametrize("text, reason", [
    ("abc", "unknown name 'abc'"), ("-x", "unknown name 'x'"), ("", "empty"), ("1+", "not a number"),
    ("1/0", "division by zero"), ("sqrt(-1)", "math error"), ("9**9**9", "too large"),
    ("__import__('os')", "unknown function '__import__'"), ("(1).real", "attribute"),
    ("'3'", "is not a number"), ("1 < 2", "comparison"), ("1 if 1 else 2", "if/else"),
    ("sqrt", "is a function"), ("sqrt(1, 2)", "takes 1 argument"), ("(-8)**(1/3)", "math error"),
    ("1" * 300, "too long"), ("[1]", "not allowed"), ("True", "is not a number"),
])
def test_bad_text_is_an_error_with_its_reason(text, reason):
    with pytest.raises(ExpressionError) as info:
        evaluate_expression(text)
    assert reason in str(info.value)


def test_a_unit_the_field_does_not_know_is_named():
    with pytest.raises(ExpressionError, match=r"unknown unit 'deg' \(this field knows: m, cm"):
        evaluate_expression("90deg", units=LENGTH_UNITS)
    with pytest.raises(ExpressionError, match="unknown unit 'deg'.*none"):
        evaluate_expression("90deg")


@settings(max_examples=300, deadline=None)
@given(st.floats(allow_nan=False, allow_infinity=False, width=64))
def test_a_written_float_reads_back_exactly(x):
    assert evaluate_expression(repr(x)) == x


@settings(max_examples=300, deadline=None)
@given(st.floats(-1e6, 1e6), st.floats(-1e6, 1e6), st.sampled_from("+-*"))
def test_arithmetic_agrees_with_python(a, b, op):
    expected = {"+": a + b, "-": a - b, "*": a * b}[op]
    assert evaluate_expression(f"{a!r} {op} {b!r}") == expected
    assert evaluate_expression(f"-({a!r}) {op} -{b!r}") == {"+": -a - b, "-": -a + b, "*": a * b}[op]


@settings(max_examples=500, deadline=None)
@given(st.text(alphabet="0123456789+-*/^().e pisqrtdg°mxy,%_ ", max_size=40))
def test_any_text_is_a_number_or_an_expression_error(text):
    try:
        value = evaluate_expression(text, units=ANGLE_UNITS)
    except ExpressionError as error:
        assert str(error)
    else:
        assert math.isfinite(value)
