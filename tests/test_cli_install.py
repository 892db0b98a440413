"""castline installed, not cloned (issue 26): the shipped scenes work from any folder.

The fast tests run this session's install (editable in development: the scenes resolve to the
repository's ``scenes/``).  The slow ones build a wheel once (``pip wheel . --no-deps``; it
compiles the C++ core), install it with ``--no-deps`` into a fresh venv and run the installed
``castline`` from an empty folder.  The venv reuses this interpreter's dependencies through a
``.pth`` file that lists their site-packages folders as plain lines: ``--system-site-packages``
would also run those folders' own ``.pth`` hooks, and where castline was installed editable into
the base interpreter (as CI does) its finder would answer ``import castline`` before the wheel.
"""

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

from castline import cli, load_scene, shipped_scenes
from conftest import FLAT_BOX, camera_toml

ROOT = Path(__file__).resolve().parents[1]
SMALL = ("--width", "32", "--height", "24", "--no-progress")


def test_01_shipped_scenes_are_the_repository_scenes():
    # This checkout's install (editable or not) holds exactly the files of scenes/.
    assert shipped_scenes.names() == sorted(p.stem for p in (ROOT / "scenes").glob("*.toml"))
    folder = shipped_scenes.folder()
    for path in (ROOT / "scenes").rglob("*"):
        if path.is_file():
            assert (folder / path.relative_to(ROOT / "scenes")).read_bytes() == path.read_bytes(), path


def test_02_render_without_a_scene_renders_the_default_from_any_folder(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["render", *SMALL]) == 0
    out = capsys.readouterr().out
    assert "out/default-sheet.png" in out
    assert {p.name for p in (tmp_path / "out").iterdir()} == {
        "default-raycast.png", "default-scanline.png", "default-diff.png", "default-sheet.png"}


def test_03_a_shipped_scene_is_named_without_a_path(tmp_path, capsys, monkeypatch):
    # mirror-sphere names environments/sky.exr relative to its file: that must resolve too.
    monkeypatch.chdir(tmp_path)
    assert cli.main(["render", "mirror-sphere", "--pipeline", "raycast", "-o", "m.png", *SMALL]) == 0
    assert (tmp_path / "m.png").is_file()
    assert cli.main(["plan", "mirror-sphere.toml"]) == 0
    assert "mirror-sphere.toml" in capsys.readouterr().out


@pytest.mark.parametrize("name", ["mirror-sphere", "mirror-sphere.toml"])
def test_04_a_path_wins_over_a_shipped_scene(tmp_path, capsys, monkeypatch, name):
    monkeypatch.chdir(tmp_path)
    (tmp_path / name).write_text(camera_toml() + FLAT_BOX)
    assert cli.main(["plan", name]) == 0
    assert capsys.readouterr().out.startswith(f"scene: {name} ")


def test_05_shipped_scene_shown_relative_to_the_working_directory(monkeypatch):
    # Run from the repository root (the README's first command), titles keep saying scenes/default.toml.
    monkeypatch.chdir(shipped_scenes.folder().parent)
    assert shipped_scenes.resolve(None) == Path("scenes") / "default.toml"
    assert load_scene(shipped_scenes.resolve("wireframe")).source == Path("scenes") / "wireframe.toml"


# --- the non-editable install ------------------------------------------------------------------------


def _run(argv, **kwargs):
    run = subprocess.run([str(a) for a in argv], capture_output=True, text=True, **kwargs)
    assert run.returncode == 0, f"{argv}: {run.stdout}\n{run.stderr}"
    return run


def _wheel(folder):
    """Build castline's wheel from this checkout into ``folder`` (its own build folder: the repository's
    build/ stays the editable install's)."""
    isolation = [] if importlib.util.find_spec("scikit_build_core") is None else ["--no-build-isolation"]
    _run([sys.executable, "-m", "pip", "wheel", ROOT, "--no-deps", "-q", "-w", folder, *isolation,
          f"-Cbuild-dir={folder / 'build'}"], timeout=1200)
    (wheel,) = folder.glob("castline-*.whl")
    return wheel


def _site_folders():
    """This interpreter's site-packages folders (its venv's and, where it reuses them, the base's): the
    dependencies, never a source tree an editable install put on ``sys.path``."""
    return [p for p in sys.path if Path(p).name in ("site-packages", "dist-packages") and Path(p).is_dir()]


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(bin folder of a fresh venv holding the wheel, its environment, an empty working folder)."""
    base = tmp_path_factory.mktemp("install")
    wheel = _wheel(base / "wheel")
    env_dir = base / "venv"
    python = env_dir / "bin" / "python"
    subprocess.run([getattr(sys, "_base_executable", sys.executable), "-m", "venv", env_dir],
                   check=True, timeout=300)
    purelib = _run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).stdout.strip()
    (Path(purelib) / "castline-test-dependencies.pth").write_text("".join(f"{p}\n" for p in _site_folders()))
    _run([python, "-m", "pip", "install", "-q", "--no-deps", "--no-index", "--ignore-installed", wheel],
         timeout=600)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV", "SKBUILD_EDITABLE_SKIP")}
    env["PATH"] = f"{env_dir / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    env["XDG_CACHE_HOME"] = str(base / "cache")  # a new user's empty cache
    empty = base / "empty"
    empty.mkdir()
    return env_dir / "bin", env, empty


@pytest.mark.slow
def test_06_the_installed_package_is_the_wheel(installed):
    bin_dir, env, empty = installed
    run = _run([bin_dir / "python", "-c", "import castline, castline.shipped_scenes as s; "
                "print(castline.__file__); print(s.folder())"], env=env, cwd=empty, timeout=300)
    package, scenes = run.stdout.splitlines()
    assert Path(package).is_relative_to(bin_dir.parent), package
    assert Path(scenes) == Path(package).parent / "scenes"


@pytest.mark.slow
def test_07_installed_render_without_a_scene(installed):
    bin_dir, env, empty = installed
    _run([bin_dir / "castline", "render", "--no-progress"], env=env, cwd=empty, timeout=1200)
    for role in ("raycast", "scanline", "diff", "sheet"):
        assert (empty / "out" / f"default-{role}.png").stat().st_size > 0, role


@pytest.mark.slow
def test_08_installed_scenes_lists_them(installed):
    bin_dir, env, empty = installed
    lines = _run([bin_dir / "castline", "scenes"], env=env, cwd=empty, timeout=300).stdout.splitlines()
    assert [line.split()[0] for line in lines] == sorted(p.stem for p in (ROOT / "scenes").glob("*.toml"))
    assert all(len(line.split("  ", 1)) == 2 for line in lines)


@pytest.mark.slow
def test_09_installed_render_of_a_named_scene(installed):
    bin_dir, env, empty = installed
    _run([bin_dir / "castline", "render", "mirror-sphere", "--no-progress"], env=env, cwd=empty, timeout=1200)
    assert (empty / "out" / "mirror-sphere-sheet.png").stat().st_size > 0
