"""Image-order visibility: rays from the inverse of the shared matrices, Embree hits."""

from castline.raycast.trace import camera_rays, trace_primary

__all__ = ["camera_rays", "trace_primary"]
