"""The shading library both pipelines share: interpolation, lights, the classic model."""
