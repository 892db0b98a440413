"""Benchmark: castline's scan-line frame against Mesa llvmpipe and castline's ray caster.

Rows: icospheres of 5k, 82k and 330k triangles at 512x512 and 1024x1024,
classic Phong (per-sample normals, two directional lights + ambient).

* castline scanline: the whole frame (vertex stage, binning, traversal,
  sample rebuild, the same shading as the ray caster, resolve); the world-space
  mesh is prepared once, as llvmpipe's vertex buffer is uploaded once;
* llvmpipe: the same mesh and the same clip matrix, depth-tested, per-pixel
  Phong in GLSL, through moderngl (pixels read back, so the frame is done);
* castline LEE: the same frame with ``raster = "lee"`` (edge tests over each
  triangle's bounding box instead of the scan-line walk);
* castline raycast: the whole ray-cast frame (BVH built once, outside).

Then, per row, the scan-line frame's stages timed one by one, in rounds of their own after the frames'
(the frame streams the rebuild and the shading chunk by chunk; here each runs whole, on whole-frame
arrays, which timed between the frames slowed the frame after them): vertex stage, binning, traversal,
sample rebuild, shading, resolve, in ms and in ns per sample.  The machine's load average is printed
before and after: the ratios within one run are what to compare.

Set-up for llvmpipe (Debian)::

    apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri
    pip install moderngl
    # run with EGL_PLATFORM=surfaceless GALLIUM_DRIVER=llvmpipe (set below if unset)

Run: ``python comparisons/bench_raster.py [--repeats 7] [--json FILE]``.  Medians of frames
timed round-robin (so all columns see the same machine load); compile and
first-call times are kept out of the rows.
"""

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

os.environ.setdefault("EGL_PLATFORM", "surfaceless")
os.environ.setdefault("GALLIUM_DRIVER", "llvmpipe")
sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import icosphere_scene, interleaved_times, machine_line, medians_of, paired_ratio  # noqa: E402

from castline import _core, render  # noqa: E402
from castline.film import resolve  # noqa: E402
from castline.raster.pipeline import surface_samples  # noqa: E402
from castline.raster.traverse import tile_bins, traverse  # noqa: E402
from castline.render import Prepared  # noqa: E402
from castline.shading.shader import Shader  # noqa: E402

VERTEX_SHADER = """
#version 330
uniform mat4 clip_from_world;
in vec3 position;
in vec3 normal;
out vec3 v_position;
out vec3 v_normal;
void main() {
    v_position = position;
    v_normal = normal;
    gl_Position = clip_from_world * vec4(position, 1.0);
}
"""

FRAGMENT_SHADER = """
#version 330
uniform vec3 light_dir[2];
uniform vec3 light_color[2];
uniform vec3 ambient;
uniform vec3 eye;
uniform vec3 ka;
uniform vec3 kd;
uniform vec3 ks;
uniform float spec;
in vec3 v_position;
in vec3 v_normal;
out vec4 color;
void main() {
    vec3 n = normalize(v_normal);
    vec3 e = normalize(eye - v_position);
    vec3 c = ka * ambient;
    for (int k = 0; k < 2; ++k) {
        float nl = dot(n, light_dir[k]);
        float ne = dot(n, e);
        if (nl * ne <= 0.0) continue;
        vec3 m = ne > 0.0 ? n : -n;
        nl = abs(nl);
        vec3 r = 2.0 * nl * m - light_dir[k];
        float re = clamp(dot(r, e), 0.0, 1.0);
        c += kd * light_color[k] * nl + ks * light_color[k] * pow(re, spec);
    }
    color = vec4(clamp(c, 0.0, 1.0), 1.0);
}
"""


class Llvmpipe:
    """A standalone EGL context drawing castline scenes with the same clip matrix."""

    def __init__(self):
        import moderngl

        self.ctx = moderngl.create_context(standalone=True, backend="egl")
        self.renderer = self.ctx.info["GL_RENDERER"]
        self.program = self.ctx.program(vertex_shader=VERTEX_SHADER, fragment_shader=FRAGMENT_SHADER)

    def frame(self, scene, world):
        ctx, prog = self.ctx, self.program
        camera = scene.camera
        # castline's clip space has z in [0, w]: inside GL's [-w, w], so depth order is kept.
        prog["clip_from_world"].write(camera.ndc_from_world.matrix.T.astype("f4").tobytes())
        prog["light_dir"].write(np.stack([l.direction for l in scene.lights]).astype("f4").tobytes())
        prog["light_color"].write(np.stack([l.color for l in scene.lights]).astype("f4").tobytes())
        prog["ambient"].value = tuple(scene.ambient)
        prog["eye"].value = tuple(camera.eye_world)
        material = scene.materials["m"]
        prog["ka"].value, prog["kd"].value, prog["ks"].value = tuple(material.ka), tuple(material.kd), tuple(material.ks)
        prog["spec"].value = material.spec
        vertices = np.hstack([world.positions, world.normals]).astype("f4")
        vbo = ctx.buffer(vertices.tobytes())
        ibo = ctx.buffer(world.faces.astype("i4").tobytes())
        vao = ctx.vertex_array(prog, [(vbo, "3f 3f", "position", "normal")], ibo)
        fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer((camera.width, camera.height), 4, dtype="f4")],
                              depth_attachment=ctx.depth_renderbuffer((camera.width, camera.height)))

        def draw():
            fbo.use()
            ctx.enable(ctx.DEPTH_TEST)
            fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
            vao.render()
            return np.frombuffer(fbo.read(components=3, dtype="f4"), np.float32)

        return draw


STAGES = ("vertex", "binning", "traversal", "rebuild", "shading", "resolve")


def scanline_stages(scene, world):
    """The scan-line frame's stages one after another, each a callable timed by the caller: a dict of
    stage -> callable (run in STAGES order, each using the results of the ones before)."""
    camera, pattern = scene.camera, scene.render.pattern
    state = {}

    def vertex():
        state["prepared"] = prepared = Prepared(scene, world=world)
        state["tris"] = prepared.drawn

    def binning():
        state["bins"] = tile_bins(state["tris"], camera, pattern)

    def traversal():
        state["ids"] = traverse(state["tris"], camera, pattern, algorithm=scene.render.raster, bins=state["bins"])

    def rebuild():
        state["samples"] = surface_samples(*state["ids"], state["tris"], world, camera, pattern)

    def shading():
        state["colors"] = colors = np.empty((state["samples"].count, 3), np.float32)
        Shader(scene, world, state["prepared"].textures(scene), None).shade(state["samples"], colors)

    def film():
        resolve(state["colors"], pattern, state["samples"].shape, scene.render.reconstruction)

    return dict(zip(STAGES, (vertex, binning, traversal, rebuild, shading, film)))


def load_line():
    return "load average (1, 5, 15 min): " + ", ".join(f"{v:.2f}" for v in os.getloadavg())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--json", metavar="FILE", help="also write the rows (medians and ratios) as JSON")
    args = parser.parse_args()
    print(machine_line())
    print(load_line())
    print(f"raster clone: {_core.raster_clone()} (of {', '.join(_core.raster_clones())}); "
          f"shading clone: {_core.shading_clone()}")
    rows = []
    stage_lines = []
    try:
        gl = Llvmpipe()
        print(f"llvmpipe: {gl.renderer}")
    except Exception as error:  # report why the peer is missing, keep the other columns
        gl = None
        print(f"llvmpipe could not be started: {type(error).__name__}: {error}")
    header = (f"{'triangles':>9} {'size':>9} | {'scanline ms':>11} {'LEE ms':>8} {'llvmpipe ms':>11} "
              f"{'raycast ms':>10} | {'scan/llvmpipe':>13} {'scan/raycast':>12} {'LEE/scan':>8}")
    print(header)
    print("-" * len(header))
    compile_reported = False
    with tempfile.TemporaryDirectory() as tmp:
        for subdivisions in (4, 6, 7):
            for size in (512, 1024):
                scene = icosphere_scene(tmp, subdivisions=subdivisions, size=size)
                prepared = Prepared(scene)
                prepared.embree  # noqa: B018 -- BVH built once, outside the raycast timings
                world = prepared.world

                lee = scene.with_overrides(raster="lee")

                def scanline_frame():  # a fresh Prepared: the vertex stage runs every frame
                    return render(scene, pipeline="scanline", prepared=Prepared(scene, world=world))

                def lee_frame():
                    return render(lee, pipeline="scanline", prepared=Prepared(lee, world=world))

                start = time.perf_counter()
                scanline_frame()  # compile / cache load
                lee_frame()
                first_scan = time.perf_counter() - start
                start = time.perf_counter()
                render(scene, pipeline="raycast", prepared=prepared)
                first_ray = time.perf_counter() - start
                if not compile_reported:
                    print(f"first frames (one-time costs, kept out of the rows): "
                          f"scanline {first_scan:.2f} s, raycast {first_ray:.2f} s")
                    compile_reported = True
                frames = {"scanline": scanline_frame, "lee": lee_frame,
                          "raycast": lambda: render(scene, pipeline="raycast", prepared=prepared)}
                if gl is not None:
                    frames["llvmpipe"] = gl.frame(scene, world)
                    frames["llvmpipe"]()
                times = interleaved_times(frames, args.repeats)  # round-robin: the same load for all
                # the stages after the frames, in rounds of their own: each runs whole, on whole-frame arrays, and
                # timed between the frames they slowed the frame after them by half (at 5k triangles, 1024x1024)
                stages = interleaved_times({f"stage {name}": stage
                                            for name, stage in scanline_stages(scene, world).items()}, args.repeats)
                medians = medians_of({**times, **stages})
                t_scan, t_lee, t_ray = medians["scanline"], medians["lee"], medians["raycast"]
                # the ratios: medians over rounds of each round's own ratio (a drifting host moves both)
                ratio = {"scanline/raycast": paired_ratio(times, "scanline", "raycast"),
                         "lee/scanline": paired_ratio(times, "lee", "scanline"),
                         "scanline/llvmpipe": paired_ratio(times, "scanline", "llvmpipe") if gl else None}
                if gl is not None:
                    gl_cols = f"{medians['llvmpipe'] * 1e3:11.1f}", f"{ratio['scanline/llvmpipe']:13.2f}"
                else:
                    gl_cols = f"{'n/a':>11}", f"{'n/a':>13}"
                print(f"{len(prepared.world.faces):>9,} {f'{size}x{size}':>9} | {t_scan * 1e3:11.1f} "
                      f"{t_lee * 1e3:8.1f} {gl_cols[0]} {t_ray * 1e3:10.1f} | {gl_cols[1]} "
                      f"{ratio['scanline/raycast']:12.2f} {ratio['lee/scanline']:8.2f}")
                samples = scene.render.pattern.count * size * size
                stage_ms = {name: medians[f"stage {name}"] * 1e3 for name in STAGES}
                stage_lines.append(f"{len(prepared.world.faces):>9,} {f'{size}x{size}':>9} | " + " ".join(
                    f"{stage_ms[name]:6.2f} {stage_ms[name] * 1e6 / samples:5.1f}" for name in STAGES)
                    + f" | {sum(stage_ms.values()):6.2f}")
                rows.append({"triangles": int(len(prepared.world.faces)), "size": size, "medians_s": medians,
                             "ratios": ratio})
    print("times: medians of the rounds; ratios: medians of the rounds' own ratios")
    print("goal: scan/llvmpipe <= 0.7 and scan/raycast < 1 on every row")
    print("\nthe scan-line frame's stages, each run whole (medians: ms, then ns per sample; 2 threads):")
    print(f"{'triangles':>9} {'size':>9} | " + " ".join(f"{name:>12}" for name in STAGES) + f" | {'sum ms':>6}")
    print("\n".join(stage_lines))
    print(load_line())
    if args.json:
        Path(args.json).write_text(json.dumps({"machine": machine_line(), "load": os.getloadavg(),
                                               "repeats": args.repeats,
                                               "llvmpipe": gl.renderer if gl else None, "rows": rows}, indent=2))
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
