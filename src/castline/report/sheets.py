"""Comparison sheets: the two pipelines' images side by side with their difference."""

import numpy as np


def comparison_sheet(path, comparison, *, title):
    """Write a PNG sheet: ray cast | rasterized | difference heat map | visibility disagreements.

    Parameters
    ----------
    path : str or Path
    comparison : castline.compare.Comparison
    title : str
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ray, ras = comparison.raycast, comparison.raster
    k, height, width = ray.samples.shape
    differ = ((ray.samples.prim_id != ras.samples.prim_id) | (ray.samples.object_id != ras.samples.object_id))
    differ_pixels = differ.reshape(k, height, width).any(axis=0)
    fig, axes = plt.subplots(1, 4, figsize=(16, 4.6), constrained_layout=True)
    for ax, result, name in ((axes[0], ray, "ray cast"), (axes[1], ras, "rasterized")):
        image = result.image
        stage, seconds = next(item for item in result.timings.items() if item[0].startswith("visibility"))
        label = f"{name} ({seconds * 1e3:.0f} ms {stage})"
        ax.imshow(np.clip(image, 0, 1), interpolation="nearest")
        ax.set_title(label)
    heat = axes[2].imshow(comparison.difference.max(axis=2), cmap="magma", interpolation="nearest")
    axes[2].set_title(f"|difference| (max {comparison.max_difference:.3g})")
    fig.colorbar(heat, ax=axes[2], shrink=0.8)
    axes[3].imshow(differ_pixels, cmap="gray_r", interpolation="nearest")
    axes[3].set_title(f"visibility differs: {comparison.differing_samples} samples,\n"
                      f"{comparison.unexplained_samples} unexplained")
    for ax in axes:
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle(f"{title}\ntimes exclude numba compilation ({comparison.warm_up_seconds:.1f} s before the renders)")
    fig.savefig(path, dpi=80)
    plt.close(fig)
