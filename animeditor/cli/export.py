"""``animeditor export``, ``import`` and ``render``: glTF and BVH out and in, and frames to images or video.

    animeditor export PROJECT -o OUT.glb|OUT.gltf
    animeditor export PROJECT -o OUT.bvh [--armature ID] [--action NAME]
    animeditor import IN.glb|IN.gltf -o PROJECT.animproj
    animeditor import IN.bvh -o PROJECT.animproj [--rotations euler|quaternion] [--scale F] [--up y|z]
    animeditor render PROJECT -o OUT [--frames A:B] [--size 1280x720] [--camera NAME]

``render``'s OUT is a folder of PNGs (``frame_0001.png`` ... by scene frame), a ``.gif`` or an
``.mp4``; a progress bar goes to stderr and Ctrl-C stops it, keeping the frames written so far.
Reports (approximations, warnings) go to stdout; errors are one line on stderr (exit 1 bad input,
2 bad usage), as for every subcommand. ``export`` and ``render`` first read every mesh and image the
project uses (``render.build.check_assets``) and refuse a project with an unusable one, naming the first.
"""

from __future__ import annotations

import re
import signal
import sys
from pathlib import Path


def add_subparsers(sub) -> None:
    """Add the three subcommands to the ``animeditor`` parser's subparsers."""
    export = sub.add_parser("export", help="write the project as glTF 2.0 (.glb binary or .gltf JSON) or an "
                                           "armature's motion as BVH (.bvh)")
    export.add_argument("project")
    export.add_argument("-o", "--output", required=True, help="OUT.glb, OUT.gltf or OUT.bvh (in a folder that exists)")
    export.add_argument("--armature", help="BVH: the armature to write (id or name; default: the only one)")
    export.add_argument("--action", help="BVH: the action to write (name or id; default: what the project plays)")
    export.set_defaults(handler=cmd_export)
    imp = sub.add_parser("import", help="make a project from a glTF 2.0 file (meshes written beside it) or a BVH "
                                        "motion capture file")
    imp.add_argument("gltf", metavar="input", help="IN.glb, IN.gltf or IN.bvh")
    imp.add_argument("--rotations", choices=("euler", "quaternion"),
                     help="BVH: bone rotations as Euler curves in each joint's channel order (default) or "
                          "quaternion tracks")
    imp.add_argument("--scale", help="BVH: length unit, multiplies offsets and positions (e.g. 0.01: cm to m)")
    imp.add_argument("--up", choices=("y", "z"), help="BVH: the file's up axis (default y; z converts a Z-up file)")
    imp.add_argument("-o", "--output", required=True,
                     help="PROJECT.animproj (in a folder that exists; meshes and images go beside it)")
    imp.set_defaults(handler=cmd_import)
    render = sub.add_parser("render", help="render frames to a folder of PNGs, a .gif or an .mp4")
    render.add_argument("project")
    render.add_argument("-o", "--output", required=True,
                        help="a folder of PNG frames (made if missing), OUT.gif or OUT.mp4; its parent folder must exist")
    render.add_argument("--frames", help="FIRST:LAST scene frames, LAST included (default: the frame range)")
    render.add_argument("--size", default="1280x720", help="WIDTHxHEIGHT in pixels (default 1280x720)")
    render.add_argument("--camera", help="a camera object's id or name (default: the saved view)")
    render.set_defaults(handler=cmd_render)


def check_output_folder(output: str, input_error) -> None:
    """The rule of every ``-o``: the folder the output goes into must exist (nothing is made above it)."""
    folder = Path(output).expanduser().absolute().parent
    if not folder.is_dir():
        what = "is not a folder" if folder.exists() else "does not exist"
        raise input_error(f"cannot write {output}: the folder {folder} {what}")


def _errors():
    from animeditor.cli.common import InputError, UsageError

    return InputError, UsageError


def refuse_asset_problems(doc, project: str, input_error) -> None:
    """Read every mesh and image the project uses (render.build.check_assets, into the renderer's caches):
    an unusable one is one error line naming the first problem; warnings (textures shrunk to the
    size cap) are printed on stderr, once."""
    from animeditor.render.build import check_assets

    problems, warnings = check_assets(doc)
    for w in warnings:
        print(f"animeditor: warning: {project}: {w}", file=sys.stderr)
    if problems:
        more = f" (and {len(problems) - 1} more; run 'animeditor check')" if len(problems) > 1 else ""
        raise input_error(f"{project}: {problems[0]}{more}")


def cmd_export(args) -> int:
    from animeditor.cli.common import load_or_fail as _load
    from animeditor.io.gltf.export import SUFFIXES, export_gltf

    input_error, usage_error = _errors()
    if Path(args.output).suffix.lower() == ".bvh":
        return _export_bvh(args)
    if args.armature is not None or args.action is not None:
        raise usage_error("animeditor export: --armature and --action are for BVH output (-o OUT.bvh)")
    if Path(args.output).suffix.lower() not in SUFFIXES:
        raise usage_error(f"animeditor export: -o expects a .glb or .gltf file (or .bvh: an armature's motion); "
                          f"got {args.output!r}")
    doc = _load(args.project)
    check_output_folder(args.output, input_error)
    refuse_asset_problems(doc, args.project, input_error)
    try:
        report = export_gltf(doc, args.output)
    except OSError as exc:
        raise input_error(f"{args.output}: cannot write ({exc.strerror or exc})") from None
    for line in report.lines():
        print(line)
    return 0


def cmd_import(args) -> int:
    from animeditor.io.gltf.read import GltfFormatError
    from animeditor.io.gltf.importer import import_gltf_project

    input_error, usage_error = _errors()
    if Path(args.output).suffix.lower() != ".animproj":
        raise usage_error(f"animeditor import: -o expects a .animproj project file; got {args.output!r}")
    bvh = Path(args.gltf).suffix.lower() == ".bvh"
    if not bvh and (args.rotations, args.scale, args.up) != (None, None, None):
        raise usage_error("animeditor import: --rotations, --scale and --up are for BVH files (IN.bvh)")
    if not Path(args.gltf).is_file():
        raise input_error(f"{args.gltf}: no such file")
    check_output_folder(args.output, input_error)
    if bvh:
        return _import_bvh(args, input_error, usage_error)
    try:
        report = import_gltf_project(args.gltf, args.output)
    except (GltfFormatError, ValueError, KeyError, IndexError, TypeError) as exc:
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        raise input_error(f"{args.gltf}: cannot import ({message})") from None
    except OSError as exc:
        raise input_error(f"cannot write the project ({exc.strerror or exc})") from None
    for line in report.lines():
        print(line)
    return 0


def _import_bvh(args, input_error, usage_error) -> int:
    from animeditor.io.bvh.importer import import_bvh_project
    from animeditor.io.bvh.reader import BvhFormatError

    scale = 1.0
    if args.scale is not None:
        try:
            scale = float(args.scale)
        except ValueError:
            scale = float("nan")
        if not (scale > 0.0 and scale < float("inf")):
            raise usage_error(f"animeditor import: --scale expects a positive number like 0.01; got {args.scale!r}")
    try:
        report = import_bvh_project(args.gltf, args.output, rotations=args.rotations or "euler", scale=scale,
                                    up=args.up or "y")
    except BvhFormatError as exc:
        raise input_error(str(exc)) from None
    except ValueError as exc:
        raise input_error(f"{args.gltf}: cannot import ({exc})") from None
    except OSError as exc:
        raise input_error(f"cannot write the project ({exc.strerror or exc})") from None
    for line in report.lines():
        print(line)
    return 0


def _export_bvh(args) -> int:
    from animeditor.cli.common import load_or_fail as _load
    from animeditor.io.bvh.writer import BvhExportError, export_bvh

    input_error, _ = _errors()
    doc = _load(args.project)
    check_output_folder(args.output, input_error)
    try:
        report = export_bvh(doc, args.output, armature=args.armature, action=args.action)
    except BvhExportError as exc:
        raise input_error(f"{args.project}: {exc}") from None
    except OSError as exc:
        raise input_error(f"{args.output}: cannot write ({exc.strerror or exc})") from None
    for line in report.lines():
        print(line)
    return 0


def _parse_size(text: str, usage_error) -> tuple[int, int]:
    m = re.fullmatch(r"\s*(\d+)\s*[xX×]\s*(\d+)\s*", text or "")
    if not m or not (0 < int(m.group(1)) <= 16384 and 0 < int(m.group(2)) <= 16384):
        raise usage_error(f"animeditor render: --size expects WIDTHxHEIGHT in pixels like 1280x720; got {text!r}")
    return int(m.group(1)), int(m.group(2))


def _parse_frame_span(text: str | None, usage_error) -> tuple[int, int] | None:
    if text is None:
        return None
    m = re.fullmatch(r"\s*(-?\d+)\s*:\s*(-?\d+)\s*", text)
    if not m or int(m.group(2)) < int(m.group(1)):
        raise usage_error(f"animeditor render: --frames expects FIRST:LAST whole frames with LAST >= FIRST "
                          f"like 0:48; got {text!r}")
    return int(m.group(1)), int(m.group(2))


def cmd_render(args) -> int:
    from tqdm import tqdm

    from animeditor.cli.common import load_or_fail as _load
    from animeditor.io.media.image_export import ExportError, output_kind

    input_error, usage_error = _errors()
    width, height = _parse_size(args.size, usage_error)
    span = _parse_frame_span(args.frames, usage_error)
    try:
        output_kind(args.output)
    except ExportError as exc:
        raise usage_error(f"animeditor render: {exc}") from None
    doc = _load(args.project)
    check_output_folder(args.output, input_error)
    refuse_asset_problems(doc, args.project, input_error)
    from animeditor.render.offline import find_camera, frame_numbers, render_to_file

    try:
        camera = find_camera(doc, args.camera) if args.camera is not None else None
    except ValueError as exc:
        raise input_error(str(exc)) from None
    frames = frame_numbers(doc, span)
    bar = tqdm(total=len(frames), unit="frame", file=sys.stderr, desc="render", leave=True)
    written = [0]

    def on_frame(_index: int) -> None:
        written[0] += 1
        bar.update(1)

    # Ctrl-C asks the frame loop to stop after the frame in hand: a KeyboardInterrupt raised inside
    # a GL or ctypes call would surface as another error (ctypes wraps it in ArgumentError).
    interrupted = []
    previous = signal.signal(signal.SIGINT, lambda *_: interrupted.append(True))
    try:
        from animeditor.render.gl.context import GLUnavailableError

        try:
            render_to_file(doc, args.output, frames, width, height, camera, on_frame=on_frame,
                           cancel=lambda: bool(interrupted))
        except GLUnavailableError as exc:
            raise input_error(f"cannot render: {exc}") from None
        except (ExportError, OSError) as exc:
            raise input_error(f"{args.output}: {exc}") from None
    finally:
        signal.signal(signal.SIGINT, previous)
    bar.close()
    if interrupted:
        print(f"animeditor: interrupted; {written[0]} of {len(frames)} frames written to {args.output}",
              file=sys.stderr)
        return 130
    print(f"{args.output}: {written[0]} frames, {width}x{height}")
    return 0


__all__ = ["add_subparsers", "cmd_export", "cmd_import", "cmd_render", "refuse_asset_problems"]
