"""glTF 2.0 out and in: export, import and their pieces.

Export: ``export`` (a Document as ``.glb``/``.gltf``), ``scene`` (nodes, meshes, materials, cameras),
``motion`` (an object's channels), ``pieces`` / ``channels`` (exact sampler keys where glTF can say
it, sampled where not), ``modifiers`` (pose modifiers as functions of time), ``morph_export``,
``texture_export`` (KHR_texture_transform); ``export`` also holds the report (approximations and
their measured errors). ``skins``: glTF skins both ways (skins and joints → armature objects, bone
channels and ``data["skin"]``; armatures → joint nodes, ``skins``, JOINTS/WEIGHTS).
Import: ``importer`` (a file as a project), ``import_animation``, ``mesh_assets`` (meshes as
single-mesh ``.glb`` assets, their skin attributes, materials), ``morph_targets`` (meshes with their
targets), ``read`` (reading files back: the whole JSON checked first (``validate_gltf``: indices,
counts, node trees, uris), files read only from inside the glTF file's folder). ``buffer`` (the
writing side: buffer views, accessors, the GLB and data-URI containers) is shared by both.

May import: ``core``, ``io.project``, ``io.media`` and ``io``'s top-level modules. Imported by:
``io.media.morph_import``, render (morph meshes from ``.glb``), the gui and the cli.
"""
