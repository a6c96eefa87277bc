"""``phong.render``: a scene to NumPy arrays."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Optional, Union, overload

import numpy as np

from . import _phong
from ._image import Image
from ._scene import Scene

Rendered = dict[str, Union[Image, np.ndarray]]


def _core(scene: Union[Scene, _phong.Mesh]) -> _phong.SceneCore:
    if isinstance(scene, Scene):
        return scene._core
    if isinstance(scene, _phong.Mesh):
        return Scene.for_mesh(scene)._core
    raise TypeError(f"render takes a phong.Scene or a phong.Mesh, got {type(scene).__name__}")


@overload
def render(
    scene: Union[Scene, _phong.Mesh],
    width: Optional[int] = None,
    height: Optional[int] = None,
    samples: Optional[int] = None,
    aovs: tuple[()] = (),
    threads: Optional[int] = None,
) -> Image: ...


@overload
def render(
    scene: Union[Scene, _phong.Mesh],
    width: Optional[int] = None,
    height: Optional[int] = None,
    samples: Optional[int] = None,
    aovs: Sequence[str] = ...,
    threads: Optional[int] = None,
) -> Rendered: ...


def render(
    scene: Union[Scene, _phong.Mesh],
    width: Optional[int] = None,
    height: Optional[int] = None,
    samples: Optional[int] = None,
    aovs: Sequence[str] = (),
    threads: Optional[int] = None,
) -> Union[Image, Rendered]:
    """Renders a scene (or a mesh, framed as ``phong render --mesh`` frames it).

    ``width``, ``height`` and ``samples`` (1, 4, 8, 16) override the scene's ``[render]``
    keys, as the CLI's flags do; ``threads`` is the number of worker threads (None: one per
    core); the image is the same for any thread count, and the same pixels ``phong render``
    writes. The GIL is released while drawing.

    Returns the final image as an :class:`Image` (an ``(H, W, 3)`` uint8 NumPy array). With
    ``aovs`` (names of per-term images: ambient, diffuse, specular, unlit, normal, depth,
    depth_linear, shadow, or ``"all"``) returns a dict: ``"final"`` and each term; the colour
    terms are ``(H, W, 3)`` uint8 Images (the pixels of ``phong render --aov``'s PNGs),
    ``depth`` is ``(H, W)`` float32 window depth (1 = far, where nothing is drawn),
    ``depth_linear`` the ``(H, W)`` float32 distance along the view axis from the near plane
    (0) to the far plane (1), and ``shadow`` ``(H, W)`` float32 visibility in [0, 1].

    Raises ``ValueError`` (an argument out of range, a scene that cannot be built) or
    ``FileNotFoundError`` (a mesh or texture file that is not there), with the CLI's message.
    """
    if isinstance(aovs, str):
        aovs = [part for part in aovs.split(",") if part]
    core = _core(scene)
    arrays = _phong.render(core, width, height, samples, list(aovs), threads)
    srgb = core_is_srgb(scene)
    images: Rendered = {}
    for name, array in arrays.items():
        images[name] = Image(array, srgb) if array.ndim == 3 else array
    if not aovs:
        final = images["final"]
        assert isinstance(final, Image)
        return final
    return images


def core_is_srgb(scene: Union[Scene, _phong.Mesh]) -> bool:
    """Whether the scene's images are sRGB-encoded."""
    if isinstance(scene, Scene):
        return bool(scene._data()["render"]["encoding"] == "srgb")
    return False


def render_stats(
    scene: Union[Scene, _phong.Mesh],
    width: Optional[int] = None,
    height: Optional[int] = None,
    samples: Optional[int] = None,
    threads: Optional[int] = None,
) -> dict[str, Any]:
    """Renders a scene once and returns what ``phong render --stats`` prints: the triangle,
    fragment and sample counts, and ``ms``, the milliseconds of each stage and their total."""
    return _phong.render_stats(_core(scene), width, height, samples, threads)


def render_png(
    scene: Union[Scene, _phong.Mesh],
    width: Optional[int] = None,
    height: Optional[int] = None,
    samples: Optional[int] = None,
    threads: Optional[int] = None,
) -> bytes:
    """Renders a scene straight to the PNG file bytes ``phong render`` writes for it (the same
    bytes, without a NumPy array in between)."""
    return _phong.render_png(_core(scene), width, height, samples, threads)
