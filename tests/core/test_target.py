import pytest

from animeditor.core.target import Target, format_target, parse_target, target_object_id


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
    with pytest.raises(ValueError, match="object/property"):  # again: errors are not cached away
        parse_target(bad)


@pytest.mark.parametrize("bad", [None, 3, ["ball/location[0]"]])
def test_a_target_that_is_not_a_string_is_a_value_error(bad):
    with pytest.raises(ValueError, match="object/property"):
        parse_target(bad)


def test_the_parse_is_cached_and_its_result_immutable():
    assert parse_target("ball/location[1]") is parse_target("ball/location[1]")
    with pytest.raises(AttributeError):
        parse_target("ball/location[1]").component = 2


@pytest.mark.parametrize("text, expected", [
    ("ball/location[0]", "ball"), ("face/morph_weight[smile]", "face"), ("my object.001/scale", "my object.001"),
    # malformed: what the path meant to name (a file check reports a missing object beside it)
    ("ball/loc ation", "ball"), ("a/b/c", "a"), ("ball/", "ball"), ("/location", ""),
    # names no object
    ("ball", None), ("", None), (None, None), (7, None),
])
def test_target_object_id(text, expected):
    assert target_object_id(text) == expected
