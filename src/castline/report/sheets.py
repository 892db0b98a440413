"""Comparison sheets: the two pipelines' images side by side with their difference."""

import numpy as np


def pyplot():
    """matplotlib's pyplot on the file-only Agg backend (no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def bare(axes):
    """Images need no ticks: remove them from every axis in ``axes`` (an array of axes)."""
    for ax in np.ravel(axes):
        ax.set_xticks([])
        ax.set_yticks([])


def comparison_sheet(path, comparison, *, title):
    """Write a PNG sheet: ray cast | rasterized | difference heat map | visibility disagreements.

    Parameters
    ----------
    path : str or Path
    comparison : castline.compare.Comparison
    title : str
    """
    plt = pyplot()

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
    bare(axes)
    fig.suptitle(f"{title}\ntimes exclude numba compilation ({comparison.warm_up_seconds:.1f} s before the renders)")
    fig.savefig(path, dpi=80)
    plt.close(fig)


def reference_sheet(path, comparison, *, title):
    """Write a PNG sheet: the three images, then the signed difference of every pair with a colour bar.

    Parameters
    ----------
    path : str or Path
    comparison : castline.compare_reference.ReferenceComparison
    title : str
        Scene, resolution, spp; the variant and integrator are added.
    """
    plt = pyplot()

    fig, axes = plt.subplots(2, 3, figsize=(15, 8.4), constrained_layout=True)
    labels = {"raycast": "ray cast", "scanline": "rasterized", "mitsuba": f"Mitsuba ({comparison.integrator})"}
    for ax, (name, image) in zip(axes[0], comparison.images.items()):
        seconds = comparison.seconds[name]
        timing = "from cache" if name == "mitsuba" and comparison.reference_cached else f"{seconds * 1e3:.0f} ms"
        ax.imshow(np.clip(image, 0, 1), interpolation="nearest")
        ax.set_title(f"{labels[name]}, {timing}")
    for ax, pair in zip(axes[1], comparison.pairs):
        # signed: red where b is brighter than a, blue where darker (mean over channels)
        signed = (comparison.images[pair["b"]] - comparison.images[pair["a"]]).mean(axis=2)
        limit = max(float(np.abs(signed).max()), 1e-12)
        heat = ax.imshow(signed, cmap="RdBu_r", vmin=-limit, vmax=limit, interpolation="nearest")
        fig.colorbar(heat, ax=ax, shrink=0.8)
        ax.set_title(f"{labels[pair['b']]} - {labels[pair['a']]}\nRMSE {pair['rmse']:.3g}, max {pair['max_abs']:.3g}")
    bare(axes)
    fig.suptitle(f"{title}; Mitsuba {comparison.variant}; times exclude numba compilation and the BVH build")
    fig.savefig(path, dpi=80)
    plt.close(fig)


def validation_sheet(path, validation, *, title):
    """Write a PNG: their image | castline's | signed difference heatmap, diagnoses underneath."""
    plt = pyplot()

    fig, axes = plt.subplots(1, 3, figsize=(15, 5), constrained_layout=True)
    for ax, image, label in ((axes[0], validation.theirs, "their image"), (axes[1], validation.castline, "castline")):
        ax.imshow(np.clip(image, 0, 1), interpolation="nearest")
        ax.set_title(label)
    signed = (validation.theirs - validation.castline).mean(axis=2)
    limit = max(float(np.abs(signed).max()), 1e-12)
    heat = axes[2].imshow(signed, cmap="RdBu_r", vmin=-limit, vmax=limit, interpolation="nearest")
    fig.colorbar(heat, ax=axes[2], shrink=0.8)
    axes[2].set_title(f"theirs - castline (RMSE {validation.metrics['rmse']:.3g})")
    bare(axes)
    found = "; ".join(d.name for d in validation.diagnoses) or "no diagnosis"
    fig.suptitle(f"{title}\n{found}")
    fig.savefig(path, dpi=80)
    plt.close(fig)
