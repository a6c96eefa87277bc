"""phong: the Phong reflection model on an exact CPU z-buffer rasterizer, from Python.

Meshes render to NumPy arrays with no GL context, no GPU and no display::

    import phong
    scene = phong.Scene.load("scene.toml")          # or phong.Scene.default()
    scene.camera.fov_y = 30                         # every key of a scene file is editable
    image = phong.render(scene, width=512, height=512)  # (512, 512, 3) uint8, GIL released
    open("out.png", "wb").write(image.png())        # the bytes `phong render` writes

``phong.Mesh`` loads mesh files or takes NumPy arrays; ``phong.simplify`` reduces one;
``phong.batch.render_many`` renders many frames on a process pool or a Ray cluster.
"""

from __future__ import annotations

from . import _phong, batch
from ._image import Image
from ._phong import AOV_NAMES, Mesh, __version__, simplify
from ._render import render, render_png, render_stats
from ._scene import Scene, Table, TableList

__all__ = [
    "AOV_NAMES",
    "Image",
    "Mesh",
    "Scene",
    "Table",
    "TableList",
    "__version__",
    "batch",
    "render",
    "render_png",
    "render_stats",
    "simplify",
]

