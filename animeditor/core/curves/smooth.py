"""Zero-phase low-pass smoothing of keyed channels: Butterworth (cut-off in Hz) or Gaussian (width in frames).

:func:`butterworth` designs the digital Butterworth low-pass filter (the analog prototype's poles,
pre-warped and mapped by the bilinear transform, as ``scipy.signal.butter`` does) and
:func:`filtfilt` runs it forward and backward with odd extension at the ends and steady-state
initial conditions (``scipy.signal.filtfilt``'s defaults, which the tests compare against), so the
result has no phase lag: a smoothed motion is not delayed. :func:`gaussian` convolves with a
normalised Gaussian kernel (symmetric, hence zero-phase) with the ends extended by odd reflection. All three work
on (n,) or (n, k) arrays, filtering every column at once (the recursion loops over samples only).

:func:`smooth_curves` applies a filter to curves' keys: each curve's span (its listed keys, or all)
is sampled once per frame, filtered, and every key in the span gets the filtered value at its time
(linear between frames); keys keep their times and ids, their handles move with them (derived ones
are recomputed). Blender 4's Graph Editor ▸ Smooth ▸ Butterworth works the same way.
"""

from __future__ import annotations

import math
from typing import Iterable, Mapping

import numpy as np

from animeditor.core.curves.curve import Curve


def butterworth(order: int, cutoff_hz: float, fps: float) -> tuple[np.ndarray, np.ndarray]:
    """(b, a) of the digital low-pass Butterworth filter of ``order`` at ``cutoff_hz`` for samples at ``fps``."""
    order = int(order)
    if not 1 <= order <= 8:
        raise ValueError(f"the Butterworth order must be 1..8; got {order}")
    nyquist = fps / 2.0
    if not (0.0 < cutoff_hz < nyquist):
        raise ValueError(f"the cut-off must be between 0 and {nyquist:g} Hz (half of {fps:g} fps); got {cutoff_hz!r}")
    wn = cutoff_hz / nyquist
    k = np.arange(-order + 1, order, 2)
    poles = -np.exp(1j * np.pi * k / (2 * order))  # analog prototype, unit cut-off
    fs = 2.0
    warped = 2.0 * fs * math.tan(math.pi * wn / fs)
    poles = poles * warped
    gain = warped ** order
    fs2 = 2.0 * fs
    z_poles = (fs2 + poles) / (fs2 - poles)
    gain = gain * np.real(1.0 / np.prod(fs2 - poles))
    z_zeros = -np.ones(order)
    b = gain * np.real(np.poly(z_zeros))
    a = np.real(np.poly(z_poles))
    return b, a


def _lfilter(b: np.ndarray, a: np.ndarray, x: np.ndarray, zi: np.ndarray) -> np.ndarray:
    """Direct form II transposed along axis 0 of (n, k) ``x``; ``zi`` (order, k) initial state."""
    n = x.shape[0]
    order = len(a) - 1
    y = np.empty_like(x)
    z = zi.copy()
    b = b / a[0]
    a = a / a[0]
    for i in range(n):
        xi = x[i]
        yi = b[0] * xi + z[0]
        y[i] = yi
        for j in range(order - 1):
            z[j] = b[j + 1] * xi + z[j + 1] - a[j + 1] * yi
        z[order - 1] = b[order] * xi - a[order] * yi
    return y


def _lfilter_zi(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Steady-state initial state for a unit step (``scipy.signal.lfilter_zi``)."""
    b = b / a[0]
    a = a / a[0]
    order = len(a) - 1
    companion = np.zeros((order, order))
    companion[0] = -a[1:]
    companion[1:, :-1] = np.eye(order - 1)
    i_minus_a = np.eye(order) - companion.T
    bb = b[1:] - a[1:] * b[0]
    return np.linalg.solve(i_minus_a, bb)


def filtfilt(b: np.ndarray, a: np.ndarray, x) -> np.ndarray:
    """Zero-phase filtering of (n,) or (n, k) ``x`` along axis 0, as ``scipy.signal.filtfilt(b, a, x, axis=0)``."""
    x = np.asarray(x, dtype=np.float64)
    column = x.ndim == 1
    x2 = x.reshape(x.shape[0], -1)
    n = x2.shape[0]
    pad = 3 * max(len(a), len(b))
    if n <= pad:
        raise ValueError(f"filtfilt needs more than {pad} samples; got {n}")
    # Odd extension at both ends.
    left = 2.0 * x2[0] - x2[pad:0:-1]
    right = 2.0 * x2[-1] - x2[-2:-pad - 2:-1]
    ext = np.concatenate([left, x2, right])
    zi = _lfilter_zi(b, a)[:, None]
    y = _lfilter(b, a, ext, zi * ext[0])
    y = _lfilter(b, a, y[::-1], zi * y[-1])[::-1]
    out = y[pad:-pad]
    return out.reshape(-1) if column else out.reshape(x.shape)


def gaussian(x, sigma_frames: float) -> np.ndarray:
    """Gaussian smoothing of (n,) or (n, k) samples one frame apart, width ``sigma_frames``.

    The ends are extended by odd reflection (as :func:`filtfilt` does), so a straight line stays
    straight and the end samples stay put; the kernel is cut at 3 sigma (or the length of the data)."""
    x = np.asarray(x, dtype=np.float64)
    if not (sigma_frames > 0 and math.isfinite(sigma_frames)):
        raise ValueError(f"the Gaussian width must be > 0 frames; got {sigma_frames!r}")
    column = x.ndim == 1
    x2 = x.reshape(x.shape[0], -1)
    n = x2.shape[0]
    radius = min(max(1, int(math.ceil(3.0 * sigma_frames))), n - 1)
    if radius < 1:
        return x.copy()
    offsets = np.arange(-radius, radius + 1)
    kernel = np.exp(-0.5 * (offsets / sigma_frames) ** 2)
    kernel /= kernel.sum()
    ext = np.concatenate([2.0 * x2[0] - x2[radius:0:-1], x2, 2.0 * x2[-1] - x2[-2:-radius - 2:-1]])
    out = np.zeros_like(x2)
    for j, w in enumerate(kernel):
        out += w * ext[j:j + n]
    return out.reshape(-1) if column else out.reshape(x.shape)


def smooth_samples(samples, method: str, *, fps: float, cutoff_hz: float | None = None,
                   order: int = 2, sigma_frames: float | None = None) -> np.ndarray:
    """Filter (n, k) samples one frame apart with ``method`` ``butterworth`` or ``gaussian``.

    Butterworth needs more than 3·(order + 1) samples; shorter runs are smoothed with the Gaussian
    of width fps / (2π · cut-off) frames instead (the same -3 dB point, near enough)."""
    samples = np.asarray(samples, dtype=np.float64)
    if method == "butterworth":
        if cutoff_hz is None:
            raise ValueError("Butterworth smoothing needs a cut-off in Hz")
        b, a = butterworth(order, cutoff_hz, fps)
        if samples.shape[0] > 3 * len(a):
            return filtfilt(b, a, samples)
        return gaussian(samples, fps / (2.0 * math.pi * cutoff_hz))
    if method == "gaussian":
        if sigma_frames is None:
            raise ValueError("Gaussian smoothing needs a width in frames")
        return gaussian(samples, sigma_frames)
    raise ValueError(f"unknown smoothing method {method!r}; expected butterworth or gaussian")


def frame_samples(t_first: float, t_last: float, fps: float) -> np.ndarray:
    """Whole-frame times covering [t_first, t_last] (the ends included as frames around them)."""
    f0 = math.floor(t_first * fps + 1e-6)
    f1 = math.ceil(t_last * fps - 1e-6)
    return np.arange(f0, max(f1, f0) + 1) / fps


def smooth_curves(curves: Mapping[str, Curve], method: str, *, fps: float,
                  key_ids: Mapping[str, Iterable[str]] | None = None, cutoff_hz: float | None = None,
                  order: int = 2, sigma_frames: float | None = None) -> dict[str, Curve]:
    """Every curve's span (its listed keys' first to last, or all keys) smoothed: new curves by id
    (curves with fewer than three keys in the span are left out). Curves whose spans cover the same
    frames (the channels of one clip) are filtered together, as the columns of one array."""
    spans: dict[tuple[float, float], list[tuple[str, Curve, int, int]]] = {}
    for cid, curve in curves.items():
        if key_ids is not None:
            chosen = [curve.index_of(k) for k in key_ids.get(cid, ())]
            if not chosen:
                continue
            first, last = min(chosen), max(chosen)
        else:
            first, last = 0, len(curve) - 1
        if last - first < 2:
            continue
        spans.setdefault((float(curve.times[first]), float(curve.times[last])), []).append((cid, curve, first, last))
    out: dict[str, Curve] = {}
    for (t_first, t_last), members in spans.items():
        grid = frame_samples(t_first, t_last, fps)
        samples = np.stack([curve.sample(grid, fps) for _, curve, _, _ in members], axis=1)
        filtered = smooth_samples(samples, method, fps=fps, cutoff_hz=cutoff_hz, order=order,
                                  sigma_frames=sigma_frames)
        for j, (cid, curve, first, last) in enumerate(members):
            new_values = np.interp(curve.times[first:last + 1], grid, filtered[:, j])
            out[cid] = with_values(curve, first, new_values)
    return out


def with_values(curve: Curve, first: int, new_values: np.ndarray) -> Curve:
    """The curve with keys ``first..first+len(new_values)-1`` set to ``new_values`` (handles follow)."""
    values = np.array(curve.values)
    hl = np.array(curve.handle_left)
    hr = np.array(curve.handle_right)
    span = slice(first, first + new_values.shape[0])
    dv = new_values - values[span]
    values[span] = new_values
    hl[span, 1] += dv
    hr[span, 1] += dv
    return curve.replace(values=values, handle_left=hl, handle_right=hr)


__all__ = ["butterworth", "filtfilt", "frame_samples", "gaussian", "smooth_curves", "smooth_samples", "with_values"]
