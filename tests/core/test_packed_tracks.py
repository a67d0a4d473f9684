"""Packed rotation tracks give what each track's own sampling gives, at any time."""

import numpy as np
import pytest

from animeditor.core.rotation.matrix import random_quaternions
from animeditor.core.rotation.packed_tracks import PackedTracks
from animeditor.core.rotation.track import RotationTrack


def random_track(rng, n: int, interps, shortest=True) -> RotationTrack:
    times = np.sort(rng.uniform(-1.0, 3.0, n)) if n else np.zeros(0)
    times = np.cumsum(rng.uniform(0.01, 0.5, n)) - 0.5 if n else times
    q = random_quaternions(n, rng) if n else np.zeros((0, 4))
    if n > 2:
        q[2] = q[1] * -1.0          # a sign flip between keys
        q[-1] = q[-2] + 1e-9        # an arc too small for slerp (nlerp path)
    codes = rng.choice(interps, n) if n else np.zeros(0, np.int8)
    return RotationTrack.from_arrays("o/rotation_quaternion", [f"k{i}" for i in range(n)], times, q, codes,
                                     shortest_arc=shortest)


@pytest.mark.parametrize("seed", range(3))
def test_packed_sampling_equals_each_track(seed):
    rng = np.random.default_rng(seed)
    tracks = [random_track(rng, int(rng.integers(0, 12)), [0, 1, 2, 3], shortest=bool(rng.integers(0, 2)))
              for _ in range(30)]
    tracks.append(random_track(rng, 0, [1]))     # empty tracks at the end, too
    packed = PackedTracks(tracks)
    for t in np.concatenate([rng.uniform(-2.0, 6.0, 15), [tr.times[0] for tr in tracks if len(tr)],
                             [tr.times[-1] for tr in tracks if len(tr)]]):
        got = packed.sample_at(t)
        want = np.array([tr.sample([t])[0] for tr in tracks])
        np.testing.assert_allclose(got, want, atol=1e-14, rtol=0)


def test_no_tracks():
    assert PackedTracks([]).sample_at(0.3).shape == (0, 4)
