"""``phong.Image``: a rendered image, an ordinary NumPy array that Jupyter displays."""

from __future__ import annotations

from typing import Any, Optional

import numpy as np

from . import _phong


class Image(np.ndarray):
    """An ``(H, W, 3)`` uint8 image, row 0 at the top: a NumPy array (a subclass of
    ``numpy.ndarray``; ``numpy.asarray(image)`` is the plain array) that also knows its
    encoding and shows itself in Jupyter.

    :attr:`srgb` says whether the codes are sRGB-encoded (the scene's
    ``render.encoding``); :meth:`png` gives the PNG file bytes ``phong render`` writes for
    these pixels. Arrays computed from an image (slices, sums) are Images too, but only one
    of shape ``(H, W, 3)`` and dtype uint8 has a PNG form.
    """

    srgb: bool

    def __new__(cls, pixels: Any, srgb: bool = False) -> Image:
        image = np.asarray(pixels).view(cls)
        image.srgb = bool(srgb)
        return image

    def __array_finalize__(self, obj: Optional[np.ndarray]) -> None:
        self.srgb = bool(getattr(obj, "srgb", False))

    def png(self) -> bytes:
        """The PNG file of the image (the library's encoder: the bytes ``phong render``
        writes for a final image of these pixels). ``ValueError`` unless the array is
        ``(H, W, 3)`` uint8."""
        if self.dtype != np.uint8 or self.ndim != 3 or self.shape[2] != 3:
            raise ValueError(
                f"only an (H, W, 3) uint8 image has a PNG form, got {self.shape} {self.dtype}"
            )
        return _phong.encode_png(np.ascontiguousarray(self.view(np.ndarray)), self.srgb)

    def _repr_png_(self) -> Optional[bytes]:
        """Jupyter shows the image (arrays of another shape or dtype fall back to text)."""
        try:
            return self.png()
        except ValueError:
            return None

    def __reduce__(self) -> tuple[Any, ...]:
        return (Image, (np.asarray(self), self.srgb))
