"""The fixed vocabularies of the keyframe model and their integer codes.

Curves store per-key enumerations as small integer arrays so evaluation can select kernels with
numpy masks; the project file stores the names. The codes are internal and never written to disk.
"""

from __future__ import annotations

# Interpolation of the segment that starts at a key (Blender's names).
INTERPOLATIONS: tuple[str, ...] = (
    "constant", "linear", "bezier",
    "sine", "quad", "cubic", "quart", "quint", "expo", "circ", "back", "bounce", "elastic",
)
EASING_INTERPOLATIONS: tuple[str, ...] = INTERPOLATIONS[3:]
EASINGS: tuple[str, ...] = ("auto", "ease_in", "ease_out", "ease_in_out")
HANDLE_TYPES: tuple[str, ...] = ("free", "aligned", "vector", "auto", "auto_clamped")
EXTRAPOLATIONS: tuple[str, ...] = ("constant", "linear", "cycle", "cycle_offset", "ping_pong")
AUTO_SMOOTHINGS: tuple[str, ...] = ("none", "continuous_acceleration")

INTERP_CODE = {name: i for i, name in enumerate(INTERPOLATIONS)}
EASING_CODE = {name: i for i, name in enumerate(EASINGS)}
HANDLE_CODE = {name: i for i, name in enumerate(HANDLE_TYPES)}

CONSTANT, LINEAR, BEZIER = 0, 1, 2
SINE, QUAD, CUBIC, QUART, QUINT, EXPO, CIRC, BACK, BOUNCE, ELASTIC = range(3, 13)
EASE_AUTO, EASE_IN, EASE_OUT, EASE_IN_OUT = range(4)
H_FREE, H_ALIGNED, H_VECTOR, H_AUTO, H_AUTO_CLAMPED = range(5)

# Handles of these types are derived from the neighbouring keys; the loader recomputes them.
DERIVED_HANDLE_CODES = (H_VECTOR, H_AUTO, H_AUTO_CLAMPED)

# Blender's defaults for the easing parameters (``Keyframe.back``, ``.amplitude``, ``.period``).
# Blender measures ``period`` in frames; the core keeps seconds, so its default depends on fps and
# is stored explicitly per key (see ``DEFAULT_PERIOD_FRAMES``).
DEFAULT_BACK = 1.70158
DEFAULT_AMPLITUDE = 0.8
DEFAULT_PERIOD_FRAMES = 4.1
# The default period in seconds every new key gets: Blender's 4.1 frames at its default 24 fps.
DEFAULT_PERIOD_S = DEFAULT_PERIOD_FRAMES / 24.0


def check_name(kind: str, name: str, allowed: tuple[str, ...]) -> str:
    """Return ``name`` if it is one of ``allowed``, else raise ValueError saying what was expected."""
    if name not in allowed:
        raise ValueError(f"unknown {kind} {name!r}; expected one of {', '.join(allowed)}")
    return name
