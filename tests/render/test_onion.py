"""Onion skinning: ghost times, transforms and tints in the RenderFrame, the cache, and ghost pixels on GL."""

import math

import numpy as np
import pytest

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Document
from animeditor.core.evaluate import evaluate
from animeditor.core.scene_object import SceneObject
from animeditor.render import onion
from animeditor.render.build import build_frame
from animeditor.render.camera import Camera
from animeditor.render.onion import AFTER_TINT, BEFORE_TINT, OnionSettings, ghost_times, with_ghosts

CAMERA = Camera.from_look_at((0, 0, 5), (0, 0, 0), math.radians(90))


def _doc():
    doc = Document(fps=10, frame_start=0, frame_end=40)
    doc.apply_patch({
        ("objects", "ball"): SceneObject("Ball", kind="mesh", data={"mesh": {"primitive": "cube", "size": 0.4}}),
        ("objects", "other"): SceneObject("Other", kind="mesh", data={"mesh": {"primitive": "cube", "size": 0.4}}),
        ("curves", "x"): Curve.from_keys("ball/location[0]", [Key("a", 0.0, -2.0, interp="linear"),
                                                              Key("b", 2.0, 2.0, interp="linear"),
                                                              Key("c", 4.0, 0.0, interp="linear")]),
    })
    return doc


def test_ghosts_at_plus_minus_n_frames_with_the_evaluated_transforms_and_fading_tints():
    doc = _doc()
    t = 1.0
    frame = build_frame(doc, t, CAMERA, selection=("ball",))
    assert with_ghosts(frame, doc, ["ball"], t, OnionSettings()) is frame        # off: no ghosts
    assert frame.ghosts == ()
    settings = OnionSettings(enabled=True, before=2, after=3, step=2)
    ghosted = with_ghosts(frame, doc, ["ball"], t, settings)
    assert ghosted.meshes == frame.meshes                                         # the scene itself unchanged
    times = [g.time_s for g in ghost_times(doc, "ball", t, settings)]
    assert times == pytest.approx([0.8, 0.6, 1.2, 1.4, 1.6])
    assert len(ghosted.ghosts) == 5 and all(g.object_id == "ball" for g in ghosted.ghosts)
    for ghost, time_s in zip(ghosted.ghosts, times):
        expect = evaluate(doc, time_s).objects["ball"].world_matrix
        assert np.allclose(ghost.world_matrix, expect)
        assert ghost.color[3] < 1.0 and ghost.texture is None and not ghost.selected
    before, after = ghosted.ghosts[:2], ghosted.ghosts[2:]
    assert all(g.color[:3] == pytest.approx(BEFORE_TINT) for g in before)
    assert all(g.color[:3] == pytest.approx(AFTER_TINT) for g in after)
    assert before[0].color[3] > before[1].color[3]                                # fading with distance
    assert after[0].color[3] > after[1].color[3] > after[2].color[3]
    assert ghosted.ghosts[0].color[3] == pytest.approx(settings.opacity)


def test_ghosts_stop_at_the_frame_range_and_keys_mode_uses_neighbouring_keys():
    doc = _doc()
    assert [g.time_s for g in ghost_times(doc, "ball", 0.1, OnionSettings(enabled=True, before=3, after=0, step=1))] \
        == pytest.approx([0.0])
    keys = OnionSettings(enabled=True, before=2, after=2, mode="keys")
    assert [(g.time_s, g.side, g.rank) for g in ghost_times(doc, "ball", 2.0, keys)] == [(0.0, -1, 1), (4.0, 1, 1)]
    assert [g.time_s for g in ghost_times(doc, "ball", 3.0, keys)] == [2.0, 0.0, 4.0]
    assert ghost_times(doc, "other", 1.0, keys) == []                             # no keys, no ghosts
    with pytest.raises(ValueError, match="mode"):
        OnionSettings(mode="sometimes")
    with pytest.raises(ValueError, match="step"):
        OnionSettings(step=0)


def test_ghosts_are_cached_per_revision_and_time():
    doc = _doc()
    settings = OnionSettings(enabled=True, before=2, after=2, step=1)
    frame = build_frame(doc, 1.0, CAMERA)
    onion.stats.update(built=0, reused=0)
    with_ghosts(frame, doc, ["ball"], 1.0, settings)
    assert onion.stats == {"built": 4, "reused": 0}
    with_ghosts(frame, doc, ["ball"], 1.1, settings)   # one frame on: 0.9 and 1.2 seen, 1.0 and 1.3 new
    assert onion.stats == {"built": 6, "reused": 2}
    with_ghosts(frame, doc, ["ball"], 1.0, settings)   # back: all four seen
    assert onion.stats == {"built": 6, "reused": 6}
    doc.apply_patch({("objects", "ball"): doc.objects["ball"]})  # a new revision: ghosts rebuilt
    with_ghosts(frame, doc, ["ball"], 1.0, settings)
    assert onion.stats["built"] == 10


@pytest.mark.gl
def test_ghost_pixels_appear_tinted_where_the_object_was(renderer, gl_context):
    doc = _doc()
    t = 2.0   # the ball at x = 2; one frame-step ghost before at x = 1 (t = 1.5), after at x = 1.0 (t = 2.5)
    settings = OnionSettings(enabled=True, before=1, after=0, step=5, opacity=0.6)
    frame = build_frame(doc, t, CAMERA, show_grid=False, show_axes=False)
    ghosted = with_ghosts(frame, doc, ["ball"], t, settings)
    assert len(ghosted.ghosts) == 1 and ghosted.ghosts[0].world_matrix[0, 3] == pytest.approx(1.0)

    def draw(f):
        renderer.draw(f, gl_context.width, gl_context.height, gl_context.framebuffer)
        return gl_context.read_rgba().astype(int)

    plain, with_ghost = draw(frame), draw(ghosted)
    w, h = gl_context.width, gl_context.height
    col = int((1.0 / 5 / (w / h) + 1) / 2 * w)
    row = h // 2
    assert np.array_equal(plain[row, col], plain[5, 5])                           # nothing there without ghosts
    ghost_px = with_ghost[row, col]
    assert not np.array_equal(ghost_px, plain[row, col])
    assert ghost_px[0] > ghost_px[1] + 30 and ghost_px[0] > ghost_px[2] + 30      # red-ish
    ball_col = int((2.0 / 5 / (w / h) + 1) / 2 * w)
    assert np.abs(with_ghost[row, ball_col] - plain[row, ball_col]).max() <= 2    # the ball itself untouched


def test_an_armature_selection_ghosts_the_meshes_skinned_to_it():
    from pathlib import Path

    from animeditor.io.project.load import load_project
    from animeditor.render.onion import ghosted_objects

    doc = load_project(Path(__file__).resolve().parents[2] / "examples" / "showcase.animproj")
    assert ghosted_objects(doc, ["skin_arm_linear_rig", "ball", "nobody"]) == ["skin_arm_linear", "ball"]
    t = 1.0
    frame = build_frame(doc, t, CAMERA)
    ghosted = with_ghosts(frame, doc, ["skin_arm_linear_rig"], t, OnionSettings(enabled=True, before=1, after=1))
    arms = [g for g in ghosted.ghosts if g.object_id == "skin_arm_linear"]
    assert len(arms) == 2 and all(g.skin is None and g.morph is None for g in arms)   # skinned on the CPU
    from animeditor.render.skin_build import evaluated_vertices

    for g, dt in zip(arms, (-2, 2)):
        ghost_time = t + dt / doc.fps
        expect = evaluated_vertices(doc, evaluate(doc, ghost_time), "skin_arm_linear")
        got = g.mesh.positions @ g.world_matrix[:3, :3].T + g.world_matrix[:3, 3]
        assert np.allclose(got, expect, atol=1e-6)
    assert not np.allclose(arms[0].mesh.positions, arms[1].mesh.positions)
    # keys mode: a skinned mesh's keys are its armature's
    from animeditor.render.onion import object_key_times

    rig_keys = np.unique(np.concatenate([c.times for c in doc.curves.values()
                                         if c.target.startswith("skin_arm_linear_rig/")]))
    assert np.array_equal(object_key_times(doc, "skin_arm_linear"), rig_keys) and len(rig_keys) >= 2
    keys = ghost_times(doc, "skin_arm_linear", float(rig_keys[0] + rig_keys[1]) / 2,
                       OnionSettings(enabled=True, mode="keys", before=1, after=1))
    assert [g.time_s for g in keys] == [rig_keys[0], rig_keys[1]]
