"""Type stubs of the Rust extension module `phong._phong` (crates/phong-py/src)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, os.PathLike[str]]

AOV_NAMES: list[str]
__version__: str
BUILD_PROFILE: str

class Mesh:
    """A triangle mesh (immutable: operations such as `phong.simplify` return a new one)."""

    def __init__(
        self,
        vertices: npt.ArrayLike,
        faces: npt.ArrayLike,
        normals: Optional[npt.ArrayLike] = None,
        uvs: Optional[npt.ArrayLike] = None,
        materials: Optional[Sequence[dict[str, Any]]] = None,
        face_materials: Optional[npt.ArrayLike] = None,
    ) -> None:
        """`vertices` (N, 3) floats, `faces` (M, 3) integer indices (counter-clockwise seen
        from the front), optional `normals` (N, 3) and `uvs` (N, 2); optional `materials`
        (dicts as `Mesh.materials` gives them) and `face_materials` (M,) indices into them, -1
        for none (optional with one material). ValueError for a wrong shape or dtype, a NaN or
        infinite value, an index outside the vertices or the materials, an unknown material
        key or a value out of range."""
    @staticmethod
    def load(path: _Path) -> Mesh:
        """Reads an OBJ (+MTL), PLY, STL, glTF or GLB file (FileNotFoundError, ValueError)."""
    @staticmethod
    def from_trimesh(mesh: Any) -> Mesh:
        """A trimesh.Trimesh's vertices, faces and per-vertex texture coordinates."""
    @property
    def vertices(self) -> npt.NDArray[np.float32]:
        """(N, 3) float32 positions (a copy)."""
    @property
    def faces(self) -> npt.NDArray[np.int32]:
        """(M, 3) int32 triangles (a copy)."""
    @property
    def normals(self) -> Optional[npt.NDArray[np.float32]]:
        """(N, 3) float32 normals, or None."""
    @property
    def uvs(self) -> Optional[npt.NDArray[np.float32]]:
        """(N, 2) float32 texture coordinates, or None."""
    @property
    def materials(self) -> list[dict[str, Any]]:
        """The file's materials: name, color, ambient_color, specular_color, ka, kd, ks,
        shininess, texture (None or source, width, height, texels (H, W, 3) uint8, wrap)."""
    @property
    def face_materials(self) -> Optional[npt.NDArray[np.int32]]:
        """(M,) int32 index into `materials` per face, -1 for none; None when no face has one."""
    @property
    def source(self) -> Optional[Path]:
        """The file the mesh was loaded from, or None."""
    @property
    def vertex_count(self) -> int: ...
    @property
    def triangle_count(self) -> int: ...
    def info(self) -> dict[str, Any]:
        """What `phong info` prints: vertices, triangles, bounds_min, bounds_max, closed,
        manifold, degenerate_triangles, seam_vertices."""
    def save(self, path: _Path) -> None:
        """Writes the mesh in the format its extension names, atomically."""

class SceneCore:
    """A checked scene, its folder and its meshes (wrapped by `phong.Scene`)."""

    @staticmethod
    def load(path: _Path) -> SceneCore: ...
    @staticmethod
    def default_scene() -> SceneCore: ...
    @staticmethod
    def for_mesh(mesh: Mesh) -> SceneCore: ...
    @staticmethod
    def from_json(text: str, base_dir: _Path) -> SceneCore: ...
    def replaced(self, text: str) -> SceneCore: ...
    def attach_mesh(self, mesh: Mesh) -> str: ...
    def attach_mesh_as(self, name: str, mesh: Mesh) -> None: ...
    def attached_meshes(self) -> list[tuple[str, Mesh]]: ...
    @property
    def base_dir(self) -> Path: ...
    def to_json(self) -> str: ...
    def to_toml(self) -> str: ...

def render(
    scene: SceneCore,
    width: Optional[int] = None,
    height: Optional[int] = None,
    samples: Optional[int] = None,
    aovs: list[str] = ...,
    threads: Optional[int] = None,
) -> dict[str, npt.NDArray[Any]]:
    """`final` and each term asked for, as NumPy arrays (see `phong.render`)."""

def render_png(
    scene: SceneCore,
    width: Optional[int] = None,
    height: Optional[int] = None,
    samples: Optional[int] = None,
    threads: Optional[int] = None,
) -> bytes:
    """The final image's PNG bytes, as `phong render` writes them."""

def render_stats(
    scene: SceneCore,
    width: Optional[int] = None,
    height: Optional[int] = None,
    samples: Optional[int] = None,
    threads: Optional[int] = None,
) -> dict[str, Any]:
    """Counts and milliseconds per stage of one frame (`phong render --stats`)."""

def encode_png(pixels: npt.NDArray[np.uint8], srgb: bool) -> bytes:
    """PNG bytes of an (H, W, 3) uint8 image by the library's encoder."""

def simplify(
    mesh: Mesh,
    ratio: Optional[float] = None,
    *,
    triangles: Optional[int] = None,
    max_error: Optional[float] = None,
    lock_boundary: bool = False,
) -> Mesh:
    """Quadric edge collapse to `ratio` of the triangles or to `triangles`."""
