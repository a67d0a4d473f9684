"""A plain ``pip install .``: the wheel alone (no editable install, no source tree) gives a working program.

The wheel is built from a copy of the package's files, installed into a fresh venv whose only other
packages are this environment's dependencies (on a path entry, so no editable-install hook runs),
and its ``animeditor`` command is run from a folder outside the source tree on a copy of an example.
"""

import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow


def _run(cmd, cwd, env, timeout=300):
    return subprocess.run([str(c) for c in cmd], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    base = tmp_path_factory.mktemp("wheel")
    source = base / "source"
    source.mkdir()
    for name in ("pyproject.toml", "setup.py", "README.md"):
        shutil.copy2(ROOT / name, source / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
    shutil.copytree(ROOT / "animeditor", source / "animeditor", ignore=ignore)
    shutil.copytree(ROOT / "resources", source / "resources", ignore=ignore)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    built = _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", base / "dist",
                  source], cwd=base, env=env)
    assert built.returncode == 0, built.stdout + built.stderr
    (wheel,) = (base / "dist").glob("animeditor-*.whl")
    venv = base / "venv"
    made = _run([sys.executable, "-m", "venv", venv], cwd=base, env=env)
    assert made.returncode == 0, made.stderr
    python = venv / "bin" / "python"
    purelib = Path(_run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"], base, env).stdout.strip())
    # This environment's dependencies (numpy, PySide6, trimesh, ...) as plain path entries: .pth files inside
    # them are not processed, so the editable install of the source tree stays invisible.
    deps = {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}
    (purelib / "zz_test_dependencies.pth").write_text("\n".join(sorted(deps)) + "\n")
    inst = _run([python, "-m", "pip", "install", "-q", "--no-deps", "--no-index", wheel], cwd=base, env=env)
    assert inst.returncode == 0, inst.stdout + inst.stderr
    work = base / "elsewhere"
    shutil.copytree(ROOT / "examples", work / "examples", ignore=shutil.ignore_patterns("make_*.py", "__pycache__"))
    return venv, work, env


def test_the_wheel_holds_the_resources_and_the_program_uses_them(installed):
    venv, work, env = installed
    probe = _run([venv / "bin" / "python", "-c",
                  "import animeditor, animeditor.resource_files as r; print(animeditor.__file__); print(r.resource_root())"],
                 work, env)
    assert probe.returncode == 0, probe.stderr
    package_file, root = probe.stdout.split()
    assert Path(package_file).is_relative_to(venv), package_file
    assert Path(root) == Path(package_file).parent / "resources"
    assert (Path(root) / "schema" / "project.schema.json").is_file()
    assert (Path(root) / "shaders" / "mesh.vert").is_file()


def test_check_sample_render_and_export_run_from_the_wheel(installed):
    venv, work, env = installed
    exe = venv / "bin" / "animeditor"
    project = work / "examples" / "showcase.animproj"
    env = dict(env, PYOPENGL_PLATFORM="egl", EGL_PLATFORM="surfaceless")
    check = _run([exe, "check", project], work, env)
    assert check.returncode == 0 and check.stdout.strip().endswith(": ok"), check.stdout + check.stderr
    sample = _run([exe, "sample", project, "--times", "-0.5,0,1", "--objects"], work, env)
    assert sample.returncode == 0 and '"channels"' in sample.stdout, sample.stderr
    render = _run([exe, "render", project, "-o", work / "frames", "--frames", "0:1", "--size", "64x48"], work, env)
    assert render.returncode == 0, render.stderr
    assert sorted(p.name for p in (work / "frames").iterdir()) == ["frame_0000.png", "frame_0001.png"]
    export = _run([exe, "export", project, "-o", work / "showcase.glb"], work, env)
    assert export.returncode == 0, export.stderr
    assert (work / "showcase.glb").read_bytes()[:4] == b"glTF"
