"""The ``castline`` command ends a render without the interpreter's teardown, its output and status whole."""

import os
import subprocess
import sys

from conftest import FLAT_BOX, camera_toml


def command(*args, cwd, stdout=subprocess.PIPE):
    """``castline ARGS`` as the console script runs it (``castline.cli:console``), stdout and stderr piped and
    buffered as a user's are (without PYTHONUNBUFFERED, which CI shells may set)."""
    env = {name: value for name, value in os.environ.items() if name != "PYTHONUNBUFFERED"}
    return subprocess.run([sys.executable, "-c", "import sys; from castline.cli import console; sys.exit(console())",
                           *map(str, args)], stdout=stdout, stderr=subprocess.PIPE, text=True, timeout=300, cwd=cwd,
                          env=env)


def test_01_a_piped_render_prints_every_line_and_writes_every_file(write_scene, tmp_path):
    scene = write_scene(camera_toml(width=32, height=24) + FLAT_BOX)
    run = command("render", scene, "--pipeline", "both", "--no-progress", cwd=tmp_path)
    lines = run.stdout.splitlines()
    assert run.returncode == 0 and run.stderr == "", run.stderr
    # block-buffered into the pipe: only a flush before the quick exit keeps these
    assert lines[0].endswith("scene-sheet.png") and lines[-1].startswith("timings exclude the first render's")
    for role in ("raycast", "scanline", "diff", "sheet"):
        assert (tmp_path / "out" / f"scene-{role}.png").stat().st_size > 0


def test_02_a_failed_render_keeps_its_status_and_its_one_line(tmp_path):
    run = command("render", tmp_path / "missing.toml", "--no-progress", cwd=tmp_path)
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr.count("\n") == 1 and run.stderr.startswith("castline: error: ") and "missing.toml" in run.stderr


def test_03_other_commands_end_normally_with_their_status(tmp_path):
    run = command("compare", tmp_path / "missing.toml", cwd=tmp_path)
    assert run.returncode == 2 and "missing.toml" in run.stderr


def test_04_output_that_cannot_be_written_is_an_error_and_a_gone_reader_is_141(write_scene, tmp_path):
    scene = write_scene(camera_toml(width=32, height=24) + FLAT_BOX)
    with open("/dev/full", "w") as full:  # every write fails: no space left
        run = command("plan", scene, cwd=tmp_path, stdout=full)
    assert run.returncode == 2
    assert run.stderr.startswith("castline: error: cannot write the standard output") and run.stderr.count("\n") == 1
    read, write = os.pipe()
    os.close(read)  # the reader is gone before the first line
    try:
        run = command("plan", scene, cwd=tmp_path, stdout=write)
    finally:
        os.close(write)
    assert run.returncode == 141 and run.stderr == ""
    with open("/dev/full", "w") as full:  # and a command that ends normally: its interpreter's exit tries no more
        run = command("scenes", cwd=tmp_path, stdout=full)
        other = command("stress", "--list", cwd=tmp_path, stdout=full)
    for done in (run, other):  # one line, whether the write failed in the command or in the last flush
        assert done.returncode == 2 and done.stderr.count("\n") == 1, done.stderr
        assert done.stderr.startswith("castline: error: ") and "No space left" in done.stderr

