"""Rendering: pure-numpy draw lists (RenderFrame, camera, build_frame); OpenGL lives only in ``render.gl``.

``build`` (``build_frame(document, time_s, camera) -> RenderFrame``), ``frame`` (the draw-list
values), ``camera`` (the orbit camera), ``mesh_cache`` (primitive and file meshes, cached for
``build`` and ``morph_build``), ``morph_build`` / ``morph_draw`` and ``texture_build`` /
``texture_draw`` (morphs and textures in the draw list), ``skin_build`` / ``skin_draw`` (skinned meshes:
the CPU reference, ``SkinBinding``, the weight view), ``bone_draw`` (bones, ``bone_segments`` for
picking), ``gimbal_rig`` and ``ortho_view`` (the
inspector's gimbal geometry, 2-D views), ``offline`` (frames to files through the headless context), ``onion`` (onion-skin ghosts of an object
at other times: the viewport's, never an export's).

May import: io, core (and ``render.gl`` from ``offline`` only). Imported by: gui, cli.
"""
