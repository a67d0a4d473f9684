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


@pytest.mark.parametrize("seed", range(3))
def test_packed_sampling_is_each_tracks_own_to_the_bit_at_one_and_many_times(seed):
    rng = np.random.default_rng(10 + seed)
    tracks = [random_track(rng, int(rng.integers(0, 40)), [0, 1, 2, 3], shortest=bool(rng.integers(0, 2)))
              for _ in range(25)]
    packed = PackedTracks(tracks)
    keyed = [tr for tr in tracks if len(tr)]
    times = np.concatenate([rng.uniform(-2.0, 12.0, 300), [tr.times[0] for tr in keyed],
                            [tr.times[-1] for tr in keyed], [np.nextafter(tr.times[1], -1.0) for tr in keyed
                                                             if len(tr) > 1]])
    many = packed.sample_at(times)
    assert many.shape == (times.size, len(tracks), 4)
    for i, tr in enumerate(tracks):
        want = tr.sample(times)
        assert np.array_equal(many[:, i], want), i
    for j in rng.choice(times.size, 20):
        assert np.array_equal(packed.sample_at(float(times[j])), many[j])


def test_track_keeps_its_segment_table_and_a_new_track_gets_a_new_one():
    import dataclasses

    rng = np.random.default_rng(1)
    track = random_track(rng, 6, [1])
    first = track.sampler()
    assert track.sampler() is first                        # validated and aligned once per track value
    flipped = dataclasses.replace(track, shortest_arc=False)
    assert flipped.sampler() is not first
    # the cached table samples what the stateless kernel gives
    from animeditor.core.rotation.quaternion_keys import sample_quaternion_keys
    t = np.linspace(-1.0, 4.0, 97)
    assert np.array_equal(flipped.sample(t), sample_quaternion_keys(track.times, track.values, track.interp, t,
                                                                    shortest=False))


def test_one_key_and_long_tracks_mixed():
    # one-key tracks hold their key; long tracks find their segment by the packed search
    rng = np.random.default_rng(2)
    tracks = [random_track(rng, n, [1, 2]) for n in (1, 5000, 1, 3)]
    packed = PackedTracks(tracks)
    got = packed.sample_at(0.7)
    assert np.array_equal(got, np.array([tr.sample([0.7])[0] for tr in tracks]))
    assert packed.sample_at(np.zeros(0)).shape == (0, 4, 4)


def test_tracks_keyed_at_the_same_times_sample_as_a_group_to_the_bit():
    """A dense clip keys every joint on the same frames: such tracks are sampled as a group (one
    search per time), slerp, nlerp, squad and constant segments alike, with the values of the
    per-pair path and of each track alone, to the bit."""
    rng = np.random.default_rng(0)
    times = np.arange(30) / 24.0
    ids = [f"k{i}" for i in range(30)]

    def walk(n, step):
        q = np.empty((n, 4))
        q[:, 0] = 1.0
        q[:, 1:] = np.cumsum(rng.normal(0, step, (n, 3)), axis=0)
        return q / np.linalg.norm(q, axis=1)[:, None]

    tracks = [RotationTrack.from_arrays(f"o{i}/rotation_quaternion", ids, times, walk(30, step), np.full(30, code, np.int8))
              for i, (code, step) in enumerate([(1, 0.3), (1, 1e-9), (3, 0.4), (2, 0.3), (1, 0.5), (0, 0.2)])]
    tracks.append(RotationTrack.from_arrays("x/rotation_quaternion", ids[:5], times[:5] * 3, walk(5, 0.3),
                                            np.full(5, 1, np.int8)))
    tracks.append(RotationTrack.from_arrays("y/rotation_quaternion", ids[:1], times[:1], walk(1, 0.3), np.ones(1, np.int8)))
    probe = np.concatenate([np.linspace(-0.2, 1.5, 301), times])
    pack = PackedTracks(tracks)
    many = pack.sample_at(probe)
    groups, alone = pack._time_groups()
    assert [list(g.tracks) for g in groups] == [[0, 1, 2, 3, 4, 5]] and list(alone) == [6, 7]
    single = PackedTracks(tracks)
    for j, t in enumerate(probe):
        assert np.array_equal(many[j], single.sample_at(float(t))), t
    for i, track in enumerate(tracks):
        assert np.array_equal(many[:, i], track.sample(probe)), i
