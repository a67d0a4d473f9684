import pytest

from animeditor.core.target import Target, format_target, parse_target


@pytest.mark.parametrize("text, expected", [
    ("ball/location[0]", Target("ball", "location", 0)),
    ("face/morph_weight[smile]", Target("face", "morph_weight", "smile")),
    ("fire/flipbook_frame", Target("fire", "flipbook_frame", None)),
    ("my object.001/scale[2]", Target("my object.001", "scale", 2)),
])
def test_parse_and_format_round_trip(text, expected):
    assert parse_target(text) == expected
    assert format_target(expected.object_id, expected.property, expected.component) == text


@pytest.mark.parametrize("bad", ["", "ball", "ball/", "/location", "ball/location[", "ball/loc ation",
                                 "a/b/c", "ball/location[]", "ball/1abc"])
def test_bad_targets_say_what_a_target_looks_like(bad):
    with pytest.raises(ValueError, match="object/property"):
        parse_target(bad)
