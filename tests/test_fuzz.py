"""Fuzz: seeded mutations of every scene in scenes/ end in one short error line or a finite image.

Each case copies one shipped scene (and its mesh files) into its own folder and applies one to
three mutations: a dropped key, a value of the wrong type, an extreme or non-finite number, a
number scaled by 1e-300..1e300, -1 or 0, a vector of the wrong length, an unknown key, a bad
choice, a mesh file swapped for a truncated, garbage, empty or corrupted one (OBJ, PLY, STL,
.asc), or the file itself truncated; some cases add CLI flags.  ``castline render`` then runs in-process at 24 x 18 (the file's own size is still
validated when it loads) and must either exit 2 with exactly one ``castline: error:`` line, or
exit 0 with nothing on stderr and finite EXR images.  Case ``k`` is seeded with ``fuzz-k``, so a
failure's id reproduces it.
"""

import copy
import json
import math
import random
import time
import tomllib
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from castline.cli import main
from castline.film import read_image
from castline.meshes import PRIMITIVE_PARAMETERS

SCENES = sorted((Path(__file__).resolve().parents[1] / "scenes").glob("*.toml"))
CASES_PER_SCENE = 30
EXTREMES = [1e308, -1e308, 1e-300, -1e-300, 0, 0.0, -1, 10**30, -(10**30), 2**63, 2**64, 10**400,
            math.nan, math.inf, -math.inf, 1e12 * 1.5, 32769, 4097]
FACTORS = [1e-300, 1e-12, 1e-6, 1e-3, 1e3, 1e6, 1e12, 1e300, -1, 0]
WRONG_TYPES = ["text", "", True, [], {}, [1, 2], {"x": 1}, 7, 0.5]
MESH_SUFFIXES = [".obj", ".ply", ".stl", ".asc"]
FLAG_VALUES = {"--spp": [1, 4, 5, 6, 9, 0, -1, 10**6], "--pipeline": ["raycast", "scanline", "both"],
               "--raster": ["scanline", "lee"], "--wireframe": ["overlay", "only"]}


def toml_value(value):
    """One-line TOML for a parsed value (tables inline, keys quoted)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return "nan" if math.isnan(value) else {math.inf: "inf", -math.inf: "-inf"}.get(value, repr(value))
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(map(toml_value, value)) + "]"
    return "{" + ", ".join(f"{json.dumps(k)} = {toml_value(v)}" for k, v in value.items()) + "}"


def toml_text(data):
    return "".join(f"{json.dumps(key)} = {toml_value(value)}\n" for key, value in data.items())


def containers(data, path=()):
    """Every (path, dict or list) in ``data``, ``data`` itself first."""
    found = [(path, data)]
    items = data.items() if isinstance(data, dict) else enumerate(data)
    for key, value in items:
        if isinstance(value, (dict, list)):
            found += containers(value, path + (key,))
    return found


def slots(data):
    """Every (container, key) holding a value."""
    return [(c, k) for _, c in containers(data) for k in (c if isinstance(c, dict) else range(len(c)))]


def is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


@cache
def mesh_export(suffix):
    if suffix == ".asc":
        return (SCENES[0].parent / "pyramid.asc").read_bytes()
    import trimesh

    data = trimesh.creation.box(extents=[1.0, 1.5, 2.0]).export(file_type=suffix[1:])
    return data if isinstance(data, bytes) else data.encode()


def mesh_bytes(rng, suffix):
    """A valid, truncated, garbage, empty, byte-flipped or number-replaced mesh file."""
    data = mesh_export(suffix)
    kind = rng.choice(["valid", "truncated", "garbage", "empty", "flipped", "number"])
    if kind == "truncated":
        return data[: rng.randrange(len(data))]
    if kind == "garbage":
        return bytes(rng.randrange(256) for _ in range(rng.randrange(1, 400)))
    if kind == "empty":
        return b""
    if kind == "flipped":
        data = bytearray(data)
        for _ in range(rng.randint(1, 8)):
            data[rng.randrange(len(data))] = rng.randrange(256)
        return bytes(data)
    if kind == "number" and suffix in (".obj", ".asc"):
        tokens = data.split(b" ")
        numeric = [i for i, t in enumerate(tokens) if t.strip().replace(b".", b"").lstrip(b"-").isdigit()]
        if numeric:
            i = rng.choice(numeric)
            tokens[i] = rng.choice([b"1e308", b"-1e308", b"nan", b"inf", b"1e-300", b"1e400", b"x"])
        return b" ".join(tokens)
    return data


def mutate(rng, data, folder):
    """Apply one random mutation to ``data`` in place; returns its description."""
    op = rng.choice(["drop", "type", "extreme", "extreme", "scale", "scale", "scale", "scale", "length", "unknown",
                     "choice", "mesh", "mesh"])
    if op == "drop":
        container, key = rng.choice(slots(data))
        del container[key]
        return f"drop {key!r}"
    if op == "type":
        container, key = rng.choice(slots(data))
        container[key] = copy.deepcopy(rng.choice(WRONG_TYPES))
        return f"{key!r} = {container[key]!r}"
    if op in ("extreme", "scale", "length"):
        numeric = [(c, k) for c, k in slots(data) if is_number(c[k])]
        if not numeric:
            return "no numbers"
        container, key = rng.choice(numeric)
        if op == "scale":
            factor = rng.choice(FACTORS)
            container[key] = factor * container[key] if factor else 0
            return f"{key!r} = {container[key]!r}"
        if op == "extreme" or not isinstance(container, list):
            container[key] = rng.choice(EXTREMES)
            return f"{key!r} = {container[key]!r}"
        if rng.random() < 0.5:
            container.append(rng.choice([1, 0.5, -2]))
        else:
            container.pop()
        return f"vector of length {len(container)}"
    if op == "unknown":
        tables = [c for _, c in containers(data) if isinstance(c, dict)]
        rng.choice(tables)["colour"] = 1
        return "unknown key"
    if op == "choice":
        strings = [(c, k) for c, k in slots(data) if isinstance(c[k], str)]
        container, key = rng.choice(strings)
        container[key] = rng.choice(["fisheye", "", "GZ", container[key] + " "])
        return f"{key!r} = {container[key]!r}"
    objects = [o for o in data.get("objects", []) if isinstance(o, dict)]
    if not objects:
        return "no objects"
    obj = rng.choice(objects)
    for key in PRIMITIVE_PARAMETERS.get(obj.pop("primitive", None), ()):
        obj.pop(key, None)
    suffix = rng.choice(MESH_SUFFIXES)
    name = f"mesh{rng.randrange(1000)}{suffix}"
    (folder / name).write_bytes(mesh_bytes(rng, suffix))
    obj["mesh"] = name
    return f"mesh {name}"


def make_case(index, folder):
    """Write case ``index`` into ``folder``: (scene path, CLI flags, description)."""
    rng = random.Random(f"fuzz-{index}")
    source = SCENES[index % len(SCENES)]
    asc = mesh_bytes(rng, ".asc") if rng.random() < 0.3 else mesh_export(".asc")
    (folder / "pyramid.asc").write_bytes(asc)  # the mesh of gzrender-asc.toml
    path = folder / source.name
    text = source.read_text()
    if rng.random() < 0.1:
        path.write_text(text[: rng.randrange(len(text))])
        return path, [], f"{source.name} truncated"
    data = tomllib.loads(text)
    done = [mutate(rng, data, folder) for _ in range(rng.choice([1, 1, 1, 2, 3]))]
    path.write_text(toml_text(data))
    flags = []
    if rng.random() < 0.3:
        flag = rng.choice(["--spp", "--pipeline", "--raster", "--wireframe"])
        flags = [flag, str(rng.choice(FLAG_VALUES[flag]))]
    return path, flags, f"{source.name}: {'; '.join(done)} {' '.join(flags)}"


@pytest.mark.parametrize("index", range(CASES_PER_SCENE * len(SCENES)))
def test_mutated_scene_is_one_error_line_or_a_finite_image(index, tmp_path, capfd):
    path, flags, description = make_case(index, tmp_path)
    out = tmp_path / "out" / "x.exr"
    start = time.perf_counter()
    try:
        status = main(["render", str(path), "--no-progress", "--width", "24", "--height", "18", "-o", str(out),
                       *flags])
    except BaseException as error:  # anything escaping main is a crash
        pytest.fail(f"{description}: {type(error).__name__}: {error}")
    seconds = time.perf_counter() - start
    err = capfd.readouterr().err
    assert seconds < 60, f"{description}: took {seconds:.1f} s"  # a hang guard: a cold first case compiles 20 s
    if status == 0:  # success prints nothing on stderr but one warning line per clamped material
        for line in err.splitlines():
            assert line.startswith(f"castline: warning: {path}: materials."), f"{description}: stderr {err!r}"
        images = sorted(out.parent.glob("*.exr"))
        assert images, description
        for image in images:
            assert np.isfinite(read_image(image)).all(), f"{description}: {image.name} is not finite"
    else:
        assert status == 2, f"{description}: status {status}, stderr {err!r}"
        lines = err.splitlines()  # clamping warnings (read before the error), then one error line
        assert all(line.startswith(f"castline: warning: {path}: materials.") for line in lines[:-1]), err
        error = lines[-1] + "\n"
        assert error.startswith("castline: error: ") and err.endswith(error), f"{description}: {err!r}"
        assert "Traceback" not in err and len(error) < 500, f"{description}: {err!r}"
