"""Playback in the editor: the viewport's quality while playing (the "While playing" preference),
full quality again on stop, and one evaluation of the document per time shown."""

from __future__ import annotations

import collections

import pytest
from PySide6.QtCore import QSettings, Qt

from animeditor.core.curves.curve import Curve
from animeditor.core.target import format_target
from animeditor.gui.app.preferences import FAST_PLAYBACK_CHOICES, Preferences, PreferencesDialog
from animeditor.gui.viewport.viewport import FAST_PLAYBACK_SCALE, MSAA_SAMPLES
from .editor_fixtures import editor_env, make_window, scene_document  # noqa: F401 - fixtures

pytestmark = pytest.mark.gui


def animated_document():
    doc = scene_document()
    patch = {}
    for oid, prop, comp in (("ball", "location", 1), ("box", "rotation_euler", 1)):
        target = format_target(oid, prop, comp)
        patch[("curves", target)] = Curve.from_arrays(target, key_ids=["a", "b"], times=[0.0, 2.0], values=[0.0, 3.0])
    doc.apply_patch(patch)
    return doc


def _device_size(viewport) -> tuple[int, int]:
    ratio = viewport.devicePixelRatioF()
    return max(1, round(viewport.width() * ratio)), max(1, round(viewport.height() * ratio))


def _space(window, qtbot):
    window.viewport.setFocus()
    qtbot.keyClick(window, Qt.Key.Key_Space)


def _painted_after(viewport, qtbot, count: int) -> None:
    qtbot.waitUntil(lambda: viewport.paint_count > count, timeout=5000)


def test_playing_on_software_gl_draws_at_half_size_without_msaa_and_stopping_restores_full_quality(
        make_window, qtbot):
    window = make_window(animated_document())
    vp = window.viewport
    qtbot.waitUntil(lambda: vp.last_render is not None, timeout=5000)
    qtbot.wait(100)   # the docks take their sizes once shown
    assert vp.software_gl, "the tests run on llvmpipe"
    assert window.editor_context.fast_playback == "auto"   # the default preference
    w, h = _device_size(vp)
    assert vp.last_render == (w, h, MSAA_SAMPLES), "a still picture is multisampled at full size"
    still = vp.grabFramebuffer()
    _space(window, qtbot)
    assert window.playback.playing and vp.playing
    count = vp.paint_count
    _painted_after(vp, qtbot, count + 1)
    w, h = _device_size(vp)
    assert vp.last_render == (round(w * FAST_PLAYBACK_SCALE), round(h * FAST_PLAYBACK_SCALE), 0)
    _space(window, qtbot)
    assert not window.playback.playing and not vp.playing
    count = vp.paint_count
    _painted_after(vp, qtbot, count)
    assert vp.last_render == (*_device_size(vp), MSAA_SAMPLES), "the frame left on screen is full quality"
    # The last frame is exactly what a full-quality repaint of that time gives.
    stopped = vp.grabFramebuffer()
    vp.update()
    _painted_after(vp, qtbot, vp.paint_count)
    assert vp.grabFramebuffer() == stopped
    assert stopped.size() == still.size()


def test_the_preference_off_keeps_full_quality_while_playing(make_window, qtbot):
    window = make_window(animated_document())
    window.apply_preferences(Preferences(fast_playback="off"))
    vp = window.viewport
    assert window.editor_context.fast_playback == "off" and vp.fast_playback == "off"
    _space(window, qtbot)
    count = vp.paint_count
    _painted_after(vp, qtbot, count + 1)
    assert vp.playing and vp.last_render == (*_device_size(vp), MSAA_SAMPLES)
    _space(window, qtbot)
    # "on" is fast even on hardware GL: pretend the renderer were one.
    window.apply_preferences(Preferences(fast_playback="on"))
    vp.software_gl = False
    _space(window, qtbot)
    count = vp.paint_count
    _painted_after(vp, qtbot, count + 1)
    assert vp.last_render[2] == 0 and vp.last_render[0] < _device_size(vp)[0]
    _space(window, qtbot)
    window.apply_preferences(Preferences(fast_playback="auto"))
    _space(window, qtbot)
    count = vp.paint_count
    _painted_after(vp, qtbot, count + 1)
    assert vp.last_render == (*_device_size(vp), MSAA_SAMPLES), "auto on hardware GL: full quality"
    _space(window, qtbot)


def test_the_while_playing_preference_is_chosen_stored_and_loaded(qtbot, tmp_path):
    settings = QSettings(str(tmp_path / "prefs.ini"), QSettings.Format.IniFormat)
    assert Preferences.load(settings).fast_playback == "auto"
    dialog = PreferencesDialog(Preferences())
    qtbot.addWidget(dialog)
    dialog.show()
    combo = dialog.fast_playback
    assert [combo.itemData(i) for i in range(combo.count())] == list(FAST_PLAYBACK_CHOICES)
    assert combo.currentData() == "auto"
    combo.setFocus()
    qtbot.keyClick(combo, Qt.Key.Key_End)   # the last choice: full quality
    prefs = dialog.preferences()
    assert prefs.fast_playback == "off"
    prefs.store(settings)
    settings.sync()
    assert Preferences.load(QSettings(str(tmp_path / "prefs.ini"), QSettings.Format.IniFormat)).fast_playback == "off"
    settings.setValue("playback/fast_playback", "sometimes")   # a hand-edited file: the default
    assert Preferences.load(settings).fast_playback == "auto"


def test_one_playback_tick_evaluates_the_document_once_per_time(make_window, qtbot, monkeypatch):
    import animeditor.core.evaluate as evaluate_module
    import animeditor.render.build as build_module

    window = make_window(animated_document())
    window.selection.select_objects(["ball"])      # the properties panel and the inspector show it
    qtbot.wait(50)
    calls = collections.Counter()
    evaluate = evaluate_module.evaluate

    def counting(document, time_s, *args, **kwargs):
        calls[(id(document), float(time_s))] += 1
        return evaluate(document, time_s, *args, **kwargs)

    monkeypatch.setattr(evaluate_module, "evaluate", counting)
    monkeypatch.setattr(build_module, "evaluate", counting)
    clock = [100.0]
    window.playback._clock = lambda: clock[0]
    vp = window.viewport
    _space(window, qtbot)
    shown = set()
    for step in range(1, 6):
        clock[0] += 1.0 / window.document.fps
        qtbot.waitUntil(lambda: window.document.frame == step, timeout=5000)
        shown.add(window.document.time_s)
        qtbot.waitUntil(lambda: (id(window.document), window.document.time_s) in calls, timeout=5000)
        qtbot.wait(60)   # every view's refresh and paint of that time
    _space(window, qtbot)
    assert len(shown) == 5
    evaluated = {t: n for (doc_id, t), n in calls.items() if t in shown}
    assert evaluated == {t: 1 for t in shown}, f"evaluations per time shown: {evaluated}"


def test_a_second_loop_of_playback_evaluates_nothing_and_an_edit_evaluates_again(make_window, qtbot, monkeypatch):
    import animeditor.core.evaluate as evaluate_module

    doc = animated_document()
    doc.apply_patch({("settings", "frame_end"): 4})   # frames 0..4, looping
    window = make_window(doc)
    calls = collections.Counter()
    evaluate = evaluate_module.evaluate

    def counting(document, time_s, *args, **kwargs):
        calls[float(time_s)] += 1
        return evaluate(document, time_s, *args, **kwargs)

    monkeypatch.setattr(evaluate_module, "evaluate", counting)
    clock = [100.0]
    window.playback._clock = lambda: clock[0]
    vp = window.viewport
    _space(window, qtbot)
    for step in range(1, 11):   # two loops: 1 2 3 4 0 1 2 3 4 0
        looked_up = vp.poses.hits + vp.poses.misses
        clock[0] += 1.0 / doc.fps
        qtbot.waitUntil(lambda: doc.frame == step % 5 and vp.poses.hits + vp.poses.misses > looked_up, timeout=5000)
    _space(window, qtbot)
    assert vp.poses.hits >= 5
    # Frame 0 was drawn (evaluated) before counting began; frames 1-4 once each, however many loops.
    assert all(n == 1 for n in calls.values()) and set(calls) >= {f / doc.fps for f in range(1, 5)}, calls
    # An edit bumps the revision: the frame shown is evaluated again.
    target = format_target("ball", "location", 1)
    before = calls[doc.time_s]
    doc.apply_patch({("curves", target): Curve.from_arrays(target, key_ids=["a"], times=[0.0], values=[7.0])})
    count = vp.paint_count
    qtbot.waitUntil(lambda: vp.paint_count > count, timeout=5000)
    assert calls[doc.time_s] == before + 1


def test_the_pose_cache_keeps_the_newest_poses_of_one_document():
    from animeditor.core.document import Document
    from animeditor.gui.viewport.pose_cache import PoseCache

    cache = PoseCache(size=2)
    doc, other = Document(), Document()
    made = []

    def make(label):
        return lambda: made.append(label) or label

    assert cache.get(doc, 0.0, 0, make("a")) == "a"
    assert cache.get(doc, 0.0, 0, make("again")) == "a"
    assert cache.get(doc, 0.0, 1, make("pending changed")) == "pending changed"
    assert cache.get(doc, 1.0, 0, make("b")) == "b"          # the oldest ("a") goes
    assert cache.get(doc, 0.0, 0, make("a2")) == "a2"
    assert cache.get(other, 1.0, 0, make("other")) == "other" and len(cache) == 1
    assert made == ["a", "pending changed", "b", "a2", "other"]
    with pytest.raises(ValueError):
        PoseCache(size=0)
