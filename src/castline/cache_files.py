"""Cache entries that survive faults: written whole or not at all, checked when read.

Every cache castline keeps in :func:`castline.user_cache.cache_dir` (Mitsuba
references, converted environment maps, meshes) and every study table it
writes as it goes goes through here:

* a file is written into a temporary file in the same folder, then renamed
  over its name (``os.replace``), so a reader, or a writer of the same key
  racing it, never sees half a file: a process killed while writing leaves
  only a stray temporary file;
* an entry holds the SHA-256 of its contents (an EXR in its header, a mesh as
  one more array), checked on every read: an entry that cannot be read or whose
  checksum does not match is a miss, reported in one warning line naming the
  file, and the caller renders it again and rewrites it;
* a cache folder that cannot be created or written is one warning line per
  process; the work then goes on without the cache.
"""

import contextlib
import hashlib
import os
import sys
from pathlib import Path

import numpy as np

from castline.errors import CastlineError
from castline.user_cache import cache_dir

ENTRY_FORMAT = 2
"""In every cache key: entries an older castline wrote without a checksum are never read (nor warned about)."""
CHECKSUM = "castline:sha256"  # the EXR header attribute that holds an image entry's checksum
_reported = set()  # cache folders whose write failure was reported (one line each per process)


def warn(message):
    """Print ``castline: warning: <message>`` on stderr."""
    print(f"castline: warning: {message}", file=sys.stderr, flush=True)


def write_atomically(path, write):
    """Create ``path`` whole or not at all: ``write(temporary)`` fills a file in its folder, then it is renamed.

    Parameters
    ----------
    path : Path
    write : callable
        Called with the temporary file's Path (same folder and suffix as ``path``).

    Raises
    ------
    OSError
        When the folder cannot be created or written (nothing is left behind).
    """
    import tempfile  # only when an entry is written: its import is milliseconds of every warm render

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=f".tmp{path.suffix}")
    os.close(handle)
    temporary = Path(name)
    try:
        write(temporary)
        os.replace(temporary, path)
    finally:
        with contextlib.suppress(OSError):
            temporary.unlink(missing_ok=True)


def store_entry(path, write):
    """:func:`write_atomically` for a cache entry: returns whether it was stored.

    A cache that cannot be written is one warning line per cache folder and process.
    """
    try:
        write_atomically(path, write)
        return True
    except (OSError, CastlineError) as error:
        root = cache_dir()
        if root not in _reported:
            _reported.add(root)
            reason = getattr(error, "strerror", None) or error
            warn(f"cannot write the cache folder {root} ({reason}): working without the cache")
        return False


def discard(path, reason):
    """One warning that the entry ``path`` is treated as a miss, and the file removed where it can be."""
    warn(f"cache entry {path} {reason}: rendering it again")
    with contextlib.suppress(OSError):
        Path(path).unlink()


def pixel_digest(image):
    """SHA-256 hex digest of an image's shape and float32 values."""
    image = np.ascontiguousarray(image, np.float32)
    return hashlib.sha256(repr(image.shape).encode() + image.tobytes()).hexdigest()


def write_image_entry(path, image):
    """Store ``image`` ((h, w, c) float) as the EXR ``path`` with its :func:`pixel_digest`; returns whether stored."""
    from castline.film import write_image

    image = np.ascontiguousarray(image, np.float32)
    return store_entry(path, lambda temporary: write_image(temporary, image,
                                                                metadata={CHECKSUM: pixel_digest(image)}))


def read_image_entry(path):
    """The (h, w, c) float32 image of the entry ``path``, or None: absent, unreadable or not what was stored."""
    import OpenImageIO as oiio

    from castline.film import open_image

    path = Path(path)
    if not path.is_file():
        return None
    buffer = open_image(path)
    image = None if buffer.has_error else np.asarray(buffer.get_pixels(oiio.FLOAT), np.float32)
    if buffer.has_error:
        return discard(path, f"cannot be read ({_first_line(buffer.geterror())})")
    stored = buffer.spec().get_string_attribute(CHECKSUM)
    if not stored or stored != pixel_digest(image):
        return discard(path, "does not match its checksum")
    return image


def _first_line(text):
    return (text.strip().splitlines() or ["unknown error"])[0]


def arrays_digest(arrays):
    """SHA-256 hex digest of named arrays: their names, dtypes, shapes and bytes."""
    h = hashlib.sha256()
    for name in sorted(arrays):
        array = np.ascontiguousarray(arrays[name])
        h.update(f"{name}:{array.dtype.str}:{array.shape};".encode())
        h.update(array.tobytes())
    return h.hexdigest()


ARRAYS_SUFFIX = ".arrays"
"""The suffix of a named-arrays entry: ``.npy`` records one after another, read in order."""


def write_arrays_entry(path, arrays):
    """Store named arrays as the entry ``path`` (an :data:`ARRAYS_SUFFIX` file); returns whether stored.

    The file is ``.npy`` records one after another: the names (a unicode
    array), each array in that order, then their :func:`arrays_digest` as
    bytes.  Reading them back takes no zip archive (an ``.npz``'s zipfile
    import and directory cost a warm render of two cached meshes 7 ms).
    """
    digest = np.frombuffer(bytes.fromhex(arrays_digest(arrays)), np.uint8)

    def write(temporary):
        with open(temporary, "wb") as file:
            for array in (np.array(list(arrays), dtype=str), *arrays.values(), digest):
                np.save(file, array, allow_pickle=False)

    return store_entry(path, write)


def read_arrays_entry(path):
    """The named arrays of the entry ``path`` (a dict), or None: absent, unreadable or not what was stored."""
    path = Path(path)
    if not path.is_file():
        return None
    try:
        with open(path, "rb") as file:
            names = np.load(file, allow_pickle=False)
            arrays = {str(name): np.load(file, allow_pickle=False) for name in names}
            digest = np.load(file, allow_pickle=False)
    except (OSError, ValueError, EOFError) as error:
        return discard(path, f"cannot be read ({_first_line(str(error))})")
    if digest.tobytes().hex() != arrays_digest(arrays):
        return discard(path, "does not match its checksum")
    return arrays


def cached_arrays(path, build):
    """The named arrays of the entry ``path``, or, on a miss, ``build()``'s (a dict), stored there."""
    arrays = read_arrays_entry(path)
    if arrays is None:
        arrays = build()
        write_arrays_entry(path, arrays)
    return arrays
