"""animeditor: a desktop keyframe-animation editor.

Layers (one direction only): ``core`` <- ``io`` <- ``render`` (<- ``render.gl``) <- ``gui`` <- ``cli``.
"""

__version__ = "0.1.0"
