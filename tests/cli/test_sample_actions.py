"""``animeditor sample --action NAME``: one action alone, by name or id; a wrong name is a clear
error listing the actions."""

import json
import subprocess
import sys
from pathlib import Path

DEMO = Path(__file__).resolve().parents[2] / "examples" / "actions_demo.animproj"


def _sample(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "animeditor", "sample", str(DEMO), *args], capture_output=True,
                          text=True, timeout=120)


def test_an_action_alone_has_its_own_channels_and_none_of_the_layers():
    walk = _sample("--frames", "0:24:12", "--action", "walk", "--objects")
    assert walk.returncode == 0, walk.stderr
    report = json.loads(walk.stdout)
    assert set(report["channels"]) == {c for c in report["channels"] if "bones[" in c}
    assert any("thigh.L" in c for c in report["channels"]) and not any("head" in c for c in report["channels"])
    layered = json.loads(_sample("--frames", "0:24:12", "--objects").stdout)
    assert layered["channels"] == {}                 # the character plays strips, no live channels
    head = lambda r: r["objects"]["character"]["bones"]["head"]["rotation_quaternion"]  # noqa: E731
    assert head(report) == [[1.0, 0.0, 0.0, 0.0]] * 3    # walk alone does not nod


def test_a_missing_action_is_one_clear_line():
    result = _sample("--times", "0", "--action", "dance")
    assert result.returncode == 1
    assert "--action 'dance': no such action; the project has: 'idle', 'walk', 'run', 'nod'" in result.stderr
    assert "Traceback" not in result.stderr
