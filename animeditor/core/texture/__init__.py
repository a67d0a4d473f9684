"""Texture animation: texture values, flipbooks, UV transforms and billboards.

``texture`` (atlas grids, image-asset settings, decoded images, an object's texture binding),
``flipbook`` (which atlas frame an object shows at a time), ``uv_transform`` (animated UV offset,
scale and rotation), ``billboard`` (camera-facing quads).

May import: numpy and the core's top-level modules. Imported by: io (images, glTF), render and the
gui's texture panel.
"""
