"""Robert Penner's easing equations as Blender 3.4 evaluates them (``BLI_easing_*``), vectorised.

Blender calls ``BLI_easing_<kind>_<easing>(time, begin, change, duration, ...)``; every one of them
only depends on ``time / duration`` once the elastic ``period`` is expressed in the same unit as the
duration, so the kernels here take the normalised time ``t01`` in [0, 1] and ``period`` as a
fraction of the segment duration (``period_s / duration_s``, or equally frames / frames).

All arguments are flat float64 arrays (or scalars) broadcast together; results are float64 arrays.
"""

from __future__ import annotations

import numpy as np

from animeditor.core import vocabulary as V

# Blender's expo easing is rescaled so that it starts at 0 and ends at 1 exactly.
_POW_MIN = 0.0009765625  # 2 ** -10
_POW_SCALE = 1.0 / (1.0 - 0.0009765625)


def resolve_easing(kind: int, easing: int) -> int:
    """The concrete easing of ``auto``: ease-out for back/bounce/elastic, ease-in for the others."""
    if easing != V.EASE_AUTO:
        return easing
    return V.EASE_OUT if kind in (V.BACK, V.BOUNCE, V.ELASTIC) else V.EASE_IN


def ease(kind: int, easing: int, t01, begin, change, back=V.DEFAULT_BACK, amplitude=V.DEFAULT_AMPLITUDE,
         period=0.3) -> np.ndarray:
    """Blender's easing ``kind`` (a code from SINE..ELASTIC) with ``easing`` (a code, ``auto`` allowed).

    ``t01`` is time / duration; ``begin``/``change`` the start value and value change of the segment;
    ``back`` the overshoot of ``back``; ``amplitude`` and ``period`` (fraction of the duration, 0 for
    Blender's default) those of ``elastic``. Returns an array of the broadcast shape.
    """
    easing = resolve_easing(kind, easing)
    try:
        fn = _KERNELS[kind]
    except KeyError:
        raise ValueError(f"easing kind code {kind!r} is not one of the easing interpolations "
                         f"{V.SINE}..{V.ELASTIC}") from None
    if easing not in (V.EASE_IN, V.EASE_OUT, V.EASE_IN_OUT):
        raise ValueError(f"easing code {easing!r} is not one of {V.EASE_AUTO}..{V.EASE_IN_OUT}")
    t, b, c = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in (t01, begin, change)))
    with np.errstate(all="ignore"):
        if kind == V.BACK:
            return fn(easing, t, b, c, np.asarray(back, dtype=np.float64))
        if kind == V.ELASTIC:
            return fn(easing, t, b, c, np.asarray(amplitude, dtype=np.float64), np.asarray(period, dtype=np.float64))
        return fn(easing, t, b, c)


def _in_out(t, ease_in_half, ease_out_half):
    """Blender's in-out split at half time: ``(time /= duration / 2) < 1``."""
    t2 = 2.0 * t
    return np.where(t2 < 1.0, ease_in_half(t2), ease_out_half(t2))


def _power(p):
    def kernel(easing, t, b, c):
        if easing == V.EASE_IN:
            return c * t ** p + b
        if easing == V.EASE_OUT:
            u = t - 1.0
            return (c * (u ** p + 1.0) if p % 2 else -c * (u ** p - 1.0)) + b
        if p == 2:  # Blender's quad in-out subtracts 1, not 2, in the second half
            return _in_out(t, lambda u: c / 2 * u * u + b,
                           lambda u: -c / 2 * ((u - 1.0) * (u - 3.0) - 1.0) + b)
        sign = 1.0 if p % 2 else -1.0
        return _in_out(t, lambda u: c / 2 * u ** p + b,
                       lambda u: sign * c / 2 * ((u - 2.0) ** p + 2.0 * sign) + b)
    return kernel


def _sine(easing, t, b, c):
    if easing == V.EASE_IN:
        return -c * np.cos(t * (np.pi / 2)) + c + b
    if easing == V.EASE_OUT:
        return c * np.sin(t * (np.pi / 2)) + b
    return -c / 2 * (np.cos(np.pi * t) - 1.0) + b


def _expo_in(t, b, c):
    return np.where(t == 0.0, b, c * (np.power(2.0, 10.0 * (t - 1.0)) - _POW_MIN) * _POW_SCALE + b)


def _expo_out(t, b, c):
    return np.where(t == 0.0, b, c * (1.0 - (np.power(2.0, -10.0 * t) - _POW_MIN) * _POW_SCALE) + b)


def _expo(easing, t, b, c):
    if easing == V.EASE_IN:
        return _expo_in(t, b, c)
    if easing == V.EASE_OUT:
        return _expo_out(t, b, c)
    # Blender: time <= duration / 2 takes the first half (note <=, unlike the other in-outs).
    return np.where(t <= 0.5, _expo_in(2.0 * t, b, c / 2), _expo_out(2.0 * t - 1.0, b + c / 2, c / 2))


def _circ(easing, t, b, c):
    if easing == V.EASE_IN:
        return -c * (np.sqrt(1.0 - t * t) - 1.0) + b
    if easing == V.EASE_OUT:
        u = t - 1.0
        return c * np.sqrt(1.0 - u * u) + b
    return _in_out(t, lambda u: -c / 2 * (np.sqrt(1.0 - u * u) - 1.0) + b,
                   lambda u: c / 2 * (np.sqrt(1.0 - (u - 2.0) ** 2) + 1.0) + b)


def _back(easing, t, b, c, o):
    if easing == V.EASE_IN:
        return c * t * t * ((o + 1.0) * t - o) + b
    if easing == V.EASE_OUT:
        u = t - 1.0
        return c * (u * u * ((o + 1.0) * u + o) + 1.0) + b
    o = o * 1.525
    return _in_out(t, lambda u: c / 2 * (u * u * ((o + 1.0) * u - o)) + b,
                   lambda u: c / 2 * ((u - 2.0) ** 2 * ((o + 1.0) * (u - 2.0) + o) + 2.0) + b)


def _bounce_out(t, b, c):
    t = np.asarray(t)
    u = np.select([t < 1 / 2.75, t < 2 / 2.75, t < 2.5 / 2.75],
                  [t, t - 1.5 / 2.75, t - 2.25 / 2.75], t - 2.625 / 2.75)
    k = np.select([t < 1 / 2.75, t < 2 / 2.75, t < 2.5 / 2.75], [0.0, 0.75, 0.9375], 0.984375)
    return c * (7.5625 * u * u + k) + b


def _bounce_in(t, b, c):
    return c - _bounce_out(1.0 - t, 0.0, c) + b


def _bounce(easing, t, b, c):
    if easing == V.EASE_IN:
        return _bounce_in(t, b, c)
    if easing == V.EASE_OUT:
        return _bounce_out(t, b, c)
    return np.where(t < 0.5, _bounce_in(2.0 * t, 0.0, c) * 0.5 + b,
                    _bounce_out(2.0 * t - 1.0, 0.0, c) * 0.5 + c * 0.5 + b)


_FLOAT32_TINIEST = 2.0 ** -149


def _elastic(easing, t, b, c, amplitude, period):
    """``BLI_easing_elastic_*`` with duration 1 (``USE_ELASTIC_BLEND`` on, as Blender builds it)."""
    if easing == V.EASE_IN_OUT:
        u = 2.0 * t - 1.0
        end = 2.0 * t == 2.0
        default_period = 0.3 * 1.5
    else:
        u = t - 1.0 if easing == V.EASE_IN else -t
        end = t == 1.0
        default_period = 0.3
    # Blender keeps the period in float32: one below its smallest subnormal is 0 there (the default);
    # kept in float64 it would overflow (x - s) * 2 pi / p and give NaN.
    p = np.where(np.abs(period) < _FLOAT32_TINIEST, default_period, period)
    abs_c = np.abs(c)
    weak = (amplitude == 0.0) | (amplitude < abs_c)
    # Weak amplitude: quarter-period phase, amplitude = change, blended near the crossing point.
    s_weak = p / 4.0
    f_weak = np.where(amplitude != 0.0, amplitude / np.where(abs_c == 0.0, 1.0, abs_c), 0.0)
    near = np.abs(u) < np.abs(s_weak)
    lam = np.abs(u) / np.abs(s_weak)
    f_weak = np.where(near, f_weak * lam + (1.0 - lam), f_weak)
    f_weak = np.where(c != 0.0, f_weak, 1.0)
    s_strong = p / (2.0 * np.pi) * np.arcsin(np.clip(c / np.where(weak, 1.0, amplitude), -1.0, 1.0))
    s = np.where(weak, s_weak, s_strong)
    f = np.where(weak, f_weak, 1.0)
    amp = np.where(weak, c, amplitude)

    def wave(x):
        return amp * np.power(2.0, 10.0 * x) * np.sin((x - s) * (2.0 * np.pi) / p)

    if easing == V.EASE_IN:
        value = -f * wave(u) + b
    elif easing == V.EASE_OUT:
        value = f * wave(u) + c + b
    else:
        value = np.where(u < 0.0, -0.5 * f * wave(u) + b, 0.5 * f * wave(-u) + c + b)
    return np.where(t == 0.0, b, np.where(end, b + c, value))


_KERNELS = {
    V.SINE: _sine, V.QUAD: _power(2), V.CUBIC: _power(3), V.QUART: _power(4), V.QUINT: _power(5),
    V.EXPO: _expo, V.CIRC: _circ, V.BACK: _back, V.BOUNCE: _bounce, V.ELASTIC: _elastic,
}

__all__ = ["ease", "resolve_easing"]
