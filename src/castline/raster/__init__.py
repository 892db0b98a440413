"""Object-order visibility: clip, cull, LEE or scan-line traversal, z-buffer (numba)."""

from castline.raster.pipeline import rasterize

__all__ = ["rasterize"]
