"""Images: numpy arrays written as PNG or JPEG by the library's encoders, shown by Jupyter."""
import os

import numpy as np

from . import _ugvr
from ._errors import FormatError, UsageError, translated

__all__ = ["Image", "write_image"]


def _eight_bit(array, background=(0.0, 0.0, 0.0), alpha=False):
    """(H, W, 3|4) uint8 from an 8-bit image, or from a float32 premultiplied (H, W, 4) render over `background`."""
    if isinstance(array, Image):
        return array.array
    a = np.asarray(array)
    if a.ndim != 3 or a.shape[0] == 0 or a.shape[1] == 0:
        raise UsageError.from_parts(None, None, f"image: expected shape (H, W, 3) or (H, W, 4), got {a.shape}")
    if a.dtype == np.uint8:
        if a.shape[2] not in (3, 4):
            raise UsageError.from_parts(None, None, f"image: expected 3 or 4 channels, got {a.shape[2]}")
        return np.ascontiguousarray(a)
    if a.dtype in (np.float32, np.float64) and a.shape[2] == 4:
        return _ugvr.to_image8(np.ascontiguousarray(a, np.float32), tuple(background), bool(alpha))
    raise UsageError.from_parts(None, None, f"image: expected uint8 (H, W, 3|4) or float32 (H, W, 4), got {a.dtype} {a.shape}")


def write_image(image, path, *, quality=90, background=(0.0, 0.0, 0.0), alpha=False):
    """Writes an image as PNG or JPEG, by the extension (.png, .jpg, .jpeg), whole or not at all.

    `image`: an Image, an 8-bit (H, W, 3|4) array, or a float32 (H, W, 4) render (put over `background`;
    alpha=True keeps its opacity in a PNG). `quality`: JPEG, 1..100."""
    path = os.fspath(path)
    ext = os.path.splitext(path)[1].lower()
    a = _eight_bit(image, background, alpha)
    with translated(FormatError):
        if ext == ".png":
            _ugvr.write_png(a, path)
        elif ext in (".jpg", ".jpeg"):
            if not 1 <= int(quality) <= 100:
                raise UsageError.from_parts(None, None, f"quality {quality}: expected 1..100")
            _ugvr.write_jpeg(a, path, int(quality))
        else:
            raise UsageError.from_parts(path, None, f"unknown extension {ext or '(none)'}: expected .png, .jpg or .jpeg")


class Image:
    """An 8-bit image, row 0 on top: ``.array`` is (H, W, 3) RGB or (H, W, 4) RGBA uint8. ``np.asarray(img)``
    gives the array, ``img.save(path)`` writes it, and a Jupyter cell shows it (``_repr_png_``)."""

    def __init__(self, array):
        self.array = _eight_bit(array)

    @property
    def width(self):
        return self.array.shape[1]

    @property
    def height(self):
        return self.array.shape[0]

    @property
    def shape(self):
        return self.array.shape

    def __array__(self, dtype=None, copy=None):
        return self.array if dtype is None else self.array.astype(dtype)

    def save(self, path, quality=90):
        write_image(self, path, quality=quality)

    def to_png(self):
        """The PNG file's bytes (the same bytes `ugvr render -o -` writes)."""
        return _ugvr.encode_png(self.array)

    def _repr_png_(self):
        return self.to_png()

    def __repr__(self):
        return f"ugvr.Image({self.width}x{self.height}, {'RGBA' if self.array.shape[2] == 4 else 'RGB'})"
