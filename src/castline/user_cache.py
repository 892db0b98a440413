"""The user's cache folder: Mitsuba references, converted environment maps, primitive meshes."""

import os
from pathlib import Path


def cache_dir():
    """``$XDG_CACHE_HOME/castline``, else ``~/.cache/castline``."""
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "castline"
