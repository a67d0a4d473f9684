"""Textures in build_frame (no GL): billboard batches, their frames, sizes, colours and grouping;
textured meshes' bindings; the image cache; what a broken texture draws."""

import os

import numpy as np
import pytest

from animeditor.core.curves.curve import Curve, Key
from animeditor.core.document import Asset
from animeditor.core.scene_object import SceneObject
from animeditor.render.build import build_frame
from animeditor.render.camera import Camera
from animeditor.render.texture_build import asset_texture
from animeditor.render.texture_draw import PLACEHOLDER_TEXTURE, BillboardBatch, TextureBinding

from tests.render.texture_fixtures import atlas_document, billboard, solid_atlas

CAMERA = Camera((0, 0, 0), 8.0)


def linear(target, *points):
    return Curve.from_keys(target, [Key(f"k{i}", t, v, interp="linear") for i, (t, v) in enumerate(points)])


def constant(target, *points):
    return Curve.from_keys(target, [Key(f"k{i}", t, v, interp="constant") for i, (t, v) in enumerate(points)])


def test_billboards_sharing_an_atlas_and_settings_are_one_batch(tmp_path):
    doc = atlas_document(tmp_path)
    doc.apply_patch({("objects", f"b{i}"): billboard(f"B{i}", location=(i, 0, 0)) for i in range(5)})
    doc.apply_patch({("objects", "fire"): billboard("Fire", blend_mode="additive"),
                     ("objects", "tree"): billboard("Tree", mode="cylindrical")})
    frame = build_frame(doc, 0.0, CAMERA)
    by_ids = {b.object_ids: b for b in frame.billboards}
    assert set(by_ids) == {tuple(f"b{i}" for i in range(5)), ("fire",), ("tree",)}
    five = by_ids[tuple(f"b{i}" for i in range(5))]
    assert five.centers[:, 0].tolist() == [0, 1, 2, 3, 4]
    assert by_ids[("fire",)].blend_mode == "additive" and by_ids[("tree",)].mode == "cylindrical"
    assert not frame.problems


def test_each_billboard_plays_its_own_flipbook(tmp_path):
    doc = atlas_document(tmp_path, fps=30.0)
    doc.apply_patch({
        ("objects", "a"): billboard("A", flipbook={"fps": 4.0, "loop": "loop"}),
        ("objects", "b"): billboard("B", flipbook={"fps": 2.0, "start_time_s": 0.5, "loop": "once"}),
        ("objects", "c"): billboard("C", flipbook={"fps": 4.0, "loop": "ping_pong", "blend_frames": False}),
    })
    # Frames at t: a = floor(4t) mod 4; b = clamp(floor(2(t − 0.5)), 0, 3); c = ping-pong of floor(4t).
    expected = {0.0: (0, 0, 0), 0.875: (3, 0, 3), 1.25: (1, 1, 1), 3.0: (0, 3, 0)}
    for t, frames in expected.items():
        batch = build_frame(doc, t, CAMERA).billboards[0]
        assert tuple(batch.frames[:, 0].astype(int)) == frames, t
    batch = build_frame(doc, 0.375, CAMERA).billboards[0]   # a: 1.5 frames -> 1 blending half-way to 2
    assert batch.frames[0].tolist() == [1.0, 2.0, 0.5]
    assert batch.frames[2].tolist() == [1.0, 2.0, 0.0]      # c does not blend


def test_hand_timed_frames_follow_constant_keys_on_flipbook_frame(tmp_path):
    doc = atlas_document(tmp_path)
    doc.apply_patch({("objects", "face"): billboard("Face", flipbook={"timing": "flipbook_frame", "loop": "once"}),
                     ("curves", "blink"): constant("face/flipbook_frame", (0.0, 0.0), (1.0, 1.0), (1.1, 0.0))})
    frames = [int(build_frame(doc, t, CAMERA).billboards[0].frames[0, 0]) for t in (0.5, 1.0, 1.05, 1.1, 2.0)]
    assert frames == [0, 1, 1, 0, 0]


def test_animated_colour_uv_and_scale_reach_the_instances(tmp_path):
    doc = atlas_document(tmp_path)
    doc.apply_patch({
        ("objects", "root"): SceneObject("Root", properties={"location": (0.0, 1.0, 0.0), "scale": (2.0, 2.0, 2.0)}),
        ("objects", "s"): billboard("S", location=(1.0, 0.0, 0.0), size=(1.0, 0.5), parent="root"),
        ("curves", "fade"): linear("s/color[3]", (0.0, 1.0), (2.0, 0.0)),
        ("curves", "grow"): linear("s/scale[1]", (0.0, 1.0), (2.0, 3.0)),
        ("curves", "scroll"): linear("s/uv_offset[0]", (0.0, 0.0), (2.0, 1.0)),
    })
    batch = build_frame(doc, 1.0, CAMERA).billboards[0]
    assert batch.centers[0].tolist() == [2.0, 1.0, 0.0]              # the parent's scale and offset apply
    assert batch.sizes[0].tolist() == pytest.approx([1.0 * 2.0, 0.5 * 2.0 * 2.0])
    assert batch.colors[0].tolist() == pytest.approx([1.0, 1.0, 1.0, 0.5])
    uv_row0 = batch.instances[0, 12:15]
    assert uv_row0.tolist() == pytest.approx([1.0, 0.0, 0.5])        # u' = u + 0.5


def test_selected_and_hidden_billboards(tmp_path):
    doc = atlas_document(tmp_path)
    doc.apply_patch({("objects", "a"): billboard("A"), ("objects", "b"): billboard("B"),
                     ("objects", "c"): billboard("C", visible=False)})
    batch = build_frame(doc, 0.0, CAMERA, selection={"b"}).billboards[0]
    assert batch.object_ids == ("a", "b") and batch.instances[:, 18].tolist() == [0.0, 1.0]


def test_a_textured_mesh_gets_its_frame_and_uv_matrix(tmp_path):
    doc = atlas_document(tmp_path)
    doc.apply_patch({
        ("objects", "sea"): SceneObject("Sea", kind="mesh", data={
            "mesh": {"primitive": "plane"}, "texture": {"asset": "atlas", "wrap": "mirror"},
            "flipbook": {"fps": 1.0, "loop": "loop"}}),
        ("curves", "u"): linear("sea/uv_offset[1]", (0.0, 0.0), (4.0, 1.0)),
    })
    draw = build_frame(doc, 2.5, CAMERA).meshes[0]
    assert isinstance(draw.texture, TextureBinding) and draw.lit
    assert (draw.texture.frame_a, draw.texture.frame_b, draw.texture.blend) == (2, 3, 0.5)
    assert draw.texture.uv_matrix[1, 2] == pytest.approx(0.625) and draw.texture.wrap == "mirror"
    untextured = SceneObject("Box", kind="mesh", data={"mesh": {"primitive": "cube"}})
    doc.apply_patch({("objects", "box"): untextured})
    assert build_frame(doc, 0.0, CAMERA).meshes[1].texture is None


def test_images_are_read_once_and_again_when_the_file_changes(tmp_path):
    doc = atlas_document(tmp_path)
    first = asset_texture(doc, "atlas")
    assert asset_texture(doc, "atlas") is first
    from animeditor.io.media.textures import write_png

    write_png(solid_atlas(colors=((1, 2, 3),) * 4), tmp_path / "atlas.png")
    stat = os.stat(tmp_path / "atlas.png")
    os.utime(tmp_path / "atlas.png", ns=(stat.st_atime_ns, stat.st_mtime_ns + 1_000_000))
    second = asset_texture(doc, "atlas")
    assert second is not first and second.pixels[0, 0, :3].tolist() == [1, 2, 3]


def test_a_texture_that_cannot_be_loaded_shows_the_placeholder_and_says_why(tmp_path):
    doc = atlas_document(tmp_path)
    doc.apply_patch({("assets", "gone"): Asset("image", "gone.png"),
                     ("objects", "a"): billboard("A", asset="gone"),
                     ("objects", "m"): SceneObject("M", kind="mesh", data={"mesh": {"primitive": "plane"},
                                                                         "texture": {"asset": "nowhere"}})})
    frame = build_frame(doc, 0.0, CAMERA)
    assert frame.billboards[0].image is PLACEHOLDER_TEXTURE
    assert frame.meshes[0].texture.image is PLACEHOLDER_TEXTURE
    assert any("'a'" in p and "gone.png" in p and "does not exist" in p for p in frame.problems)
    assert any("'m'" in p and "'nowhere' is not an asset" in p for p in frame.problems)


def test_batches_check_their_arrays():
    image = PLACEHOLDER_TEXTURE
    with pytest.raises(ValueError, match=r"frames must be in 0\.\.0"):
        BillboardBatch.from_arrays(image, [[0, 0, 0]], [[1, 1]], [1], [0], [0.0], [[1, 1, 1, 1]])
    with pytest.raises(ValueError, match=r"shape \(n, 19\)"):
        BillboardBatch(image, np.zeros((2, 5), np.float32))
    with pytest.raises(ValueError, match="blend_mode must be one of alpha, additive"):
        BillboardBatch(image, np.zeros((0, 19), np.float32), blend_mode="screen")
