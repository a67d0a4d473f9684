"""Media files: meshes, images and flipbook atlases in; rendered frames out.

``meshes`` (OBJ, PLY, STL, OFF, glTF into core ``Mesh`` values, validated as read: the only trimesh
import), ``textures`` (images and atlases: Pillow; decompression bombs refused, the texture size cap),
``image_export`` (PNG sequences, GIF, MP4),
``morph_import`` (morph states from several files, blend shapes from glTF).

May import: ``core``, ``io.gltf`` (glTF morph targets) and ``io``'s top-level modules. Imported by:
``io.gltf``, ``io.project``'s users, render, the gui and the cli.
"""
