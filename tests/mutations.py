"""Mutation check: apply one convention mistake at a time to a copy of castline and run the suite.

    python tests/mutations.py             # every mutation; exit status 1 if any survives
    python tests/mutations.py --list      # names, files and expected killers
    python tests/mutations.py --check     # only check that every pattern still matches exactly once
    python tests/mutations.py --only NAME [--only NAME ...]
    python tests/mutations.py --killer-only   # run only each mutation's expected killer (no baseline)
    python tests/mutations.py --only NAME --select tests/test_x.py::test_y   # does this test kill it?

For each mutation the repository's ``src/`` and ``tests/`` (plus ``pyproject.toml``
and ``scenes/``) are copied.  The one edit is applied
(the old text must occur exactly once, else "pattern not found"), then

    python -m pytest -q -x -m "not slow" -p no:cacheprovider

runs in the copy with ``PYTHONPATH=<copy>/src``; a first probe checks that
this really imports the copy's castline, and an unmutated baseline run must
pass first (else every mutation would look killed).  A mutation is *killed*
when the suite fails; the first failing test is reported, and when it is not
the expected killer, the expected killer is also run alone to confirm that it
kills the mutation too.

The compiled core (``src/core``, C++) is built once into a persistent folder,
``build/mutations`` (a mirror of ``src/core`` and its CMake build; nanobind,
CMake and a compiler must be there, as for ``pip install --no-build-isolation``),
and every copy gets that ``castline._core``.  A mutation of a ``.cpp`` or ``.h``
file is applied to the mirror too, which is rebuilt incrementally (only what
includes the file is compiled again) for that copy alone; a mutation that does
not compile is an error, not a kill.  Children import the copy: scikit-build-core's
editable finder is turned off for them (tests/package_copy.py).

Not collected by pytest (the file name does not start with ``test``).

To add a mutation, append a dict to MUTATIONS: ``name`` (unique), ``file``
(relative to ``src/castline``, or ``core/...`` for the C++ sources, relative to
``src``), ``old`` (exact text, present once), ``new``,
``killer`` (the pytest node id expected to fail; a file or a ``-k`` free node
prefix is fine) and ``why`` (the convention it breaks).
"""

import argparse
import re
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path

from package_copy import copy_core, importing_from

MUTATIONS = [
    # --- the nine mistakes issue 6 found surviving the suite -------------------------------------
    dict(name='z-ties-keep-last', file='core/raster/depth.h',
         old='return nearer(zi, stored, maxint, mode);',
         new='return nearer(zi, stored, maxint, Mode::depth_test_last);',
         killer="tests/test_conventions.py::test_01_z_ties_keep_the_first_submitted_triangle",
         why="a sample is written only if Z_pix < Z_buffer: ties keep the first"),
    dict(name="gz6-offset-sign", file="sampling.py",
         old='SamplePattern("gz6", -GZ6_TABLE[:, :2].copy(), weights)',
         new='SamplePattern("gz6", GZ6_TABLE[:, :2].copy(), weights)',
         killer="tests/test_conventions.py::test_04_gz6_weighted_coverage_of_an_oblique_edge_is_the_table_answer",
         why="HW6 shifts the geometry by (dx, dy): the sample is at (i - dx, j - dy)"),
    dict(name="raycast-ignores-far-plane", file="core/raycast/simd/rebuild_body.h",
         old="    if (hits[l].geom_id >= 0 && before_far_plane(rebuilt.zs[l], depth))\n",
         new="    if (hits[l].geom_id >= 0)\n",
         killer="tests/test_conventions.py::test_02_nothing_beyond_the_pinhole_far_plane_is_visible",
         why="a sample is visible only below MAXINT, which removes geometry beyond a pinhole's far plane"),
    dict(name="screen-weights-inverted", file='core/shading/interpolation.h',
         old='  const double a0 = b0 * mesh.w_vertex[c[0]];\n  const double a1 = b1 * mesh.w_vertex[c[1]];\n  const double a2 = b2 * mesh.w_vertex[c[2]];\n',
         new='  const double a0 = b0 / mesh.w_vertex[c[0]];\n  const double a1 = b1 / mesh.w_vertex[c[1]];\n  const double a2 = b2 / mesh.w_vertex[c[2]];\n',
         killer="tests/test_conventions.py::test_05_screen_linear_weights_are_the_2d_screen_barycentrics",
         why="screen-linear weights are l_i = b_i w_i / sum b_j w_j (undo the perspective division)"),
    dict(name='int-depth-rounded', file='core/raster/depth.h',
         old='static_cast<int32_t>(std::floor(z))',
         new='static_cast<int32_t>(std::floor(z + 0.5))',
         killer="tests/test_conventions.py::test_03_int_depth_is_the_floor_of_the_screen_z_plane",
         why='depth = "int" stores floor(z_screen)'),
    dict(name="image-lights-rotated-wrong-way", file="scene/reader.py",
         old="direction = world_from_image.apply_vectors(direction[None])[0]",
         new="direction = camera.image_from_world.apply_vectors(direction[None])[0]",
         killer="tests/test_conventions.py::test_06_image_space_lights_turn_with_the_camera",
         why='space = "image" light directions are rotated into the world by the inverse of X_iw'),
    dict(name="lighting-frame-rotated-wrong-way", file="shading/lights.py",
         old="dirs = unit_rows(space_from_world.apply_vectors(dirs))",
         new="dirs = unit_rows(space_from_world.inverted().apply_vectors(dirs))",
         killer="tests/test_conventions.py::test_06_image_space_lights_turn_with_the_camera",
         why="lights are moved into the lighting space (image, by default) by X_iw itself"),
    dict(name="constant-eye-sign", file="shading/lights.py",
         old="eye_direction = -camera.view_direction_world", new="eye_direction = camera.view_direction_world",
         killer="tests/test_conventions.py::test_07_constant_eye_is_minus_z_of_image_space",
         why='eye = "constant" is E = (0, 0, -1) in image space'),
    dict(name="flat-shaded-at-a-corner", file="shading/shader.py",
         old="world.positions[corners].mean(axis=1)", new="world.positions[corners][:, 0]",
         killer="tests/test_conventions.py::test_08_flat_shading_is_the_colour_at_the_face_centroid",
         why="flat shading: one colour per face at its centroid"),
    dict(name='no-guard-band-clipping', file='core/raster/project.cpp',
         old='& (out_near | out_guard))',
         new='& out_near)',
         killer="tests/test_conventions.py::test_09_triangles_a_billion_pixels_wide_cover_what_their_edges_say",
         why="triangles are clipped to a guard band so fixed-point edge functions stay inside int64"),
    # --- mistakes the suite already caught -------------------------------------------------------
    dict(name='top-left-bias-inverted', file='core/raster/fixed_point.h',
         old='return {a, b, c, top_left ? 0 : -1};',
         new='return {a, b, c, top_left ? -1 : 0};',
         killer="tests/test_raster.py::test_02_edges_through_sample_positions_follow_the_top_left_rule",
         why="top-left fill rule: samples on top and left edges are in"),
    dict(name="screen-y-not-flipped", file="camera.py",
         old="[0, -height / 2.0, 0, height / 2.0],", new="[0, height / 2.0, 0, height / 2.0],",
         killer="tests/test_camera.py::test_07_screen_from_ndc_matrix",
         why="screen space has its origin at the upper left, y down"),
    dict(name="half-pixel-centre-sign", file="sampling.py",
         old='return 0.5 if pixel_center == "half" else 0.0', new='return -0.5 if pixel_center == "half" else 0.0',
         killer="tests/test_camera.py::test_12_ray_of_each_sample_crosses_the_near_plane_at_its_screen_position",
         why='pixel_center = "half" samples pixel (i, j) at (i + 0.5, j + 0.5)'),
    dict(name="near-plane-clip-sign", file="raster/clip.py",
         old="return np.array([[0, 0, 1, 0], [-1, 0, 0, guard_x]",
         new="return np.array([[0, 0, -1, 0], [-1, 0, 0, guard_x]",
         killer="tests/test_raster.py::test_05_triangles_through_the_near_plane_match_the_ray_caster",
         why="near-plane clipping keeps z_clip >= 0 (in front of the near plane)"),
    dict(name="specular-diffuse-swapped", file='core/shading/classic.cpp',
         old='double r = mat[ks] * s_r + mat[kd] * d_r;', new='double r = mat[kd] * s_r + mat[ks] * d_r;',
         killer="tests/test_shading.py::test_01_phong_sphere_matches_the_formula_on_the_exact_sphere",
         why="Color = Ks sum Le (R.E)^s + Kd sum Le (N.L) + Ka La"),
    dict(name="reflection-sign", file='core/shading/classic.cpp',
         old='2.0 * nl * (sign * ne) - (l[0] * e.x', new='2.0 * nl * (sign * ne) + (l[0] * e.x',
         killer="tests/test_shading.py::test_02_kernel_equals_the_naive_formula_on_the_same_inputs",
         why="R = 2 (N.L) N - L"),
    dict(name="image-x-right-handed", file="camera.py",
         old="x = np.cross(y, z)", new="x = np.cross(z, y)",
         killer="tests/test_camera.py::test_02_image_from_world_hand_computed_side_camera",
         why="image space is left-handed: X = Y x Z"),
    dict(name="rotation-transposed", file="camera.py",
         old="m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c", new="m[i, i], m[i, j], m[j, i], m[j, j] = c, s, -s, c",
         killer="tests/test_camera.py::test_08_rotations_follow_the_note",
         why="GzRotXMat/GzRotYMat/GzRotZMat rotate by the right-handed formula of the note"),
    dict(name="stack-order-reversed", file="camera.py",
         old="result = result @ transform", new="result = transform @ result",
         killer="tests/test_camera.py::test_09_stack_order_is_gzpushmatrix",
         why="GzPushMatrix order: the first pushed is leftmost"),
    dict(name="normal-matrix-not-transposed", file="camera.py",
         old="return self.inverse[:3, :3].T", new="return self.inverse[:3, :3]",
         killer="tests/test_camera.py::test_10_normal_matrix_keeps_normals_perpendicular_under_nonuniform_scale",
         why="normals use the inverse transpose Q = (M^-1)^T"),
    dict(name="embree-u-v-swapped", file="core/raycast/simd/rebuild_body.h",
         old="    out.b1[l] = embree ? k.u[l] : r1;\n    out.b2[l] = embree ? k.v[l] : r2;\n",
         new="    out.b1[l] = embree ? k.u[l] : r2;\n    out.b2[l] = embree ? k.v[l] : r1;\n",
         killer="tests/test_camera.py::test_13_project_then_cast_hits_the_point_again",
         why="the ray caster's barycentrics: p = (1 - b1 - b2) v0 + b1 v1 + b2 v2"),
    dict(name="raycast-weights-over-one-not-scaled", file="core/raycast/simd/rebuild_body.h",
         old="    if (out.weight_sum[l] > 1.0) out.b1[l] /= out.weight_sum[l], out.b2[l] /= out.weight_sum[l];\n",
         new="    if (out.weight_sum[l] > 2.0) out.b1[l] /= out.weight_sum[l], out.b2[l] /= out.weight_sum[l];\n",
         killer="tests/test_camera.py::test_16_a_float32_hit_just_past_an_edge_is_rebuilt_onto_its_face",
         why="a float32 hit just outside its face has float64 weights summing past 1: scaled back onto the face"),
    dict(name="overrides-rebuild-the-camera", file="scene/reader.py",
         old="camera = self.camera if width is None and height is None else _camera_from_settings(settings, self.source)",
         new="camera = _camera_from_settings(settings, self.source)",
         killer="tests/test_scene.py::test_16b_overrides_of_anything_but_the_size_keep_the_scene_s_camera",
         why="an override of the pipeline or the sample count keeps the scene's camera, moved ones included"),
    dict(name="plan-runs-skipped-stages", file="plan/build.py",
         old="return frozenset(stage.name for stage in self.stages if stage.runs)",
         new="return frozenset(stage.name for stage in self.stages)",
         killer="tests/test_cli_plan.py::test_05_plan_prints_stages_and_frame_buffer_sizes",
         why="a stage the plan leaves out is not run: runs() answers for the stages that run only"),
    dict(name="clone-choice-starts-narrowest", file="core/clone_choice.cpp",
         old="    if (cpu_runs(i)) best = i;\n", new="    if (cpu_runs(i) && best < 1) best = i;\n",
         killer="tests/test_raster_kernels.py::test_04_a_clone_the_cpu_does_not_run_is_refused_in_one_line",
         why="unless a variable names one, the kernels run the widest clone the CPU runs"),
    # --- mistakes only the repaired tests catch --------------------------------------------------
    dict(name="culls-front-faces", file="core/world/dropped_faces.cpp",
         old="facing <= 0.0)", new="facing > 0.0)",
         killer="tests/test_raster.py::test_03_closed_mesh_covers_each_sample_once_with_culling_and_twice_without",
         why="back-face culling drops the faces whose back the eye sees, never the front"),
    dict(name='raster-bary-screen-linear', file='core/raster/simd/rebuild_body.h',
         old="    const double l0 = clamp01(e0 / area) * r.w0;\n"
             "    const double l1 = clamp01(e1 / area) * r.w1;\n"
             "    const double l2 = clamp01(e2 / area) * r.w2;\n",
         new="    const double l0 = clamp01(e0 / area);\n"
             "    const double l1 = clamp01(e1 / area);\n"
             "    const double l2 = clamp01(e2 / area);\n",
         killer="tests/test_raster.py::test_08_perspective_correct_barycentrics_are_the_ray_plane_intersection",
         why="the rasterizer's barycentrics are perspective-correct (weights l_i / w_i)"),
    dict(name="float-depth-far-test-in-float64", file="core/raycast/simd/rebuild_body.h",
         old=": static_cast<float>(zs) < static_cast<float>(depth.maxint);", new=": zs < maxint;",
         killer="tests/test_conventions.py::test_10_a_surface_just_before_the_far_plane_is_seen_by_both_pipelines_or_neither",
         why="a float z-buffer sample is visible only if float32(z) is below the float32(MAXINT) it starts at"),
    dict(name="plan-misreports-screen-weights", file="plan/build.py",
         old='Stage("screen-linear weights", render.interpolation == "screen",',
         new='Stage("screen-linear weights", render.interpolation != "screen",',
         killer="tests/test_cli_plan.py::test_06_the_render_runs_exactly_the_stages_the_plan_runs",
         why="castline plan says which stages a render runs; a stage it leaves out is not called"),
    # --- issue 6: the pipelines' former disagreements and the causes of visibility differences -----
    dict(name="embree-draws-culled-faces", file="raycast/embree.py",
         old="indices[gone] = indices[gone, :1]", new="indices[gone] = indices[gone]",
         killer="tests/test_agreement.py::test_01_eye_inside_a_closed_sphere_both_pipelines_cull_the_same_faces",
         why="back faces of closed objects are culled in both pipelines, by one per-face rule"),
    dict(name="mirror-keeps-winding", file="world.py",
         old="if np.linalg.det(obj.world_from_model.matrix[:3, :3]) < 0:",
         new="if np.linalg.det(obj.world_from_model.matrix[:3, :3]) < -1e300:",
         killer="tests/test_agreement.py::test_02_a_mirroring_transform_keeps_a_closed_box_outside_out",
         why="a mirroring transform (det < 0) swaps two corners so the front stays outside"),
    dict(name="embree-absolute-float32", file="raycast/embree.py",
         old="self.origin = camera.image_from_world.inverse[:3, 3].copy()", new="self.origin = np.zeros(3)",
         killer="tests/test_agreement.py::test_03_a_scene_far_from_the_origin_renders_as_at_the_origin",
         why="Embree's float32 coordinates are relative to the camera"),
    dict(name="degenerate-faces-kept", file="core/world/face_geometry.cpp",
         old="*degenerate = !(length > degenerate_area * longest);", new="*degenerate = !(length > 0.0);",
         killer="tests/test_agreement.py::test_04_collinear_triangles_are_dropped_by_both_pipelines",
         why="faces whose corners are collinear up to rounding have no area and are drawn by neither pipeline"),
    dict(name='raster-bary-unclamped', file='core/raster/simd/rebuild_body.h',
         old='const double l0 = clamp01(e0 / area) * r.w0;',
         new='const double l0 = (e0 / area) * r.w0;',
         killer="tests/test_agreement.py::test_05_raster_barycentrics_of_slivers_are_finite_and_on_the_triangle",
         why="a sample covered thanks to snapping gets weights clamped onto the triangle"),
    dict(name='fill-rule-tie-off-edge', file='core/raster/edge_tests.cpp',
         old='std::min(std::min(e0, e1), e2) == 0;',
         new='std::min(std::min(e0, e1), e2) == 1;',
         killer="tests/test_agreement.py::test_07_samples_exactly_on_a_shared_edge_are_fill_rule_ties",
         why="a fill-rule tie is a sample exactly on a snapped edge (fixed-point edge value 0)"),
    dict(name='edge-gap-to-the-line', file='core/raster/edge_tests.cpp',
         old='squared > 0.0 ? std::min(std::max(((x - ax) * ex + (y - ay) * ey) / squared, 0.0), 1.0) : 0.0',
         new='squared > 0.0 ? ((x - ax) * ex + (y - ay) * ey) / squared : 0.0',
         killer="tests/test_agreement.py::test_07_samples_exactly_on_a_shared_edge_are_fill_rule_ties",
         why="the float32 cause needs the sample near an edge segment, not near the edge's line"),
    dict(name="farther-surface-excused", file="commands/compare.py",
         old="cause[mask & ~nearer_missed] = CAUSES.index(name)", new="cause[mask] = CAUSES.index(name)",
         killer="tests/test_agreement.py::test_07_samples_exactly_on_a_shared_edge_are_fill_rule_ties",
         why="a pipeline that tested both faces and kept the farther one is never explained"),
    dict(name="embree-bound-too-wide", file="commands/compare.py",
         old="EMBREE_ROUNDOFFS = 32\n", new="EMBREE_ROUNDOFFS = 32e6\n",
         killer="tests/test_agreement.py::test_09_no_cause_excuses_samples_far_from_every_edge",
         why="Embree's float32 error bound is a few ulps: a wide band would hide real disagreements"),
    dict(name="exr-time-stamp", file="film.py",
         old='spec.attribute("DateTime", "")', new='spec.attribute("Software", "castline")',
         killer="tests/test_film.py::test_01_exr_files_carry_no_time_stamp_so_the_same_image_gives_the_same_bytes",
         why="the same image gives the same file bytes"),
    # --- issue 7: reconstruction filters --------------------------------------------
    dict(name="tent-radius-doubled", file="core/film/filters.h",
         old="return std::max(0.0, 1.0 - a / radius);", new="return std::max(0.0, 1.0 - a / (2 * radius));",
         killer="tests/test_filters.py::test_01_a_half_plane_converges_to_its_filtered_coverage",
         why="the tent reaches 0 at its radius"),
    dict(name="gaussian-sigma", file="core/film/filters.h",
         old="const double sigma = radius / 4.0;", new="const double sigma = radius / 3.0;",
         killer="tests/test_filters.py::test_01b_on_an_even_grid_with_the_edge_on_a_cell_boundary_the_error_is_the_midpoint_rules",
         why="Mitsuba's gaussian: radius = 4 sigma"),
    dict(name="filter-offset-sign", file="core/film/resolve.cpp",
         old="const double x = static_cast<double>(ii) + o.x,",
         new="const double x = static_cast<double>(ii) - o.x,",
         killer="tests/test_filters.py::test_01b_on_an_even_grid_with_the_edge_on_a_cell_boundary_the_error_is_the_midpoint_rules",
         why="a sample's distance to the pixel centre is its pixel's step plus its own offset"),
    dict(name="filter-neighbours-mirrored", file="core/film/resolve.cpp",
         old="profile(filter.code, filter.radius, x - static_cast<double>(i));",
         new="profile(filter.code, filter.radius, static_cast<double>(i - ii) + o.x);",
         killer="tests/test_filters.py::test_01b_on_an_even_grid_with_the_edge_on_a_cell_boundary_the_error_is_the_midpoint_rules",
         why="the weights of the pixel to the right go to the samples of the pixel to the right"),
    dict(name="filter-unnormalised", file="core/film/resolve.cpp",
         old="row[i * 3 + c] = sums.total[i * 3 + c] / sums.norm[i];", new="row[i * 3 + c] = sums.total[i * 3 + c];",
         killer="tests/test_filters.py::test_02_weights_are_normalised_so_a_flat_image_stays_flat_to_the_border",
         why="each pixel is normalised by the weights that reach it"),
    # --- issue 7: castline's local-illumination integrator for Mitsuba --------------
    dict(name="local-first-emitter-only", file="reference/local.py",
         old="for emitter in scene.emitters():", new="for emitter in scene.emitters()[:1]:",
         killer="tests/test_mitsuba.py::test_05_both_pipelines_equal_the_local_integrator_to_float32_precision",
         why="the local integrator sums over every light"),
    dict(name="local-no-ambient", file="reference/local.py",
         old="if self.ambient is not None:\n", new="if False:\n",
         killer="tests/test_mitsuba.py::test_05_both_pipelines_equal_the_local_integrator_to_float32_precision",
         why="the local integrator adds albedo x ambient"),
    dict(name="psnr-inverted", file="metrics.py",
         old="10.0 * np.log10(1.0 / mse)", new="10.0 * np.log10(mse)",
         killer="tests/test_compare_reference.py::test_01_metrics_of_a_constant_offset",
         why="PSNR = 10 log10(peak^2 / MSE) with peak 1"),
    dict(name="local-background-black", file="reference/local.py",
         old="radiance = dr.select(hit, radiance, mi.Spectrum(self.background))", new="pass",
         killer="tests/test_compare_reference.py::test_02_compare_writes_the_sheet_json_and_csv_and_every_pair_agrees_on_an_exact_scene",
         why="the local reference shows castline's background where rays miss"),
    # --- issue 7: castline validate ----------------------------------------------
    dict(name="validate-y-flip-is-x-flip", file="commands/mistakes.py",
         old='"rows", image_change=lambda i: i[::-1])',
         new='"rows", image_change=lambda i: i[:, ::-1])',
         killer="tests/test_validate.py::test_02_each_mistake_is_named_first_with_its_evidence",
         why="a y flip reverses the rows"),
    dict(name="validate-shift-sign", file="commands/mistakes.py",
         old="return with_render(scene, pattern=scene.render.pattern.shifted(dx, dy))",
         new="return with_render(scene, pattern=scene.render.pattern.shifted(-dx, -dy))",
         killer="tests/test_validate.py::test_02_each_mistake_is_named_first_with_its_evidence",
         why="the pixel-centre diagnosis needs the direction of the shift"),
    dict(name='fill-rule-none-ignored', file='core/raster/fixed_point.h',
         old='  if (inclusive)\n    for (Edge& e : edges.e) e.bias = 0;\n',
         new='  if (false)\n    for (Edge& e : edges.e) e.bias = 0;\n',
         killer="tests/test_validate.py::test_05_a_rasterizer_without_the_top_left_rule_is_named",
         why='render.fill_rule = "none" makes every edge inclusive'),
    # --- issue 7: stratified jitter per pixel -------------------------------------------------------
    dict(name="jitter-centre-rule-dropped", file="sampling.py",
         old="self.jitter_first + int(shift * POSITION_STEPS)", new="self.jitter_first",
         killer="tests/test_jitter.py::test_02_positions_depend_on_the_seed_and_nothing_else",
         why="jittered samples ignore pixel_center = 'half'"),
    dict(name='jitter-lee-edge-y-without-step', file='core/raster/lee.cpp',
         old='c.edges.covers(subpixel * i + q.x, py + q.y)',
         new='c.edges.covers(subpixel * i + q.x, py)',
         killer="tests/test_jitter.py::test_04_the_rasterizer_covers_exactly_the_jittered_positions_in_both_traversals",
         why="LEE tests a jittered sample at its row's grid y"),
    dict(name='jitter-scanline-span-ignores-x-steps', file='core/raster/scanline.cpp',
         old=' +\n                         std::max(edge.a * q.x_lo, edge.a * q.x_hi);',
         new=';',
         killer="tests/test_jitter.py::test_04_the_rasterizer_covers_exactly_the_jittered_positions_in_both_traversals",
         why="scan-line spans of jittered rows too narrow by the x steps"),
    dict(name='jitter-bbox-low-side', file='core/raster/traverse.cpp',
         old='ceil_div(v.x_lo() - q.x_hi, subpixel)',
         new='ceil_div(v.x_lo() - q.x_lo, subpixel)',
         killer="tests/test_jitter.py::test_04_the_rasterizer_covers_exactly_the_jittered_positions_in_both_traversals",
         why="the bounding box misses samples jittered right of their grid point"),
    dict(name='jitter-lee-depth-at-grid-point', file='core/raster/lee.cpp',
         old="(static_cast<double>(i) + c.cx + step_pixels(q.x) - c.plane.x0) +\n"
             "                         c.plane.gy * (static_cast<double>(j) + c.cy + step_pixels(q.y) - c.plane.y0);",
         new="(static_cast<double>(i) + c.cx - c.plane.x0) +\n"
             "                         c.plane.gy * (static_cast<double>(j) + c.cy - c.plane.y0);",
         killer="tests/test_jitter.py::test_05_both_pipelines_hit_the_surface_at_the_jittered_positions",
         why="LEE depth of a jittered sample taken at its grid point"),
    dict(name="jitter-film-y-weight-from-x", file="core/film/resolve.cpp",
         old="y = static_cast<double>(jj) + o.y;", new="y = static_cast<double>(jj) + o.x;",
         killer="tests/test_jitter.py::test_06_the_film_weighs_each_jittered_sample_at_its_own_position",
         why="the film weighs a jittered sample's row by its x offset"),
    dict(name="core-jitter-pixel-index-without-width", file="core/sampling/pattern.h",
         old="const int64_t pixel = j * width + i;", new="const int64_t pixel = j + i;",
         killer="tests/test_jitter.py::test_01_each_sample_stays_in_its_stratum_on_the_fixed_point_grid_and_varies_from_pixel_to_pixel",
         why="the core's jitter hash by i + j: pixels on a diagonal share positions (film, both pipelines)"),
    dict(name='core-jitter-y-from-x', file='core/sampling/pattern.h',
         old='static_cast<double>(q.y) / position_steps}',
         new='static_cast<double>(q.x) / position_steps}',
         killer="tests/test_jitter.py::test_01_each_sample_stays_in_its_stratum_on_the_fixed_point_grid_and_varies_from_pixel_to_pixel",
         why="the core weighs and draws a jittered sample's row by its x step"),
    dict(name='jitter-scanline-depth-without-y-step', file='core/raster/scanline.cpp',
         old='c.cy + step_pixels(q.y)',
         new='c.cy',
         killer="tests/test_jitter.py::test_05_both_pipelines_hit_the_surface_at_the_jittered_positions",
         why="scan-line depth of a jittered sample taken at its row's grid y"),
    # --- issue 8: physically based shading ------------------------------------------------------------
    dict(name="disney-fd90-angle-n-dot-h", file='core/shading/disney_reference.h',
         old='fd90 = 0.5 + 2.0 * roughness_ * l_dot_h * l_dot_h;', new='fd90 = 0.5 + 2.0 * roughness_ * h.z * h.z;',
         killer="tests/test_brdf.py::test_01_disney_2014_matches_the_spot_values_of_brdf_md",
         why="BRDF.md item 1: Fd90 uses theta_d = angle(L, H)"),
    dict(name="disney-sga-axes-swapped", file='core/shading/disney_reference.h',
         old='math::power<2>(w.x * ax) + math::power<2>(w.y * ay)',
         new='math::power<2>(w.x * ay) + math::power<2>(w.y * ax)',
         killer="tests/test_brdf.py::test_17_at_metallic_one_the_reference_specular_is_mitsubas_anisotropic_lobe",
         why="the 2014 G projects each axis's alpha"),
    dict(name="disney-clearcoat-gtr1-n-dot-v", file='core/shading/disney_reference.h',
         old='gtr1(h.z, mix(0.1, 0.001, p[clearcoat_gloss]));',
         new='gtr1(v.z, mix(0.1, 0.001, p[clearcoat_gloss]));',
         killer="tests/test_brdf.py::test_05_every_model_is_reciprocal_non_negative_and_finite_on_parameter_grids_and_hard_directions",
         why="BRDF.md item 4: the clearcoat D uses N.H (N.V breaks reciprocity)"),
    dict(name="mitsuba-clearcoat-divided-by-cos", file='core/shading/disney_mitsuba.h',
         old='g1_clearcoat(l.z, a.l_dot_h, alpha);',
         new='g1_clearcoat(l.z, a.l_dot_h, alpha) / l.z;',
         killer="tests/test_brdf.py::test_03_disney_variant_mitsuba_is_mitsubas_principled_value_for_value",
         why="Mitsuba's clearcoat lacks 1/(4 N.L N.V): no extra cosine to divide out"),
    dict(name="phong-normalisation", file='core/shading/phong.cpp',
         old='lobe = (p[exponent] + 2.0) * 0.5 * inv_pi', new='lobe = (p[exponent] + 1.0) * 0.5 * inv_pi',
         killer="tests/test_brdf.py::test_06_white_furnace_lobes_reflect_exactly_their_albedo",
         why="normalised Phong: (n + 2) / (2 pi)"),
    dict(name="blinn-exact-normalisation", file='core/shading/blinn_phong.cpp',
         old='/ (std::exp2(-0.5 * n) + n);', new='/ (std::exp2(-n) + n);',
         killer="tests/test_brdf.py::test_06_white_furnace_lobes_reflect_exactly_their_albedo",
         why="the exact Blinn-Phong constant has 2^(-n/2)"),
    dict(name="ggx-eta-k-swapped", file='core/shading/ggx.h',
         old='return {common * fresnel_conductor(h_dot_v, p[eta], p[k]),',
         new='return {common * fresnel_conductor(h_dot_v, p[k], p[eta]),',
         killer="tests/test_brdf.py::test_04_ggx_is_roughconductor_and_lambert_is_diffuse_value_for_value",
         why="the complex index is eta + i k"),
    dict(name="radiometry-without-pi", file='core/shading/physical.cpp',
         old='const double w = std::numbers::pi * lz;', new='const double w = lz;',
         killer="tests/test_physical.py::test_02_lambert_with_albedo_kd_is_the_classic_diffuse_and_ambient_term",
         why="a directional light of colour c delivers irradiance pi c"),
    dict(name="one-sided-physical", file='core/shading/physical.cpp',
         old='if (nn.x * e.x + nn.y * e.y + nn.z * e.z < 0.0) nn = {-nn.x, -nn.y, -nn.z};',
         new='if (nn.x * e.x + nn.y * e.y + nn.z * e.z < -2.0) nn = {-nn.x, -nn.y, -nn.z};',
         killer="tests/test_physical.py::test_08_two_sided_a_quad_seen_and_lit_from_its_back_is_shaded",
         why="physically based materials are two-sided, like Mitsuba's twosided"),
    dict(name="disney-ambient-albedo-ignores-metallic", file='core/shading/disney.h',
         old='  const double w = 1.0 - p[metallic];\n  return {w * p[base],',
         new='  const double w = 1.0;\n  return {w * p[base],',
         killer="tests/test_physical.py::test_09_the_ambient_light_adds_each_models_diffuse_albedo",
         why="the diffuse albedo of a Disney material is (1 - metallic) base_color"),
    dict(name="tangent-dp-dv", file='core/shading/frame.cpp',
         old='row[k] = (dv2 * e1 - dv1 * e2) / det;', new='row[k] = (du1 * e2 - du2 * e1) / det;',
         killer="tests/test_brdf.py::test_18_tangent_frames_are_right_handed_orthonormal_and_follow_dp_du",
         why="the tangent is dp/du, not dp/dv"),
    dict(name="principled-tints-swapped", file="reference/materials.py",
         old='"specular_tint": "spec_tint",', new='"specular_tint": "sheen_tint",',
         killer="tests/test_brdf.py::test_03_disney_variant_mitsuba_is_mitsubas_principled_value_for_value",
         why="castline's specular_tint is Mitsuba's spec_tint"),
    dict(name="clamping-silent", file="scene/reader.py",
         old="    if clamped:\n        warnings.append(", new="    if clamped and False:\n        warnings.append(",
         killer="tests/test_physical.py::test_06_bad_material_values_are_clamped_with_one_warning_or_named_errors",
         why="clamped parameters are reported, one warning per material"),
    dict(name="plan-lobe-reason", file="shading/disney.py",
         old='("clearcoat", None if values["clearcoat"] > 0 else "clearcoat = 0"),',
         new='("clearcoat", None),',
         killer="tests/test_physical.py::test_05_the_plan_lists_each_materials_lobes_and_why_the_others_do_not_run",
         why="the plan leaves out the clearcoat lobe at clearcoat 0"),
    # --- issue 9 (started): texture lookups -------------------------------------------------------------
    dict(name="bilinear-weights-swapped", file='core/textures/texels.h',
         old='const double w00 = (1.0 - a) * (1.0 - b), w10 = a * (1.0 - b),',
         new='const double w00 = a * (1.0 - b), w10 = (1.0 - a) * (1.0 - b),',
         killer="tests/test_textures.py::test_01_bilinear_inside_the_texture_is_the_planar_function_it_samples",
         why="the note's bilinear weights: (1 - a) goes with texel x"),
    dict(name="gl-addressing-sign", file='core/textures/texels.h',
         old='if (gl) return {u * static_cast<double>(width) - 0.5, v * static_cast<double>(height) - 0.5};', new='if (gl) return {u * static_cast<double>(width) + 0.5, v * static_cast<double>(height) + 0.5};',
         killer="tests/test_textures.py::test_01_bilinear_inside_the_texture_is_the_planar_function_it_samples",
         why="gl addressing: texel i is centred at u = (i + 1/2) / w"),
    dict(name="mirror-without-doubled-edge", file='core/textures/texels.h',
         old='return k < n ? k : 2 * n - 1 - k;', new='return k < n ? k : 2 * n - 2 - k;',
         killer="tests/test_textures.py::test_03_mirror_and_repeat_beyond_one_period",
         why="mirror repeats the edge texel (period 2n)"),
    dict(name="mip-drops-odd-leftovers", file="shading/textures.py",
         old="    starts[-1] = n\n", new="",
         killer="tests/test_textures.py::test_05_mip_levels_are_exact_block_means",
         why="odd sides fold the leftover row or column into the last block"),
    dict(name="obj-uvs-not-flipped", file="meshes.py",
         old="mesh = replace(mesh, uvs=np.column_stack([mesh.uvs[:, 0], 1.0 - mesh.uvs[:, 1]]))",
         new="mesh = replace(mesh, uvs=np.column_stack([mesh.uvs[:, 0], mesh.uvs[:, 1]]))",
         killer="tests/test_textures.py::test_07_obj_and_ply_uvs_are_flipped_to_texture_space_on_load",
         why="texture space has v = 0 at the image's top row; OBJ's v points up"),
    dict(name="texture-srgb-ignored", file="shading/textures.py",
         old="    if srgb and not floating:\n", new="    if False:\n",
         killer="tests/test_textures.py::test_08_8_bit_files_are_srgb_decoded_unless_srgb_is_false_and_float_files_stay_linear",
         why="8-bit texture files are sRGB-encoded"),
    # --- issue 9: procedural textures ----------------------------------------------------------------
    dict(name="procedural-cubic-fade", file='core/textures/procedural.cpp',
         old='return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);', new='return t * t * (3.0 - 2.0 * t);',
         killer="tests/test_procedural.py::test_03_seed_0_perlin3_is_perlins_reference_noise",
         why="improved noise fades with the quintic 6t^5 - 15t^4 + 10t^3, not the 1985 cubic 3t^2 - 2t^3"),
    dict(name="procedural-gradient-sign", file='core/textures/procedural.cpp',
         old='{1, 0, 1}, {-1, 0, 1}', new='{1, 0, 1}, {1, 0, -1}',
         killer="tests/test_procedural.py::test_03_seed_0_perlin3_is_perlins_reference_noise",
         why="hash 5 picks the cube edge (-1, 0, 1), as in Perlin's reference grad()"),
    dict(name="procedural-cell-mask-127", file='core/textures/procedural.cpp',
         old='return {math::to_int(cell) & 255, x - cell};', new='return {math::to_int(cell) & 127, x - cell};',
         killer="tests/test_procedural.py::test_03_seed_0_perlin3_is_perlins_reference_noise",
         why="the cell index is floor(x) & 255: the table hashes 256 cells per axis"),
    dict(name="procedural-float32-lattice", file='core/textures/procedural.cpp',
         old='  const double cell = std::floor(x);\n', new='  x = static_cast<float>(x);\n  const double cell = std::floor(x);\n',
         killer="tests/test_procedural.py::test_12_noise_has_period_256_even_at_coordinates_of_1e5_and_1e9",
         why="the lattice is float64: floor and fraction stay exact far from the origin"),
    dict(name="procedural-octaves-unweighted", file='core/textures/procedural.cpp',
         old='total += weight * (absolute ? std::fabs(n) : n);', new='total += (absolute ? std::fabs(n) : n);',
         killer="tests/test_procedural.py::test_07_fractal_and_turbulence_are_the_octave_sums_within_their_bounds",
         why="octave i of fractal noise and turbulence has weight 2^-i"),
    dict(name="procedural-checker-truncates", file='core/textures/procedural.cpp',
         old='math::to_int(std::floor(x * scale_u))', new='math::to_int(x * scale_u)',
         killer="tests/test_procedural.py::test_15_checker_values_on_a_hand_computed_grid",
         why="checker squares are floor(u s_u): truncation doubles the squares at u = 0"),
    # --- issue 9: textures in both pipelines ---------------------------------------------------------------
    dict(name='raster-derivative-drops-r2', file='core/raster/derivatives.cpp',
         old='total = r1 + r2 + g0x * x + g0y * y + g0w',
         new='total = r1 + g0x * x + g0y * y + g0w',
         killer='tests/test_texture_render.py::test_03_both_pipelines_give_the_same_footprint_and_the_analytic_one',
         why='R = r0 + r1 + r2 in the quotient rule'),
    dict(name='ray-differential-wrong-side', file='core/raycast/differentials.cpp',
         old='const double qx = mx - back * dx, qy = my - back * dy, qz = mz - back * dz;',
         new='const double qx = mx + back * dx, qy = my + back * dy, qz = mz + back * dz;',
         killer='tests/test_texture_render.py::test_03_both_pipelines_give_the_same_footprint_and_the_analytic_one',
         why='dP slides back along D onto the plane'),
    dict(name='footprint-not-scaled-by-spp', file='shading/shader.py',
         old='self.footprint = 1.0 / np.sqrt(scene.render.pattern.count)',
         new='self.footprint = 1.0',
         killer='tests/test_texture_render.py::test_15_a_samples_footprint_is_a_pixel_over_the_square_root_of_spp',
         why="a sample's footprint is a pixel over sqrt(spp)"),
    dict(name='trilinear-blend-reversed', file='core/textures/mipmap.cpp',
         old='return {c0.r + f * (c1.r - c0.r), c0.g + f * (c1.g - c0.g), c0.b + f * (c1.b - c0.b)};',
         new='return {c1.r + f * (c0.r - c1.r), c1.g + f * (c0.g - c1.g), c1.b + f * (c0.b - c1.b)};',
         killer='tests/test_textures.py::test_10_trilinear_blends_the_two_levels_around_log2_of_the_footprint',
         why='the fraction of lod weighs the coarser level'),
    dict(name='lod-off-by-one', file='core/textures/mipmap.cpp',
         old='return std::log2(length);',
         new='return std::log2(length) + 1.0;',
         killer='tests/test_textures.py::test_10_trilinear_blends_the_two_levels_around_log2_of_the_footprint',
         why='level = log2 of the footprint in texels'),
    dict(name='gz-texel-scale-w', file='core/textures/texels.h',
         old='return gl ? static_cast<double>(n) : static_cast<double>(std::max<int64_t>(n - 1, 1));',
         new='return static_cast<double>(n);',
         killer='tests/test_textures.py::test_15_under_gz_the_summed_area_box_spans_n_minus_1_texels_per_unit_of_u',
         why='gz addressing has n - 1 texels per unit uv'),
    dict(name='aniso-probes-not-centred', file='core/textures/mipmap.cpp',
         old='const double step = (static_cast<double>(k) + 0.5) / static_cast<double>(n) - 0.5;',
         new='const double step = static_cast<double>(k) / static_cast<double>(n) - 0.5;',
         killer='tests/test_textures.py::test_11_anisotropic_probes_average_along_the_major_axis_at_the_minor_axis_level',
         why='probes at the centres of n equal steps'),
    dict(name='sat-repeat-forgets-periods', file='core/textures/sat.cpp',
         old='  return {q, size, 1.0, x - size * q};\n',
         new='  return {0.0, size, 1.0, x - size * q};\n',
         killer='tests/test_textures.py::test_12_the_summed_area_box_is_the_exact_mean_over_the_footprint_box_for_every_wrap_mode',
         why='each full period adds the whole axis integral'),
    dict(name='sat-box-without-half-texel', file='core/textures/sat.cpp',
         old='box_near_texture(p.s - hs + 0.5, p.s + hs + 0.5, base.width, image.wrap);',
         new='box_near_texture(p.s - hs, p.s + hs, base.width, image.wrap);',
         killer='tests/test_textures.py::test_12_the_summed_area_box_is_the_exact_mean_over_the_footprint_box_for_every_wrap_mode',
         why='texel i covers edge coordinates [i, i + 1)'),
    dict(name='bump-slope-sign', file='core/shading/textured.cpp',
         old='const double bx = area * n.x + sign * (hv * (uy * n.z - uz * n.y) + hu * (n.y * wz - n.z * wy));',
         new='const double bx = area * n.x + sign * (hv * (uy * n.z - uz * n.y) - hu * (n.y * wz - n.z * wy));',
         killer='tests/test_texture_render.py::test_08_a_height_ramp_tilts_the_normal_by_its_slope',
         why="the normal tilts against the height's slope"),
    dict(name='normal-map-y-flipped', file='core/shading/textured.cpp',
         old='const double mx = 2.0 * c.r - 1.0, my = 2.0 * c.g - 1.0, mz = 2.0 * c.b - 1.0;',
         new='const double mx = 2.0 * c.r - 1.0, my = 1.0 - 2.0 * c.g, mz = 2.0 * c.b - 1.0;',
         killer='tests/test_texture_render.py::test_09_a_tangent_space_normal_map_bends_the_normal_in_the_uv_frame',
         why='green runs along Y = N x X'),
    dict(name='gouraud-texture-keeps-ks', file='shading/shader.py',
         old='row[classic.KA:classic.KS + 3] = 1.0',
         new='row[classic.KA:classic.KD + 3] = 1.0',
         killer='tests/test_texture_render.py::test_05_a_constant_texture_is_the_material_with_that_colour_per_shading_mode',
         why="the note's Gouraud hookup shades corners with K = 1, Ks included"),
    dict(name='texture-leaves-ka', file='shading/texture_table.py',
         old='return classic.KD, classic.KA, -1, 0',
         new='return classic.KD, -1, -1, 0',
         killer='tests/test_texture_render.py::test_05_a_constant_texture_is_the_material_with_that_colour_per_shading_mode',
         why='with Phong shading the texture replaces Kd and Ka'),
    dict(name='ggx-roughness-texture-not-squared', file='shading/texture_table.py',
         old='return color, -1, layout["alpha"], 1',
         new='return color, -1, layout["alpha"], 0',
         killer='tests/test_texture_render.py::test_06_a_constant_roughness_texture_is_that_roughness',
         why="GGX's alpha = roughness^2"),
    dict(name='texture-uv-screen-weights-ignored', file='core/shading/samples.cpp',
         old='    const SampleUv uv = sample_uv(f, w, b[0], b[1], b[2], d, textures.footprint, mesh);\n    std::copy',
         new='    const SampleUv uv = sample_uv(f, {b[0], b[1], b[2]}, b[0], b[1], b[2], d, textures.footprint, mesh);\n    std::copy',
         killer='tests/test_texture_render.py::test_02_screen_linear_interpolation_shows_other_texels_and_by_how_much',
         why="uv is interpolated with the attribute weights (screen-linear under interpolation = 'screen')"),
    # --- issue 9: the Mitsuba reference of textures ---------------------------------------------------
    dict(name="reference-gz-to-uv-no-half-texel", file="reference/materials.py",
         old="return ((w - 1) / w, (h - 1) / h), (0.5 / w, 0.5 / h)", new="return ((w - 1) / w, (h - 1) / h), (0.0, 0.0)",
         killer="tests/test_texture_reference.py::test_03_mitsubas_bitmap_lookups_are_castlines_for_every_wrap_address_and_filter",
         why="Mitsuba's s = u' w - 1/2 equals castline's gz s = u (w - 1) only with u' = u (w - 1)/w + 1/(2w)"),
    dict(name="reference-to-uv-translate-then-scale", file="reference/materials.py",
         old="mi.ScalarTransform4f().translate([float(ou), float(ov), 0.0]).scale([float(su), float(sv), 1.0])",
         new="mi.ScalarTransform4f().scale([float(su), float(sv), 1.0]).translate([float(ou), float(ov), 0.0])",
         killer="tests/test_texture_reference.py::test_01_a_gz_bitmap_gets_the_affine_to_uv_that_gives_castlines_texel_coordinates",
         why="to_uv scales u first, then adds the half-texel offset (transforms compose right to left)"),
    dict(name="reference-bitmap-raw-inverted", file="reference/materials.py",
         old='"raw": not texture.srgb', new='"raw": texture.srgb',
         killer="tests/test_texture_reference.py::test_02_bitmap_fields_follow_the_texture_keys",
         why="srgb = true files are decoded (Mitsuba's raw = false); srgb = false ones are read raw"),
    dict(name="reference-checkerboard-unscaled", file="reference/materials.py",
         old="(0.5 * su, 0.5 * sv)", new="(su, sv)",
         killer="tests/test_texture_reference.py::test_04_the_uv_checker_is_mitsubas_checkerboard_scaled_by_one_half",
         why="one unit of Mitsuba's checkerboard holds 2 x 2 checks: to_uv = scale(s_u/2, s_v/2)"),
    dict(name="reference-checkerboard-colors-swapped", file="reference/materials.py",
         old='"color0": _rgb(texture.colors[0]), "color1": _rgb(texture.colors[1])',
         new='"color0": _rgb(texture.colors[1]), "color1": _rgb(texture.colors[0])',
         killer="tests/test_texture_reference.py::test_04_the_uv_checker_is_mitsubas_checkerboard_scaled_by_one_half",
         why="Mitsuba's color0 is where floor(u s_u) + floor(v s_v) is even, castline's colors[0]"),
    dict(name="reference-no-texcoords", file="reference/mitsuba.py",
         old='        if textured:\n            params["vertex_texcoords"]',
         new='        if False:\n            params["vertex_texcoords"]',
         killer="tests/test_texture_reference.py::test_05_mesh_objects_give_textured_objects_their_texture_space_uvs",
         why="a textured object's Mitsuba mesh needs castline's uvs, else Mitsuba textures by barycentrics"),
    dict(name="reference-normalmap-terminator-softening", file="reference/materials.py",
         old='"use_shadowing_function": False', new='"use_shadowing_function": True',
         killer="tests/test_texture_reference.py::test_06_what_the_texture_translation_approximates_is_noted",
         why="Mitsuba's shadowing function darkens normal-mapped points that castline shades plainly"),
    dict(name='gz-levels-own-addressing', file='core/textures/mipmap.cpp',
         old='  if (!gl) {  // gz:',
         new='  if (false) {  // gz:',
         killer='tests/test_textures.py::test_13_under_gz_every_mip_level_is_addressed_from_level_0_even_tiles_away',
         why="mip levels share level 0's texture area"),
    dict(name='screen-weight-slopes-perspective', file='core/shading/interpolation.h',
         old='const double d_total = -(d1 + d2) * q0 + d1 * q1 + d2 * q2;',
         new='const double d_total = 0.0;',
         killer='tests/test_textures.py::test_14_screen_linear_weights_have_the_quotient_rule_slopes',
         why='screen-linear weights change with S = sum b_j W_j too'),
    # --- issue 10 (started): environment directions ---------------------------------------------------------
    dict(name='cube-nz-face-mirrored', file='core/environment/directions.h',
         old='return {5, (-dx / az + 1.0) * 0.5, (-dy / az + 1.0) * 0.5};',
         new='return {5, (dx / az + 1.0) * 0.5, (-dy / az + 1.0) * 0.5};',
         killer='tests/test_environment.py::test_01_cube_face_selection_and_texel_coordinates_by_hand',
         why='the OpenGL -z face runs s along -x'),
    dict(name='refraction-tangent-sign', file='core/environment/directions.h',
         old='return {{m * nx - eta * ex, m * ny - eta * ey, m * nz - eta * ez}, true};',
         new='return {{m * nx + eta * ex, m * ny + eta * ey, m * nz + eta * ez}, true};',
         killer='tests/test_environment.py::test_05_refraction_obeys_snell_and_stays_in_the_plane_of_incidence',
         why='the transmitted ray continues away from the eye'),
    dict(name='latlong-u-from-plus-z', file='core/environment/directions.h',
         old='double u = std::atan2(dx, -dz) / (2.0 * pi);',
         new='double u = std::atan2(dx, dz) / (2.0 * pi);',
         killer='tests/test_environment.py::test_03_latlong_coordinates_are_mitsubas_envmap_layout',
         why="Mitsuba's envmap puts u = 0 at -z"),
    # --- issue 10: environment maps, lookups and traced rays ------------------------------------------------
    dict(name='env-transform-not-inverted', file='shading/environment_table.py',
         old='            self.env_from_world = np.ascontiguousarray(environment.world_from_environment.inverse[:3, :3])\n',
         new='            self.env_from_world = np.ascontiguousarray(environment.world_from_environment.matrix[:3, :3])\n',
         killer='tests/test_environment_maps.py::test_02_the_transform_turns_the_map_the_way_objects_turn',
         why='lookups take world directions into the map by the inverse of its transform'),
    dict(name='latlong-row-texel-centred', file='core/environment/table.cpp',
         old='const double t0 = t * (rows - 1);',
         new='const double t0 = t * rows - 0.5;',
         killer='tests/test_environment_maps.py::test_01_latlong_lookup_reads_mitsubas_texels_bilinearly',
         why="Mitsuba's row 0 is the pole itself, not a texel centre"),
    dict(name='latlong-columns-clamped', file='core/environment/table.cpp',
         old='const int64_t x0 = math::floor_mod(xi, width), x1 = math::floor_mod(xi + 1, width);',
         new='const int64_t x0 = clamp_index(xi, width), x1 = std::min(xi + 1, width - 1);',
         killer='tests/test_environment_maps.py::test_01_latlong_lookup_reads_mitsubas_texels_bilinearly',
         why='lat-long columns wrap around at u = 0'),
    dict(name='cube-face-gz-texels', file='core/environment/table.cpp',
         old='const double x = s * static_cast<double>(n) - 0.5, y = t * static_cast<double>(n) - 0.5;',
         new='const double x = s * static_cast<double>(n - 1), y = t * static_cast<double>(n - 1);',
         killer='tests/test_environment_maps.py::test_03_cube_lookup_reads_the_face_and_texel_of_the_direction',
         why='cube faces use OpenGL texel centres'),
    dict(name='mip-lod-ignores-blur', file='core/environment/table.cpp',
         old='if (filter_id == filter_mip && blur > 0.0)',
         new='if (filter_id == filter_mip && blur > 10.0)',
         killer='tests/test_environment_maps.py::test_05_mip_lookups_blur_with_the_width_and_match_level_zero_without_it',
         why='blur chooses the mip level'),
    dict(name='mip-rows-from-the-pole', file='core/environment/table.cpp',
         old='const double tk = k == 0 ? t0 : (t0 + 0.5) * static_cast<double>(level.height) / rows - 0.5;',
         new='const double tk = t * static_cast<double>(level.height - 1);',
         killer='tests/test_environment_maps.py::test_05_mip_lookups_blur_with_the_width_and_match_level_zero_without_it',
         why='a mip level of 2 x 2 means has texel-centred rows, not one at the pole'),
    dict(name='irradiance-half-cosine', file='shading/environment_table.py',
         old='np.maximum(normals[lo:lo + 256] @ w.T, 0.0)',
         new='np.abs(normals[lo:lo + 256] @ w.T)',
         killer='tests/test_environment_maps.py::test_06_irradiance_of_known_environments',
         why='only the hemisphere above the normal lights it'),
    dict(name='schlick-incident-cosine-leaving', file='core/environment/response.cpp',
         old='    c = std::sqrt(1.0 - sin2);\n',
         new='    c = c + 0.0;\n',
         killer='tests/test_environment_maps.py::test_07_schlick_fresnel_by_hand',
         why='leaving glass, Schlick takes the outside angle'),
    dict(name='reflect-uses-minus-e', file='core/environment/directions.h',
         old='return {d * nx - ex, d * ny - ey, d * nz - ez};',
         new='return {d * nx + ex, d * ny + ey, d * nz + ez};',
         killer='tests/test_environment_render.py::test_02_a_mirror_sphere_is_env_of_reflect_d_n_per_sample',
         why='R = 2 (N.E) N - E'),
    dict(name='env-eye-from-camera-direction', file='core/environment/pass.cpp',
         old='  const camera::Ray r = camera::screen_ray(q.x, q.y, rays.world_from_screen, rays.z_far);\n  return {r.dx, r.dy, r.dz};\n',
         new='  return {rays.world_from_screen[2] + 0.0 * q.x, rays.world_from_screen[6], rays.world_from_screen[10]};\n',
         killer='tests/test_environment_render.py::test_01_background_pixels_show_the_environment_along_their_ray[scanline]',
         why='each sample has its own ray'),
    dict(name='refraction-one-index', file='core/environment/response.cpp',
         old='const Rgb seen1 = ior1 == ior0 ? seen0 : refracted(env, ex, ey, ez, nx, ny, nz, ior1, blur_);',
         new='const Rgb seen1 = seen0;',
         killer='tests/test_environment_render.py::test_03_chromatic_refraction_with_fresnel_looks_up_one_direction_per_channel[scanline]',
         why='chromatic aberration: one index per channel'),
    dict(name='fresnel-weights-swapped', file='core/environment/response.cpp',
         old='return {row[rc::reflect + k] * f, row[rc::refract + k] * (1.0 - f)};',
         new='return {row[rc::reflect + k] * f, row[rc::refract + k] * f};',
         killer='tests/test_environment_render.py::test_03_chromatic_refraction_with_fresnel_looks_up_one_direction_per_channel[raycast]',
         why='refraction carries 1 - F'),
    dict(name='flat-env-normal-interpolated', file='core/environment/pass.cpp',
         old='mesh.object_mode[obj] == 0, b[0]',
         new='mesh.object_mode[obj] == 9, b[0]',
         killer='tests/test_environment_render.py::test_06_flat_shading_mirrors_in_the_face_normal',
         why='flat shading has one normal per face'),
    dict(name='trace-transmitted-same-side', file='core/raycast/secondary.cpp',
         old='const double side = t.transmitted ? -1.0 : 1.0;',
         new='const double side = 1.0;',
         killer='tests/test_environment_render.py::test_08_traced_refraction_leaves_a_glass_ball_where_snell_says',
         why='a refracted ray starts inside the surface'),
    dict(name='trace-exit-eta-not-inverted', file='core/raycast/secondary.cpp',
         old='const double eta = entering ? 1.0 / row[rc::ior + k] : row[rc::ior + k];',
         new='const double eta = 1.0 / row[rc::ior + k];',
         killer='tests/test_environment_render.py::test_08_traced_refraction_leaves_a_glass_ball_where_snell_says',
         why='leaving the glass the index ratio inverts'),
    dict(name='trace-eye-is-camera', file='core/shading/tile_gather.cpp',
         old='    if (rows.eye_points) {\n',
         new='    if (false) {\n',
         killer='tests/test_environment_render.py::test_07_traced_hits_are_shaded_for_the_rays_origin',
         why='a reflected surface is seen from the mirror, not the camera'),
    dict(name='reference-envmap-untransformed', file='reference/mitsuba.py',
         old='            "to_world": mi.ScalarTransform4f(matrix.tolist()), "scale": float(environment.intensity)}\n',
         new='            "scale": float(environment.intensity)}\n',
         killer='tests/test_environment_reference.py::test_09_mitsubas_envmap_background_is_castlines_lookup_along_the_camera_rays[half]',
         why="Mitsuba's envmap turns with to_world as castline's map with its transform"),
    dict(name='reference-local-envmap-as-light', file='reference/local.py',
         old='                if emitter.is_environment():\n                    continue\n',
         new='                if False:\n                    continue\n',
         killer='tests/test_environment_reference.py::test_12_a_diffuse_sphere_without_lights_is_black_the_envmap_is_no_light_of_castline_local',
         why='the environment is no light of the classic sum'),
    dict(name='trace-schlick-off-inside', file='core/environment/response.cpp',
         old='const double f = entering ? schlick(c, 1.0, row[rc::ior + k]) : schlick(c, row[rc::ior + k], 1.0);',
         new='const double f = schlick(c, 1.0, row[rc::ior + k]);',
         killer='tests/test_environment_maps.py::test_12_interface_weights_leaving_glass_take_the_outside_angle_and_total_reflection_reflects_all',
         why='leaving the glass Schlick takes the outside angle, and total reflection reflects all'),
    dict(name='reference-local-radiance-compression', file='reference/local.py',
         old='weight * dr.square(bs.eta) * environment.eval(seen, delta)',
         new='weight * environment.eval(seen, delta)',
         killer='tests/test_environment_trace_reference.py::test_03_the_refraction_map_is_castline_locals_one_interface_dielectric',
         why='one looked-up interface stands for entering and leaving: no net 1 / eta^2'),
    # --- issue 11: the direct Embree path ------------------------------------------------------------------
    dict(name='direct-origin-absolute', file='core/raycast/simd/rays_body.h',
         old='    b.o[0][k] = r.ox - fx, b.o[1][k] = r.oy - fy, b.o[2][k] = r.oz - fz;\n',
         new='    b.o[0][k] = r.ox - fx, b.o[1][k] = r.oy, b.o[2][k] = r.oz - fz;\n',
         killer='tests/test_golden.py::test_03_each_scene_and_pipeline_renders_bit_for_bit_as_recorded[default:raycast]',
         why='the scene holds vertices relative to the camera: rays must start in that frame (both Embree paths)'),
    dict(name='direct-geom-prim-swapped', file='core/raycast/embree.h',
         old='  unsigned prim_id, geom_id;\n', new='  unsigned geom_id, prim_id;\n',
         killer='tests/test_embree_paths.py::test_04_the_core_reads_embrees_hit_record_as_rtcrayhit_lays_it_out',
         why="RTCHit's primID precedes geomID"),
    dict(name='direct-u-v-swapped', file='core/raycast/embree.h',
         old='  float u, v;\n  unsigned prim_id, geom_id;\n', new='  float v, u;\n  unsigned prim_id, geom_id;\n',
         killer='tests/test_embree_paths.py::test_04_the_core_reads_embrees_hit_record_as_rtcrayhit_lays_it_out',
         why="RTCHit's u precedes v"),
    # --- issue 11: compile what the scene needs, parallel loops on Python threads ---------------------------
    dict(name='model-table-always-classic', file='shading/shader.py',
         old='        self.model = None if (model == models.CLASSIC).all() else model\n',
         new='        self.model = None\n',
         killer='tests/test_physical.py::test_02_lambert_with_albedo_kd_is_the_classic_diffuse_and_ambient_term',
         why='a None model table compiles the classic model only: a physical scene must keep its table'),
    dict(name='run-rows-first-row-only', file='threads.py',
         old='    run_chunks(lambda lo, hi: kernel(lo, hi, *args), n,',
         new='    run_chunks(lambda lo, hi: kernel(lo, lo + 1, *args), n,',
         killer='tests/test_threads.py::test_01_rows_give_the_same_result_whatever_the_threads_and_chunk_sizes',
         why='each chunk of a parallel loop must run all its rows'),
    # --- the guards of castline stress ----------------------------------------------------------
    dict(name='embree-float32-barycentrics', file='core/raycast/simd/rebuild_body.h',
         old='    out.b1[l] = embree ? k.u[l] : r1;\n    out.b2[l] = embree ? k.v[l] : r2;\n    out.weight_sum[l] = embree ? 1.0 : total;',
         new='    out.b1[l] = k.u[l];\n    out.b2[l] = k.v[l];\n    out.weight_sum[l] = 1.0;',
         killer='tests/test_stress_catalogue.py::test_01_each_case_is_within_its_bound[fov-1e-3]',
         why="Embree's float32 u, v move the shaded point visibly 3e5 units away: re-solve them in float64"),
    dict(name='sat-box-left-far-away', file='core/textures/sat.cpp',
         old='const double shift = period * std::floor(lo / period);',
         new='const double shift = 0.0 * std::floor(lo / period);',
         killer='tests/test_stress_catalogue.py::test_01_each_case_is_within_its_bound[uv-1e6]',
         why='the four-corner sum of the summed-area table cancels at uv = 1e6 unless the box moves near it'),
    dict(name='float64-path-not-watertight', file='raycast/exact.py',
         old='EDGE_SLACK = 1e-12', new='EDGE_SLACK = 0.0',
         killer='tests/test_stress_catalogue.py::test_01_each_case_is_within_its_bound[shared-edges]',
         why="Moller-Trumbore lets a ray exactly through a shared edge slip between both faces"),
    dict(name='guarded-pow-one-square-short', file='core/math/guards.h',
         old='for (auto k = static_cast<int64_t>(n); k > 0; k >>= 1) {', new='for (auto k = static_cast<int64_t>(n) - 1; k > 0; k >>= 1) {',
         killer='tests/test_shading.py::test_10_power_by_squaring_matches_pow',
         why='x^n by repeated squaring must multiply in every bit of n'),
    dict(name='secondary-rays-not-offset', file='raycast/secondary.py',
         old='OFFSET = 1e-5\n', new='OFFSET = 0.0\n',
         killer='tests/test_stress_catalogue.py::test_01_each_case_is_within_its_bound[secondary-self-hits]',
         why='a traced ray starting on its own face re-hits it: it must start off the surface'),
    # --- issue 13: hidden-surface alternatives ------------------------------------------------------
    dict(name='warnock-cover-ignores-depth-ties', file='core/raster/warnock.cpp',
         old='if (items_[r] < items_[best] && !(mine < quantized(low, int_depth))) return -1;',
         new='if (false) return -1;',
         killer='tests/test_visibility.py::test_01_warnock_gives_the_zbuffer_ids_and_depths_exactly[int-tie]',
         why='a region is covered only if its triangle also wins the z-buffer ties (equal stored depth: first drawn)'),
    dict(name='warnock-region-box-without-jitter', file='core/raster/warnock.cpp',
         old='const int64_t X_lo = subpixel * g.i0 + q_.x_lo, X_hi = subpixel * g.i1 + q_.x_hi;',
         new='const int64_t X_lo = subpixel * g.i0, X_hi = subpixel * g.i1;',
         killer='tests/test_visibility.py::test_01_warnock_gives_the_zbuffer_ids_and_depths_exactly',
         why="a region's samples reach as far as their jitter: its box must hold every sample position"),
    dict(name='painter-nearest-first', file='raster/painter.py',
         old='    return np.argsort(-tris.z.max(axis=1), kind="stable")\n',
         new='    return np.argsort(tris.z.max(axis=1), kind="stable")\n',
         killer='tests/test_visibility.py::test_02_painter_equals_the_zbuffer_and_the_ray_caster_where_no_pair_is_misordered',
         why="the painter draws the farthest first"),
    dict(name='painter-front-and-back-swapped', file='raster/painter.py',
         old='    front = np.where(a_front, pairs[:, 0], pairs[:, 1])\n',
         new='    front = np.where(a_front, pairs[:, 1], pairs[:, 0])\n',
         killer='tests/test_visibility.py::test_03_painter_is_wrong_exactly_where_the_cycle_predicts_and_bsp_is_right',
         why='a pair is misordered when its front triangle is drawn first, not its back one'),
    dict(name='bsp-drawn-front-to-back', file='raster/visibility.py',
         old='    order = tree.order(camera.eye_world, back_to_front=True)\n',
         new='    order = tree.order(camera.eye_world, back_to_front=False)\n',
         killer='tests/test_visibility.py::test_03_painter_is_wrong_exactly_where_the_cycle_predicts_and_bsp_is_right',
         why='drawn without a depth test, the BSP order must put the nearest last'),
    dict(name='bsp-fragment-barycentrics-not-composed', file='raster/visibility.py',
         old='    clip_bary = pieces @ tree.fragment_bary[order][fragment]\n',
         new='    clip_bary = pieces\n',
         killer='tests/test_transparency.py::test_01_bsp_layers_blend_to_the_ray_casters_ordered_hits',
         why="a fragment corner's barycentrics must be those in its source face, not in the fragment"),
    dict(name='blend-front-to-back', file='transparency.py',
         old='    for samples, ray_here, color in zip(reversed(layers), reversed(reached), reversed(colors)):\n',
         new='    for samples, ray_here, color in zip(layers, reached, colors):\n',
         killer='tests/test_transparency.py::test_06_different_colours_blend_in_depth_order_to_their_closed_form',
         why='over-blending starts from the deepest layer'),
    dict(name='ray-layers-start-on-the-last-hit', file='transparency.py',
         old='STEP_PAST = 2.0**-20\n', new='STEP_PAST = 0.0\n',
         killer='tests/test_transparency.py::test_01_bsp_layers_blend_to_the_ray_casters_ordered_hits',
         why='a ray started on its last hit finds that surface again'),
    dict(name='portal-camera-cell-from-the-eye', file='culling.py',
         old='    start = camera_cell(scene.cells, camera.image_from_world.inverse[:3, 3])\n',
         new='    start = camera_cell(scene.cells, camera.eye_world)\n',
         killer='tests/test_portals.py::test_01_the_cabinet_behind_the_wall_is_culled_and_the_image_is_unchanged',
         why="the camera's cell holds its position; the gz centre of projection lies behind it"),
    dict(name='portal-near-plane-cells-ignored', file='culling.py',
         old='    views = _cell_views(scene, camera, [start] + _cut_by_near_plane(scene.cells, camera))\n',
         new='    views = _cell_views(scene, camera, [start])\n',
         killer='tests/test_portals.py::test_02_portal_culling_never_removes_a_triangle_the_zbuffer_shows',
         why="a near plane past a wall clips it open: the cell behind is seen without a portal"),
    dict(name='overwrite-past-the-far-plane', file='core/raster/depth.h',
         old='    if (zi == maxint) return false;\n',
         new='',
         killer='tests/test_visibility.py::test_08_painter_and_bsp_draw_nothing_beyond_the_far_plane',
         why='at or beyond MAXINT nothing is visible, whatever the drawing order'),
    dict(name='nested-chunks-wait-on-their-own-pool', file='core/threads.h',
         old='    on_worker() = true;  // while the caller works on the job, work its tiles start runs serially too\n',
         new='',
         killer='tests/test_threads.py::test_04_work_started_on_a_pool_thread_runs_there_serially_instead_of_waiting_on_its_own_pool',
         why='work a tile starts on the caller runs there serially, as on a worker: nested loops never spread out'),
    dict(name='min-rows-ignored', file='threads.py',
         old='    chunk = max(min_rows, -(-n // (CHUNKS_PER_THREAD * threads)))\n',
         new='    chunk = max(1, -(-n // (CHUNKS_PER_THREAD * threads)))\n',
         killer='tests/test_threads.py::test_02_fewer_rows_than_min_rows_run_on_the_calling_thread',
         why='small per-face kernels cost more on threads than they do'),
    dict(name='magma-left-linear', file='report/panels.py',
         old='        return {"table": srgb_encode(linear).astype(np.float32)}\n',
         new='        return {"table": linear.astype(np.float32)}\n',
         killer='tests/test_sheets.py::test_01_magma_is_matplotlibs_map_in_display_values',
         why="OpenImageIO's maps are linear; the sheet holds display values"),
    dict(name='heat-map-interpolates-from-the-wrong-entry', file='report/panels.py',
         old='    below = np.minimum(position.astype(np.int32), len(table) - 2)\n',
         new='    below = np.minimum(np.round(position).astype(np.int32), len(table) - 2)\n',
         killer='tests/test_sheets.py::test_07_the_diverging_map_is_linear_between_its_knots',
         why='rounding the position up steps past the entry below it: colours jump half a step'),
    dict(name='letters-blend-the-wrong-way', file='report/panels.py',
         old='    region[:] = _eight_bit(region / np.float32(255.0) * (1.0 - a) + np.asarray(TEXT, np.float32) * a)\n',
         new='    region[:] = _eight_bit(region / np.float32(255.0) * a + np.asarray(TEXT, np.float32) * (1.0 - a))\n',
         killer='tests/test_sheets.py::test_08_titles_are_dark_glyphs_on_white_paper',
         why='text coverage is the weight of the text colour, not of the paper'),
    dict(name='reduced-heat-keeps-the-largest-not-the-farthest', file='report/panels.py',
         old='    farthest = np.abs(flat).argmax(axis=2)\n', new='    farthest = flat.argmax(axis=2)\n',
         killer='tests/test_sheets.py::test_04_a_wide_heat_map_keeps_a_single_differing_pixel',
         why='a negative difference is as much a difference as a positive one'),
    dict(name='frame-cursor-wraps-a-column-late', file='core/sampling/position.h',
         old='    if (++i < width) return;\n', new='    if (++i <= width) return;\n',
         killer='tests/test_golden.py::test_03_each_scene_and_pipeline_renders_bit_for_bit_as_recorded',
         why="a chunk's rays walk the frame (k, row, col): the column after the last is the next row's first"),
    dict(name='cache-version-keeps-the-dash', file='mesh_cache.py',
         old='            return info.name[len(distribution) + 1:-len(".dist-info")]\n',
         new='            return info.name[len(distribution):-len(".dist-info")]\n',
         killer='tests/test_mesh_cache.py::test_09_the_cache_keys_version_is_the_installed_one',
         why="the cache key's trimesh version is the installed one, as importlib.metadata reads it"),
    dict(name='sheet-float-file-gets-8-bit-values', file='film.py',
         old='        pixels, fmt = np.ascontiguousarray(image, dtype=np.float32) / np.float32(255.0), oiio.FLOAT\n',
         new='        pixels, fmt = np.ascontiguousarray(image, dtype=np.float32), oiio.FLOAT\n',
         killer='tests/test_sheets.py::test_09_a_sheet_holds_the_same_display_values_in_8_bit_and_float_files',
         why='an 8-bit sheet written as floats holds display values in [0, 1], not 0-255'),
    dict(name='trimesh-log-reaches-the-terminal', file='meshes.py',
         old='    logging.getLogger("trimesh").addHandler(logging.NullHandler())\n',
         new='    pass\n',
         killer='tests/test_cli_errors.py::test_08_trimesh_log_records_do_not_reach_the_terminal',
         why="trimesh's log records, a traceback without scipy, stay off a user's terminal"),
    dict(name='lettering-newline-keeps-the-pen', file='report/lettering.py',
         old='            pen, y = x, y + size\n', new='            y = y + size\n',
         killer='tests/test_lettering.py::test_01_the_same_box_and_coverage_as_openimageio',
         why="a new line starts under the first, as render_text starts it"),
    dict(name='lettering-glyphs-merge-instead-of-overwrite', file='report/lettering.py',
         old='        coverage[y0:y1, x0:x1] = bitmap[y0 - top:y1 - top, x0 - left:x1 - left]\n',
         new='        coverage[y0:y1, x0:x1] = np.maximum(coverage[y0:y1, x0:x1], bitmap[y0 - top:y1 - top, x0 - left:x1 - left])\n',
         killer='tests/test_lettering.py::test_01_the_same_box_and_coverage_as_openimageio',
         why="render_text writes each glyph's whole box over its neighbour's, zeros included"),
    dict(name='lettering-advance-measured-from-the-box', file='report/lettering.py',
         old='    advance = oiio.ImageBufAlgo.text_size(character + _TRAILER, size).xend - _trailer_end(size)\n',
         new='    advance = left + width + 1\n',
         killer='tests/test_lettering.py::test_01_the_same_box_and_coverage_as_openimageio',
         why="the pen moves by the glyph's advance, not by its bitmap's width"),
    dict(name='sheet-label-centred-without-its-bearing', file='report/panels.py',
         old='    pen = x - left - ((xend - xbegin) // 2 + xbegin if align == "center" else 0)\n',
         new='    pen = x - left - ((xend - xbegin) // 2 if align == "center" else 0)\n',
         killer='tests/test_lettering.py::test_03_a_sheet_label_is_openimageios_own',
         why="render_text centres the text's box, its first glyph's bearing included"),
    dict(name='cached-arrays-never-read', file='cache_files.py',
         old='    arrays = read_arrays_entry(path)\n    if arrays is None:\n',
         new='    arrays = None\n    if arrays is None:\n',
         killer='tests/test_sheets.py::test_01_magma_is_matplotlibs_map_in_display_values',
         why="a second process reads the magma table (and the glyphs) from the user cache, not OpenImageIO"),
    dict(name='quick-exit-without-flushing', file='cli.py',
         old='        sys.stdout.flush()\n', new='        pass\n',
         killer='tests/test_console.py::test_01_a_piped_render_prints_every_line_and_writes_every_file',
         why="output still in the buffers when the process ends is lost: it is flushed first"),
    dict(name='quick-exit-drops-the-status', file='cli.py',
         old='    os._exit(status)\n', new='    os._exit(0)\n',
         killer='tests/test_console.py::test_02_a_failed_render_keeps_its_status_and_its_one_line',
         why="a failed render's status 2 is the process's"),
    dict(name='parser-without-a-command-has-none', file='cli.py',
         old='        built = command not in COMMANDS or name == command  # the others parse nothing: named, without -h\n',
         new='        built = name == command\n',
         killer='tests/test_cli_contract.py::test_01b_a_command_parsed_alone_has_every_option_it_has_among_all',
         why="castline --help and a misspelt command list every command"),
    dict(name='face-normal-from-the-other-winding', file='core/world/face_geometry.cpp',
         old='  const Vec e1 = minus(p1, p0), e2 = minus(p2, p0);\n', new='  const Vec e1 = minus(p2, p0), e2 = minus(p1, p0);\n',
         killer='tests/test_world.py::test_01_known_normals_and_areas',
         why="a counter-clockwise face's normal points to the side its corners turn left around"),
    dict(name='face-longest-edge-misses-one', file='core/world/face_geometry.cpp',
         old='squared_length(minus(p0, p2))});', new='squared_length(minus(p1, p0))});',
         killer='tests/test_world.py::test_01_known_normals_and_areas',
         why="a sliver is measured against its longest edge, whichever of the three it is"),
    dict(name='raycast-avx2-clone-swaps-x-and-y', file='core/raycast/simd/batch_clones.cpp',
         old='                                       double z_far, const double frame[3], RayBatch& b) {\n'
             '  rays_body(m, x, y, world_from_screen, z_far, frame, b);\n',
         new='                                       double z_far, const double frame[3], RayBatch& b) {\n'
             '  rays_body(m, y, x, world_from_screen, z_far, frame, b);\n',
         killer='tests/test_raycast_clones.py::test_01_every_clone_traces_and_shades_the_references_bits',
         why="every clone traces the reference's rays"),
    dict(name='raycast-clone-variable-misnamed', file='core/raycast/simd/clones.cpp',
         old='CloneChoice chosen("raycast", "CASTLINE_RAYCAST_CLONE");',
         new='CloneChoice chosen("raycast", "CASTLINE_RASTER_CLONE");',
         killer='tests/test_raycast_clones.py::test_02_a_clone_the_cpu_does_not_run_is_refused_in_one_line',
         why="CASTLINE_RAYCAST_CLONE picks the ray caster's clone, and only it"),
    dict(name='gzpixel-imports-the-film-back', file='gzpixel.py',
         old='import numpy as np\n\nROWS_AT_A_TIME',
         new='import numpy as np\n\nfrom castline.film import WRITERS  # noqa: F401\nROWS_AT_A_TIME',
         killer='tests/test_layout.py::test_01_no_module_imports_one_that_imports_it_back',
         why="the film writes GzRender's values through gzpixel, which imports nothing of the film"),
    dict(name='quick-exit-hides-a-failed-write', file='cli.py',
         old='        status = 141 if isinstance(error, BrokenPipeError) else 2\n',
         new='        status = 141 if isinstance(error, BrokenPipeError) else status\n',
         killer='tests/test_console.py::test_04_output_that_cannot_be_written_is_an_error_and_a_gone_reader_is_141',
         why="output lost to a full disk is an error, not a success"),
    dict(name='records-overwrite-a-class-s-own-methods', file='records.py',
         old='        if name not in own:\n', new='        if True:\n',
         killer='tests/test_records.py::test_05_methods_a_class_defines_itself_are_kept',
         why="an __eq__ or __repr__ the class defines itself is kept, as dataclasses keeps it"),
    dict(name='help-without-argparse-s-margin', file='cli.py',
         old='        super().__init__(prog, width=_terminal_columns() - 2)\n',
         new='        super().__init__(prog, width=_terminal_columns())\n',
         killer='tests/test_cli_contract.py::test_01c_help_is_argparses_own_at_the_terminals_width',
         why="castline's help is argparse's own, lines as wide as the terminal less argparse's margin"),
    dict(name='primitive-cache-ignores-parameters', file='mesh_cache.py',
         old='    key = repr([FORMAT, BUILDER, name, sorted(parameters.items()), version("trimesh")])',
         new='    key = repr([FORMAT, BUILDER, name, version("trimesh")])',
         killer='tests/test_mesh_cache.py::test_02_parameters_key_the_cache',
         why='a sphere of another subdivision is another mesh'),
    dict(name='rebuild-clip-bary-transposed', file='core/raster/simd/rebuild_body.h',
         old='b0 * r.q[0] + b1 * r.q[3] + b2 * r.q[6]',
         new='b0 * r.q[0] + b1 * r.q[1] + b2 * r.q[2]',
         killer='tests/test_agreement.py::test_01_eye_inside_a_closed_sphere_both_pipelines_cull_the_same_faces',
         why="a clipped piece's corners carry the source face's barycentrics, corner by corner"),
    dict(name='streamed-raster-chunk-in-rows', file='raster/pipeline.py',
         old='            on_chunk(samples, lo * width, hi * width)\n', new='            on_chunk(samples, lo, hi)\n',
         killer='tests/test_shading.py::test_11b_the_rasterizer_streams_its_shading_too_with_the_same_colours',
         why='a chunk of sample rows is width samples a row'),
    dict(name='float64-reference-streamed', file='render.py',
         old='    if plan.runs("streamed shading") and pipeline != "float64":\n',
         new='    if plan.runs("streamed shading"):\n',
         killer='tests/test_stress_catalogue.py::test_01_each_case_is_within_its_bound',
         why='the float64 reference returns its samples whole: nothing would shade them'),
    # --- issue 23: the contract layer (defaults, aliases, metric reductions, formats, orders) -----------
    dict(name="mesh-cache-key-without-loader", file="mesh_cache.py",
         old="key = repr([FORMAT, BUILDER, path.suffix.lower(),", new="key = repr([FORMAT, path.suffix.lower(),",
         killer="tests/test_mesh_cache.py::test_08_a_changed_mesh_loader_never_reads_what_an_older_one_stored",
         why="a cached mesh file must not outlive the code that read it (a uv-flip fix was invisible behind it)"),
    dict(name="render-both-without-timings", file="cli.py",
         old='        print(f"{name}: " + ", ".join(f"{k} {v * 1e3:.1f} ms" for k, v in result.timings.items()))\n',
         new="        pass\n",
         killer="tests/test_cli_plan.py::test_10_bare_castline_renders_the_default_comparison",
         why="a render of both pipelines prints each pipeline's stage timings, as a single-pipeline render does"),
    # -- scene-key defaults and aliases (the schema)
    dict(name="schema-camera-fov-default", file="scene/schema.py",
         old='K("camera", "fov", "number", 35.0,', new='K("camera", "fov", "number", 40.0,',
         killer="tests/test_scene_contract.py::test_02_the_schema_default_is_the_documented_one[camera.fov]",
         why="README: fov defaults to 35 degrees; the reader takes the default from the schema"),
    dict(name="schema-camera-up-default", file="scene/schema.py",
         old='K("camera", "up", "vec3", (0.0, 1.0, 0.0),', new='K("camera", "up", "vec3", (0.0, 0.0, 1.0),',
         killer="tests/test_scene_contract.py::test_03_a_file_leaving_the_key_out_gets_the_documented_default[camera.up]",
         why="the world's up is +Y unless a file says otherwise"),
    dict(name="schema-environment-intensity-default", file="scene/schema.py",
         old='K("environment", "intensity", "number", 1.0,', new='K("environment", "intensity", "number", 0.5,',
         killer="tests/test_scene_contract.py::test_03_a_file_leaving_the_key_out_gets_the_documented_default[environment.intensity]",
         why="an environment's radiance is the file's unless scaled"),
    dict(name="schema-texture-wrap-default", file="scene/schema.py",
         old='K("texture", "wrap", "str", "repeat",', new='K("texture", "wrap", "str", "clamp",',
         killer="tests/test_scene_contract.py::test_03_a_file_leaving_the_key_out_gets_the_documented_default[texture.wrap]",
         why="textures repeat outside [0, 1] by default"),
    dict(name="filter-gaussian-default-radius", file="filters.py",
         old='DEFAULT_RADIUS = {"box": 0.5, "tent": 1.0, "gaussian": 2.0}',
         new='DEFAULT_RADIUS = {"box": 0.5, "tent": 1.0, "gaussian": 1.5}',
         killer="tests/test_scene_contract.py::test_09_computed_defaults",
         why="the gaussian's default radius is 2 pixels (s = 0.5), as Mitsuba's gaussian"),
    dict(name="ggx-roughness-not-squared", file="shading/ggx.py",
         old='ALIASES = {"roughness": ("alpha", lambda r: r * r,', new='ALIASES = {"roughness": ("alpha", lambda r: r,',
         killer="tests/test_scene_contract.py::test_06_ggx_roughness_reaches_the_shader_as_alpha_squared",
         why="roughness r means alpha = r^2; the Mitsuba translator gets the mapped alpha, so only this sees it"),
    dict(name="mirror-reflect-not-its-reflectance", file="scene/reader.py",
         old='response = replace(response, reflect=np.array(values["specular_reflectance"], np.float64))',
         new='response = replace(response, reflect=np.ones(3))',
         killer="tests/test_scene_contract.py::test_07_a_mirror_reflects_the_environment_at_its_specular_reflectance",
         why="a mirror's environment weight is its specular_reflectance"),
    dict(name="physical-light-without-pi", file='core/shading/physical.cpp',
         old='const double w = std::numbers::pi * lz;', new='const double w = lz;',
         killer="tests/test_scene_contract.py::test_11_a_directional_light_of_colour_c_delivers_irradiance_pi_c",
         why="a directional light of colour c delivers irradiance pi c (so Lambert's kd is the classic diffuse)"),
    dict(name="physical-ambient-times-pi", file='core/shading/physical.cpp',
         old='r = a.r * t.ambient[0], g = a.g * t.ambient[1], b = a.b * t.ambient[2];',
         new='r = pi * a.r * t.ambient[0], g = pi * a.g * t.ambient[1], b = pi * a.b * t.ambient[2];',
         killer="tests/test_scene_contract.py::test_13_an_ambient_light_adds_the_albedo_times_its_colour",
         why="an ambient light La adds (diffuse albedo) x La: no pi (a radiance, not an irradiance)"),
    dict(name="validate-default-raycast", file="cli.py",
         old='parser.add_argument("--pipeline", choices=("scanline", "raycast"), default="scanline",',
         new='parser.add_argument("--pipeline", choices=("scanline", "raycast"), default="raycast",',
         killer="tests/test_cli_contract.py::test_01_command_defaults_are_the_documented_ones",
         why="validate compares with the rasterizer unless --pipeline raycast"),
    dict(name="render-default-name-without-pipeline", file="cli.py",
         old='Path("out") / f"{stem}-{pipeline}.png"', new='Path("out") / f"{stem}.png"',
         killer="tests/test_cli_contract.py::test_02_a_single_pipeline_render_writes_out_scene_pipeline_png",
         why="README: -o defaults to out/<scene>-<pipeline>.png"),
    dict(name="sweep-reference-1024", file="commands/sweep.py",
         old="    reference_spp: int = 4096\n", new="    reference_spp: int = 1024\n",
         killer="tests/test_cli_contract.py::test_03_the_sweep_runs_the_documented_sample_counts_against_a_4096_spp_reference",
         why="the sweep's converged reference is a 4096-spp Mitsuba path render"),
    dict(name="sweep-columns-flip-rmse", file="commands/sweep.py",
         old='"spp", "seconds", "rmse", "flip", "nonfinite")', new='"spp", "seconds", "flip", "rmse", "nonfinite")',
         killer="tests/test_cli_contract.py::test_04_sweep_csv_columns_are_in_the_documented_order",
         why="sweep.csv's columns are documented in this order"),
    dict(name="spp-override-drops-seed", file="scene/reader.py",
         old="spp, seed=render.seed)", new="spp, seed=0)",
         killer="tests/test_cli_contract.py::test_05_spp_on_the_command_line_keeps_the_scenes_jitter_seed",
         why="--spp keeps the scene's pattern, its seed included"),
    dict(name="threads-0-is-one", file="threads.py",
         old="    return threads or _default[0]\n", new="    return threads or 1\n",
         killer="tests/test_cli_contract.py::test_06_threads_0_means_one_per_core",
         why="render.threads = 0 means one thread per core"),
    dict(name="half-step-is-one-step", file="metrics.py",
         old="HALF_STEP = 0.5 * ONE_STEP\n", new="HALF_STEP = ONE_STEP\n",
         killer="tests/test_cli_contract.py::test_07_a_pixel_differs_when_it_is_more_than_half_an_8_bit_step_away",
         why="a pixel differs when an 8-bit image of it would: by more than half a step"),
    dict(name="ppm-written-as-float", file="film.py",
         old='".ppm": "uint8"', new='".ppm": "uint16"',
         killer="tests/test_cli_contract.py::test_08_ppm_files_are_binary_p6_with_8_bit_codes_round_255_c_clamped",
         why="PPM files are 8-bit P6 like GzRender's frame buffer"),
    dict(name="max-anisotropy-ignored", file="shading/texture_table.py",
         old="row[PROBES] = len(images), len(pyramid), spec.max_anisotropy", new="row[PROBES] = len(images), len(pyramid), 16",
         killer="tests/test_cli_contract.py::test_09_max_anisotropy_reaches_the_texture_table",
         why="texture.max_anisotropy caps the anisotropic filter's probes"),
    dict(name="env-8bit-not-decoded", file="scene/environment.py",
         old="checked_texels(load_texture(path), path, intensity)", new="checked_texels(load_texture(path, srgb=False), path, intensity)",
         killer="tests/test_cli_contract.py::test_10_an_8_bit_environment_map_is_srgb_decoded_and_an_exr_is_not",
         why="8- and 16-bit environment maps are sRGB-decoded; EXR and HDR are linear"),
    dict(name="normal-map-srgb-default", file="scene/textures.py",
         old='normal_map = _texture(m, "normal_map", srgb=False)', new='normal_map = _texture(m, "normal_map", srgb=True)',
         killer="tests/test_cli_contract.py::test_11_normal_and_bump_maps_are_read_linear_unless_a_file_says_srgb",
         why="a normal map holds directions, not colours: read linear"),
    # -- lobes of every model and variant (known answers)
    dict(name="disney-sheen-over-pi", file='core/shading/disney_reference.h',
         old='const double sheen_ = lobe != lobe_diffuse ? fh * p[sheen] : 0.0;',
         new='const double sheen_ = lobe != lobe_diffuse ? inv_pi * fh * p[sheen] : 0.0;',
         killer="tests/test_lobes_known.py::test_12_disney_sheen_is_sheen_f_h_times_the_tinted_sheen_colour_without_pi",
         why="the sheen F_H sheen C_sheen has no 1/pi (BRDF.md; the reference shader)"),
    dict(name="disney-clearcoat-without-quarter", file='core/shading/disney_reference.h',
         old='const double coat = 0.25 * p[clearcoat] * sg_isotropic(l.z, 0.25)',
         new='const double coat = p[clearcoat] * sg_isotropic(l.z, 0.25)',
         killer="tests/test_lobes_known.py::test_14_disney_clearcoat_is_a_quarter_of_clearcoat_times_gtr1_fresnel_0_04"
                "_and_g_of_alpha_0_25",
         why="the clearcoat weight is 0.25 clearcoat (BRDF.md item 5): 4x too bright without it"),
    dict(name="disney-2012-alpha-g-not-squared", file='core/shading/disney_reference.h',
         old='const double ag = math::power<2>(0.5 + 0.5 * roughness_);', new='const double ag = 0.5 + 0.5 * roughness_;',
         killer="tests/test_lobes_known.py::test_13_disney_specular_is_anisotropic_gtr2_schlick_and_the_variants_g",
         why="Burley 2012 section 5.6: alpha_g = (0.5 + roughness / 2)^2"),
    dict(name="disney-retro-fd90-half", file='core/shading/disney_reference.h',
         old='fd90 = 0.5 + 2.0 * roughness_ * l_dot_h * l_dot_h;', new='fd90 = 0.5 + roughness_ * l_dot_h * l_dot_h;',
         killer="tests/test_lobes_known.py::test_10_disney_retro_reflection_is_the_2015_term_and_roughness_0_leaves"
                "_the_fresnel_shadowed_lambert",
         why="F_D90 = 0.5 + 2 roughness cos^2 theta_d (R_R = 2 r cos^2 theta_d), not F_ss90's roughness cos^2"),
    dict(name="disney-sga-light-view-mixed", file='core/shading/disney_reference.h',
         old='gs = sga(l, a.x, a.y) * sga(v, a.x, a.y);',
         new='gs = sga({l.x, v.y, l.z}, a.x, a.y) * sga({v.x, l.y, v.z}, a.x, a.y);',
         killer="tests/test_lobes_known.py::test_13_disney_specular_is_anisotropic_gtr2_schlick_and_the_variants_g",
         why="the 2014 G projects each direction's own tangent components"),
    dict(name="blinn-approx-over-2-pi", file='core/shading/blinn_phong.cpp',
         old='return (n + 8.0) * 0.125 * inv_pi;', new='return (n + 8.0) * 0.5 * inv_pi;',
         killer="tests/test_lobes_known.py::test_04_blinn_phong_is_kd_over_pi_plus_ks_c_n_cos_theta_h_to_the_n",
         why="the approximate Blinn-Phong constant is (n + 8) / (8 pi), not Phong's 2 pi"),
    dict(name="phong-exponent-plus-one", file='core/shading/phong.cpp',
         old='math::guarded_pow(r_dot_v, p[exponent])', new='math::guarded_pow(r_dot_v, p[exponent] + 1.0)',
         killer="tests/test_lobes_known.py::test_02_normalised_phong_lobe_is_n_plus_2_over_2_pi_times_cos_alpha"
                "_to_the_n",
         why="the lobe is cos^n(alpha); cos^(n+1) is the integrand of its normalisation"),
    dict(name="ggx-without-quarter", file='core/shading/ggx.h',
         old='const double common = d * g / (4.0 * l.z * v.z);', new='const double common = d * g / (l.z * v.z);',
         killer="tests/test_lobes_known.py::test_07_ggx_d_and_g_at_an_oblique_pair_are_walters",
         why="Walter et al. 2007 eq. 20: F G D / (4 |i.n| |o.n|)"),
    dict(name="mitsuba-llvm-without-libllvm-19", file="reference/mitsuba.py",
         old="            usable = False\n", new="            usable = True\n",
         killer="tests/test_mitsuba.py::test_07_without_libllvm_19_the_reference_renders_with_scalar_rgb_instead_of_aborting",
         why="Dr.Jit left to find LLVM itself loads Debian 12's LLVM 15, which aborts the process on render"),
    # -- metric reductions and image formats
    dict(name="png-alpha-premultiplied", file="film.py",
         old='    config.attribute("oiio:UnassociatedAlpha", 1)\n', new="",
         killer="tests/test_image_formats.py::test_04_a_png_with_alpha_below_1_keeps_its_colour_and_drops_the_alpha",
         why="OpenImageIO multiplies a PNG's straight alpha in unless asked not to; castline drops alpha"),
    dict(name="validate-grey-alpha-not-broadcast", file="film.py",
         old="if pixels.shape[2] < 3 else pixels[..., :3]", new="if pixels.shape[2] == 1 else pixels[..., :3]",
         killer="tests/test_image_formats.py::test_02_validate_reads_each_format_and_depth_as_its_stored_display_values_in_rgb",
         why="a grey + alpha image is grey, as a validate input and as a texture (flat_layout uses the same helper)"),
    dict(name="rmse-mean-of-channel-rmses", file="metrics.py",
         old='"rmse": float(np.sqrt(mse)),',
         new='"rmse": float(np.mean(np.sqrt(np.mean(difference**2, axis=0)))),',  # the finite pixels' rows (n, 3)
         killer="tests/test_metrics_contract.py::test_01_one_channel_of_one_pixel_gives_rmse_over_all_3hw_values_psnr"
                "_for_peak_1_and_its_max_abs",
         why="RMSE is the root of the mean over every channel of every pixel (3 h w values), not a per-channel mean"),
    dict(name="psnr-peak-reference-max", file="metrics.py",
         old="10.0 * np.log10(1.0 / mse)", new="10.0 * np.log10(a.max() ** 2 / mse)",
         killer="tests/test_metrics_contract.py::test_03_psnr_takes_a_peak_of_1_whatever_the_reference_holds",
         why="PSNR is for a peak of 1 (metrics.image_metrics), not the reference's largest value"),
    dict(name="over-1-255-inclusive", file="metrics.py",
         old="> ONE_STEP).mean()", new=">= ONE_STEP).mean()",
         killer="tests/test_metrics_contract.py::test_04_share_over_1_255_counts_pixels_whose_largest_channel_exceeds"
                "_one_step_strictly",
         why="a pixel counts when some channel differs by more than 1/255: exactly one step is not over"),
    dict(name="half-exr-srgb-decoded", file="shading/textures.py",
         old="(oiio.FLOAT, oiio.HALF, oiio.DOUBLE)", new="(oiio.FLOAT, oiio.DOUBLE)",
         killer="tests/test_image_formats.py::test_01_a_texture_of_each_format_and_depth_is_read_as_the_readme"
                "_documents",
         why="float files are linear, half-float EXRs too: only 8- and 16-bit files are sRGB-decoded"),
    dict(name="sixteen-bit-texture-linear", file="shading/textures.py",
         old="floating = buf.spec().format.basetype in (oiio.FLOAT, oiio.HALF, oiio.DOUBLE)",
         new="floating = buf.spec().format.size() > 1",
         killer="tests/test_image_formats.py::test_01_a_texture_of_each_format_and_depth_is_read_as_the_readme"
                "_documents",
         why="16-bit PNG and PPM files are sRGB-decoded like 8-bit ones (README, Textures): depth is not linearity"),
    dict(name="share-rounded-to-nothing", file="metrics.py",
         old="    if count and float(text[:-1]) == 0.0:\n", new="    if False:\n",
         killer="tests/test_metrics_contract.py::test_12_a_share_is_printed_with_its_count_where_two_decimals_would_hide_it",
         why="'0.00 %' hid 4 differing pixels: a share that rounds to 0 is printed with its count"),
    # -- documented orders and tie rules
    dict(name="bsp-coplanar-fragment-sent-front", file="core/raster/bsp/plane.cpp",
         old="if (above == 0 && below == 0) return Side::on;", new="if (above == 0 && below == 0) return Side::front;",
         killer="tests/test_orders.py::test_05_coplanar_fragments_stay_at_their_node_so_the_same_face_wins_their_overlap_from_either_side",
         why="a fragment in a node's plane stays at that node (README, bsp), not in its front subtree"),
    dict(name="bsp-cut-from-either-endpoint", file="core/raster/bsp/cut.cpp",
         old="precedes(corner[a], corner[b]) ? std::pair(a, b) : std::pair(b, a)", new="std::pair(a, b)",
         killer="tests/test_bsp.py::test_08_faces_cut_along_their_shared_edge_get_the_same_point",
         why="an edge is cut from its lexicographically first endpoint, so both faces along it get the same point"),
    dict(name="bsp-near-subtree-first", file="core/raster/bsp/order.cpp",
         old="const int64_t near = s > 0.0 ?", new="const int64_t near = s <= 0.0 ?",
         killer="tests/test_bsp.py::test_04_back_to_front_is_a_depth_order_along_every_ray",
         why="the subtree on the eye's side of a node's plane is drawn after the node, not before it"),
    dict(name="bsp-plane-ties-to-first-candidate", file="core/raster/bsp/choice.cpp",
         old="if (rank(counts) <= best && count_of(counts, Side::on) >= 0)",
         new="if (rank(counts) < best && count_of(counts, Side::on) >= 0)",
         killer="tests/test_bsp.py::test_11_the_tree_of_a_soup_is_bit_for_bit_the_one_the_numba_kernels_built",
         why="of equal scores the last candidate wins (raster/bsp.py, Plane choice): the tree is the one recorded"),
    dict(name="painter-key-centroid", file="raster/painter.py",
         old='    return np.argsort(-tris.z.max(axis=1), kind="stable")\n',
         new='    return np.argsort(-tris.z.mean(axis=1), kind="stable")\n',
         killer="tests/test_orders.py::test_01_the_painter_sorts_by_the_farthest_corner_not_the_nearest_the_centroid_or_the_first",
         why="the painter's key is a triangle's farthest corner z, not its mean depth"),
    dict(name="painter-ties-reverse-submission", file="raster/painter.py",
         old='    return np.argsort(-tris.z.max(axis=1), kind="stable")\n',
         new='    return np.lexsort((-np.arange(len(tris.z)), -tris.z.max(axis=1)))\n',
         killer="tests/test_orders.py::test_02_painter_ties_on_the_farthest_corner_keep_submission_order_so_the_last_submitted_is_on_top",
         why="equal painter keys keep submission order (a stable sort): the later submitted is drawn last"),
    dict(name='zbuffer-float-ties-keep-last', file='core/raster/depth.h',
         old='return nearer(zf, stored, static_cast<float>(maxint_z), mode);',
         new='return nearer(zf, stored, static_cast<float>(maxint_z), Mode::depth_test_last);',
         killer="tests/test_orders.py::test_03_zbuffer_ties_are_judged_on_the_stored_depth_and_keep_the_first_drawn",
         why="the float z-buffer writes only if the float32 depth is less: equal stored depths keep the first drawn"),
    dict(name="float64-ties-to-higher-face", file="raycast/exact.py",
         old="best = np.argmin(t, axis=1)", new="best = t.shape[1] - 1 - np.argmin(t[:, ::-1], axis=1)",
         killer="tests/test_orders.py::test_04_the_float64_ray_caster_gives_equal_hits_to_the_lower_face_index",
         why="the float64 ray caster gives hits at equal t to the lower face index"),
    dict(name="bsp-on-plane-corner-to-back-only", file="core/raster/bsp/cut.cpp",
         old="if (d[a] >= -epsilon) front.put(corner[a]);", new="if (d[a] > epsilon) front.put(corner[a]);",
         killer="tests/test_orders.py::test_06_a_cut_puts_corners_on_the_plane_into_both_pieces_and_a_face_touching_it_is_not_cut",
         why="Sutherland-Hodgman puts a corner on the cutting plane into both pieces"),
    dict(name='fill-rule-left-bottom', file='core/raster/fixed_point.h',
         old='yb < ya || (yb == ya && xb > xa)',
         new='yb < ya || (yb == ya && xb < xa)',
         killer="tests/test_orders.py::test_07_a_fan_around_a_sample_covers_its_centre_and_spokes_once_top_left_and_by_every_toucher_without",
         why="a sample on a horizontal edge belongs to the triangle below it (top edge), not above (bottom edge)"),
    # --- issue 26: validate judges by robust measures, combines mistakes, finds non-finite pixels --------------
    dict(name="validate-explains-by-rmse-only", file="commands/validate.py",
         old="""    return ((before.share > 0 and after.share <= EXPLAINS * before.share) or after.rmse <= EXPLAINS * before.rmse
            or (before.median > HALF_STEP and after.median <= EXPLAINS * before.median))""",
         new="    return after.rmse <= EXPLAINS * before.rmse",
         killer="tests/test_validate_findings.py::test_01_a_shift_under_a_few_changed_pixels_is_named_and_what"
                "_remains_is_the_changed_pixels",
         why="a mistake is judged by how much of the difference it removes, robustly: a few unrelated pixels keep "
             "most of the RMSE"),
    dict(name="validate-one-mistake-only", file="commands/validate.py",
         old="MAX_MISTAKES = 3", new="MAX_MISTAKES = 1",
         killer="tests/test_validate_findings.py::test_04_a_shift_and_a_gamma_at_once_are_both_named",
         why="mistakes combine: a shift and a gamma at once are both named"),
    dict(name="validate-nonfinite-matches", file="commands/validate.py",
         old='differs = metrics["max_abs"] > HALF_STEP or metrics["nonfinite"] > 0',
         new='differs = metrics["max_abs"] > HALF_STEP',
         killer="tests/test_validate_findings.py::test_06_one_nan_and_one_inf_pixel_exit_1_and_are_named",
         why="an image with a NaN or infinite pixel never matches (a NaN compares false)"),
    dict(name="metrics-nonfinite-uncounted", file="metrics.py",
         old='"nonfinite": int((~finite).sum()),', new='"nonfinite": 0,',
         killer="tests/test_nonfinite.py::test_01_a_nan_and_an_inf_pixel_are_counted_and_the_other_pixels_measured"
                "_alone",
         why="compare, sweep and validate count the pixels left out of their statistics"),
    # --- issue 26: sheets say what they measured --------------------------------------------------------------
    dict(name="painter-order-unexplained", file="commands/compare.py",
         old='cause[painter_misordered(scene, prepared, b).ravel()[index]] = CAUSES.index("painter order")',
         new="pass",
         killer="tests/test_sheets_statistics.py::test_03_the_painter_s_known_errors_are_painter_order_not_unexplained",
         why="the painter's known errors are their own cause, painter order, not unexplained"),
    dict(name="signed-heat-map-mean-of-channels", file="report/sheets.py",
         old="    signed = signed_difference(a, b)\n",
         new="    signed = (b - a).mean(axis=2)\n",
         killer="tests/test_sheets_statistics.py::test_01_a_signed_heat_map_s_colour_bar_spans_the_max_abs_its_title"
                "_names",
         why="the colour bar's range is the statistic its title names (max abs), not the largest channel mean"),
    dict(name="cause-panel-first-cause", file="report/sheets.py",
         old="np.maximum.at(labels,", new="np.minimum.at(labels,",
         killer="tests/test_sheets_statistics.py::test_04_the_visibility_panel_colours_each_pixel_by_cause_with_a"
                "_legend",
         why="each differing pixel is coloured by the cause of its samples"),
    dict(name="compare-renders-not-written", file="cli.py",
         old="                write_image(path, comparison.images[name])", new="                pass",
         killer="tests/test_compare_outputs.py::test_01_compare_writes_each_render_as_exr_and_png_beside_the_sheet",
         why="compare writes its three renders beside the sheet, .exr and .png"),
    dict(name="sweep-row-timed-cold", file="commands/sweep.py",
         old="    run()\n    times, result = [], None", new="    times, result = [], None",
         killer="tests/test_sweep.py::test_04_every_row_is_timed_warm_after_an_untimed_call",
         why="every sweep row is timed warm: one untimed call first"),
    dict(name="sweep-points-unlabelled", file="commands/sweep.py",
         old="        for r in members:  # each point labelled with its samples per pixel",
         new="        for r in members[:0]:",
         killer="tests/test_sweep.py::test_05_the_plot_labels_every_point_with_its_spp",
         why="the sweep plot labels each point with its spp"),
    # --- issue 26: the stress report ------------------------------------------------------------------------
    dict(name="stress-bound-sentences-repeated", file="commands/stress/report.py",
         old="seen += [s for s in _sentences(case.bound) if s not in seen]",
         new="seen += [s for s in _sentences(case.bound)]",
         killer="tests/test_stress_report.py::test_01_each_bound_sentence_is_listed_once_and_each_case_names_its"
                "_sentences",
         why="the report lists each bound sentence once, not once per case"),
    dict(name="stress-no-difference-thumbnails", file="commands/stress/report.py",
         old='if reference is not None and label != "float64":', new="if False:",
         killer="tests/test_stress_report.py::test_02_each_rendered_thumbnail_has_its_difference_from_float64_beside_it",
         why="each rendered thumbnail has its difference from float64 beside it"),
    dict(name="stress-case-untimed", file="commands/stress/study.py",
         old="        seconds = time.perf_counter() - start\n", new="        seconds = 0.0\n",
         killer="tests/test_stress_report.py::test_03_each_case_s_time_is_measured_and_reported",
         why="the report gives the time each case took"),
    dict(name="stress-relative-measure-hidden", file="commands/stress/report.py",
         old='return text if relative == metrics[f"{name}_max_error"] else f"{text} (relative {relative:.2g})"',
         new="return text",
         killer="tests/test_stress_report.py::test_04_a_large_absolute_error_shows_the_relative_measure_that_passed_it",
         why="a case that passes with a large absolute error shows the relative measure"),
    # --- issue 25: the vectorised classic Phong lanes (src/core/shading/simd/) -------------------------------
    dict(name="simd-lanes-mix-objects", file="core/shading/simd/phong_tile.h",
         old="if (!pending[k] || tile.obj[k] != obj) continue;", new="if (!pending[k]) continue;",
         killer="tests/test_shading_clones.py::test_01_every_clone_gives_the_per_sample_shade_point_bit_for_bit",
         why="a kernel call shades one object's lanes with that object's constants"),
    dict(name="simd-back-lights-skipped", file="core/shading/simd/phong_body.h",
         old="w.facing[k] = (front | back) ? 1.0 : 0.0;", new="w.facing[k] = front ? 1.0 : 0.0;",
         killer="tests/test_shading_clones.py::test_01_every_clone_gives_the_per_sample_shade_point_bit_for_bit",
         why="the classic model shades a light with N flipped when N.L and N.E are both negative"),
    dict(name="simd-squaring-drops-top-bit", file="core/shading/simd/phong_body.h",
         old="for (auto e = static_cast<int64_t>(spec); e > 0; e >>= 1) {",
         new="for (auto e = static_cast<int64_t>(spec); e > 1; e >>= 1) {",
         killer="tests/test_shading_clones.py::test_01_every_clone_gives_the_per_sample_shade_point_bit_for_bit",
         why="an integer exponent is guarded_pow's repeated squaring, every bit of it"),
    dict(name="simd-cancelled-normal-not-face-normal", file="core/shading/simd/phong_body.h",
         old="w.nx[k] = ok ? x : w.gx[k],", new="w.nx[k] = ok ? x : 0.0,",
         killer="tests/test_shading_clones.py::test_01_every_clone_gives_the_per_sample_shade_point_bit_for_bit",
         why="an interpolated normal that cancels falls back to the face normal (shading_normal)"),
    dict(name="simd-frame-ignores-tangent", file="core/shading/simd/physical_body.h",
         old="f.xx[k] = blend(made, ux, 1.0 + sign * nx * nx * a)", new="f.xx[k] = blend(false, ux, 1.0 + sign * nx * nx * a)",
         killer="tests/test_shading_clones.py::test_01_every_clone_gives_the_per_sample_shade_point_bit_for_bit",
         why="the physical lanes' frame is tangent_frame's: Gram-Schmidt on the face tangent where it has one"),
    dict(name="simd-blinn-phong-unnormalised", file="core/shading/simd/physical_body.h",
         old="const double lobe = blend(f.exists[k] != 0.0, c * f.power[k], 0.0);",
         new="const double lobe = blend(f.exists[k] != 0.0, f.power[k], 0.0);",
         killer="tests/test_shading_clones.py::test_01_every_clone_gives_the_per_sample_shade_point_bit_for_bit",
         why="the Blinn-Phong lanes' lobe is C(n) (N.H)^n, normalised as the per-sample blinn_phong_evaluate"),
    dict(name="simd-disney-variant-ignored", file="core/shading/simd/physical_body.h",
         old="if (p[disney_columns::variant] == variant_mitsuba)", new="if (false)",
         killer="tests/test_shading_clones.py::test_01_every_clone_gives_the_per_sample_shade_point_bit_for_bit",
         why="the Disney lanes shade each object's variant (disney_lobe's choice): mitsuba is not the 2014 reference"),
    dict(name="lanes-in-place-ignore-the-object", file="core/shading/simd/phong_tile.h",
         old="    if (!vector[k] || tile.obj[k] != tile.obj[0]) return false;\n",
         new="    if (!vector[k]) return false;\n",
         killer="tests/test_shading_clones.py::test_01c_tiles_of_one_object_shaded_in_place_and_tiles_of_two_give_shade_point_bit_for_bit",
         why="a tile is shaded from its own lanes only where they all show one object: one object's constants"),
    dict(name="gather-keeps-the-first-object-s-lookups", file="core/shading/tile_gather.cpp",
         old="    if (obj != object.obj) object = ObjectLookups(obj, mesh, lighting);\n",
         new="    if (object.obj < 0) object = ObjectLookups(obj, mesh, lighting);\n",
         killer="tests/test_shading_clones.py::test_01c_tiles_of_one_object_shaded_in_place_and_tiles_of_two_give_shade_point_bit_for_bit",
         why="each hit's face, mode, material and eye are its own object's: looked up again where the object changes"),
    dict(name="lanes-in-place-drop-the-last", file="core/shading/simd/phong_tile.h",
         old="    tile.lanes.count = tile.count;\n", new="    tile.lanes.count = tile.count - 1;\n",
         killer="tests/test_shading_clones.py::test_02_the_phong_golden_cases_render_bit_for_bit_under_every_clone",
         why="every hit of a tile shaded in place is written: the last one too"),
    # --- issue 29: GzRender compatibility --------------------------------------------------------
    dict(name="asc-header-must-say-triangle", file="meshes.py",
         old="if len(header) != 1 or _is_number(header[0]):", new='if header[0].lower() != "triangle":',
         killer="tests/test_asc_reader.py::test_02_header_words_line_ends_and_blanks_give_the_plain_files_triangles",
         why="GzRender reads a triangle's header with fscanf(\"%s\"): any word, triangle1 or free text, is a header"),
    dict(name="asc-bare-cr-not-a-line-end", file="meshes.py",
         old='.replace("\\r", "\\n")', new='.replace("\\r", " ")',
         killer="tests/test_asc_reader.py::test_02_header_words_line_ends_and_blanks_give_the_plain_files_triangles",
         why="classic Mac files end lines with a bare CR"),
    dict(name="camera-handedness-ignored", file="camera.py",
         old='x = np.cross(y, z) if handedness == "left" else np.cross(z, y)', new="x = np.cross(y, z)",
         killer="tests/test_handedness.py::test_01_the_right_handed_camera_is_glu_look_at_and_the_left_its_mirror",
         why="handedness = 'right' is gluLookAt's view: screen right = forward x up"),
    dict(name="mitsuba-mirrors-right-handed-views", file="reference/mitsuba.py",
         old="return image[:, ::-1] if mirrored(scene.camera) else image", new="return image[:, ::-1]",
         killer="tests/test_handedness.py::test_08_mitsuba_sees_the_right_handed_view_unmirrored_face_for_face",
         why="Mitsuba's camera is right-handed: only a left-handed castline view is its mirror"),
    dict(name="handedness-moves-image-lights", file="scene/reader.py",
         old='if light.space == "image" else light for light in self.lights]',
         new='if False else light for light in self.lights]',
         killer="tests/test_handedness.py::test_05_an_image_space_light_stays_on_screen_right_under_both",
         why="an image-space light stays fixed in image space when the camera's handedness changes"),
    dict(name="validate-x-flip-without-handedness", file="commands/mistakes.py",
         old="scene_change=lambda s: s.with_handedness(other_hand), moves_camera=True),",
         new="scene_change=lambda s: s, moves_camera=True),",
         killer="tests/test_handedness.py::test_06_validate_names_handedness_for_a_right_handed_image",
         why="validate's 'x flipped' renders the other handedness for its evidence"),
    dict(name="gz-8-bit-files-rounded", file="gzpixel.py",
         old="            out[lo:lo + ROWS_AT_A_TIME] = to_gz12(rows) >> 4\n",
         new="            out[lo:lo + ROWS_AT_A_TIME] = np.round(np.clip(rows, 0.0, 1.0) * 255.0)\n",
         killer="tests/test_gz_profile.py::test_05_gz_pixel_values_are_the_hand_computed_12_bit_truncation_with_the_low_4_bits_dropped",
         why="GzRender's 8-bit files drop the low 4 bits of the truncated 12-bit value"),
    dict(name="profile-overrides-the-file", file="scene/profiles.py",
         old="        if key not in table:\n", new="        if True:\n",
         killer="tests/test_gz_profile.py::test_01_the_gz_profile_presets_the_keys_the_file_leaves_out_and_the_file_wins",
         why="a profile is a preset: any key the file sets wins"),
    dict(name="depth-ties-last-ignored", file="raster/traverse.py",
         old='depth_test = DEPTH_TEST_LAST if depth_ties == "last" else DEPTH_TEST',
         new="depth_test = DEPTH_TEST",
         killer="tests/test_gz_profile.py::test_08_coplanar_overlap_goes_to_the_first_or_last_drawn",
         why="depth_ties = 'last' writes on z <= stored: the last drawn of equal depths wins"),
    dict(name="flush-header-ends-in-lf", file="gzpixel.py",
         old='FLUSH_HEADER = "P6 {width} {height} 255\\r"', new='FLUSH_HEADER = "P6 {width} {height} 255\\n"',
         killer="tests/test_gz_profile.py::test_06_the_ppm_is_the_homework_flush",
         why="the homework's GzFlushDisplay2File ends the P6 header with a CR"),
    dict(name="float-coverage-snapped", file="raster/traverse.py",
         old='coverage == "float", zbuf_i,', new="False, zbuf_i,",
         killer="tests/test_float_coverage.py::test_01_float_coverage_is_the_float64_point_in_triangle_test",
         why="coverage = 'float' tests the float64 edges at the exact sample positions, without snapping"),
    dict(name="float-edge-from-each-triangle-s-own-order", file="core/raster/float_edges.h",
         old="  const bool canonical = ay < by || (ay == by && ax < bx);\n",
         new="  const bool canonical = true;\n",
         killer="tests/test_float_coverage.py::test_06_an_unsnapped_shared_edge_covers_each_of_its_samples_once",
         why="a shared edge evaluated from each triangle's own corner order can leave a sample to neither"),
    dict(name="float-coverage-without-top-left", file="core/raster/float_edges.h",
         old="(v == 0.0 && (inclusive || edge.top_left))", new="(v == 0.0 && inclusive)",
         killer="tests/test_float_coverage.py::test_02_samples_on_a_shared_edge_are_covered_once_by_the_top_left_rule",
         why="float coverage keeps the top-left rule for exact zeros: a shared edge's samples are drawn once"),
    dict(name="compare-fixed-causes-under-float", file="commands/compare.py",
         old='plane_z, coverage == "float")', new="plane_z, False)",
         killer="tests/test_float_coverage.py::test_05_a_sample_only_snapping_covers_is_a_fill_rule_tie_under_fixed_and_unexplained_under_float",
         why="under float coverage the rasterizer's own test is the float64 one: no sample differs by snapping"),
    dict(name="skeleton-reads-the-whole-maxval", file="shading/skeleton_texture.py",
         old="    pos = _skip(data, pos) + 1                        # \" %c\"",
         new="    pos = _word_end(data, _skip(data, pos)) + 1  # \" %c\"",
         killer="tests/test_skeleton_texture.py::test_01_the_texels_castline_reads_are_the_skeletons",
         why="the skeleton's ' %c' consumes one character of the maxval, so its texels start three bytes early"),
    dict(name="validate-without-the-texture-quirk", file="commands/mistakes.py",
         old='"texture quirk", scene_change=toggled_texture_quirk)', new='"texture quirk", scene_change=lambda s: s)',
         killer="tests/test_skeleton_texture.py::test_03_validate_names_the_quirk_in_a_students_image",
         why="validate renders with the skeleton's texture quirk for its evidence"),
    dict(name="hw6-weights-uniform", file="sampling.py",
         old="weights = GZ6_TABLE[:, 2] / GZ6_TABLE[:, 2].sum()", new="weights = np.full(6, 1.0 / 6.0)",
         killer="tests/test_hw6.py::test_02_six_shifted_renders_blended_equal_the_gz6_pattern",
         why="HW6 blends the six renders with the table's weights"),
    dict(name="orbit-turns-clockwise", file="orbit.py",
         old="np.eye(3) + np.sin(theta) * cross", new="np.eye(3) - np.sin(theta) * cross",
         killer="tests/test_orbit.py::test_01_camera_frames_are_the_camera_turned_about_y",
         why="the orbit turns counter-clockwise seen from the axis' tip, as rotate_y does"),
    dict(name="orbit-model-turn-in-model-space", file="orbit.py",
         old="world_from_model=motion @ o.world_from_model", new="world_from_model=o.world_from_model @ motion",
         killer="tests/test_orbit.py::test_03_model_frames_are_the_objects_turned_in_world_space",
         why="the model orbit turns about a world-space line, after the object's own stack"),
    dict(name="right-handed-view-is-the-left-one", file="camera.py",
         old='x = np.cross(y, z) if handedness == "left" else np.cross(z, y)',
         new='x = np.cross(y, z) if handedness == "left" else -np.cross(z, y)',
         killer="tests/test_opengl.py::test_01_the_right_handed_render_matches_opengl_except_on_edges_and_the_left_one_does_not",
         why="handedness = 'right' is OpenGL's gluLookAt view, checked against Mesa's llvmpipe"),
    # --- issue 28: caches that survive faults and concurrency ------------------------------------------
    dict(name="image-cache-ignores-its-checksum", file="cache_files.py",
         old="    if not stored or stored != pixel_digest(image):\n", new="    if not stored:\n",
         killer="tests/test_cache_faults.py::test_02_an_image_entry_reads_back_exactly_and_a_damaged_one_is_a_miss",
         why="an entry whose pixels are not those its checksum was taken of is a miss, not a reference"),
    dict(name="mesh-cache-ignores-its-checksum", file="cache_files.py",
         old="    if digest.tobytes().hex() != arrays_digest(arrays):\n",
         new="    if False:\n",
         killer="tests/test_cache_faults.py::test_03_a_mesh_entry_whose_arrays_changed_is_a_miss",
         why="a mesh entry whose arrays changed after they were stored is built again"),
    dict(name="unwritable-cache-warns-every-time", file="cache_files.py",
         old="            _reported.add(root)\n", new="",
         killer="tests/test_cache_faults.py::test_05_an_unwritable_cache_folder_is_one_warning_and_the_right_numbers",
         why="an unwritable cache is one warning line per process, not one per entry"),
    # --- issue 28: studies as tasks (threads per task, failures, resume) --------------------------------
    dict(name="task-threads-oversubscribe", file="study/executors.py",
         old="    threads = max(1, thread_count() // max(1, slots))\n", new="    threads = thread_count()\n",
         killer="tests/test_study.py::test_10_a_task_runs_with_cores_over_the_tasks_at_once_and_its_row_says_where",
         why="N tasks at once on a machine get cores / N threads each, or their timings are oversubscribed"),
    dict(name="failing-task-stops-the-study", file="study/executors.py",
         old="            return TaskResult(task, error=_error_line(error))\n", new="            raise\n",
         killer="tests/test_study.py::test_04_a_failing_stress_task_is_reported_the_others_have_rows_and_the_study_exits_1",
         why="a task that raises is reported and the others go on"),
    dict(name="resume-keeps-rows-of-other-tasks", file="study/table.py",
         old='            if row is not None and row["task"] in keys:\n', new="            if row is not None:\n",
         killer="tests/test_study.py::test_03_a_row_cut_short_on_disk_is_dropped_on_resume",
         why="only rows whose task hash is one of the study's are kept (a hash cut short is no task)"),
    dict(name="resume-forgets-json-rows", file="study/table.py",
         old="        self.rows = self._read(keys) if resume else {}\n", new="        self.rows = {}\n",
         killer="tests/test_study.py::test_04_a_failing_stress_task_is_reported_the_others_have_rows_and_the_study_exits_1",
         why="--resume runs only the tasks without a row on disk"),
    # --- issue 28: batch validation ---------------------------------------------------------------------
    dict(name="batch-unreadable-is-not-exit-2", file="commands/validate_batch.py",
         old='    return ordered, 2 if "unreadable" in statuses else 1 if "differs" in statuses else 0, len(done)\n',
         new='    return ordered, 1 if "differs" in statuses else 2 if "unreadable" in statuses else 0, len(done)\n',
         killer="tests/test_validate_batch.py::test_01_a_folder_with_a_correct_a_shifted_and_an_unreadable_image",
         why="a batch with an unreadable image exits 2, even when others differ"),
    dict(name="batch-renders-per-image", file="commands/validate_batch.py",
         old="validate(scene, job.pixels, pipeline=job.pipeline, renders=renders)",
         new="validate(scene, job.pixels, pipeline=job.pipeline, renders={})",
         killer="tests/test_validate_batch.py::test_02_images_of_one_scene_share_castlines_renders",
         why="the images of one scene share castline's renders: each is made once for the batch"),
    dict(name="batch-status-always-match", file="commands/validate_batch.py",
         old='"status": "differs" if result.differs else "match",', new='"status": "match",',
         killer="tests/test_validate_batch.py::test_01_a_folder_with_a_correct_a_shifted_and_an_unreadable_image",
         why="an image with a pixel more than half an 8-bit step away differs"),
    dict(name="batch-resume-ignores-kept-rows", file="commands/validate_batch.py",
         old="    rows.update({k: done[key] for k, key in keys.items() if key in done})\n", new="",
         killer="tests/test_validate_batch.py::test_07_an_interrupted_batch_resumes_validating_only_the_missing_images",
         why="--resume validates only the images without a row of theirs in validate.csv"),
    # --- castline.testing (issue 27) ---------------------------------------------------------------
    dict(name="agree-ignores-filter-reach", file="testing/assertions.py",
         old="    if reach:\n        from scipy.ndimage", new="    if False:\n        from scipy.ndimage",
         killer="tests/test_testing.py::test_01a_pipelines_agree_on_shipped_scenes_where_a_wide_filter_spreads_differing_samples",
         why="a pixel's visibility agrees only when every sample its filter reaches agrees"),
    dict(name="agree-unexplained-bound-off-by-one", file="testing/assertions.py",
         old="if len(unexplained) > max_unexplained:", new="if len(unexplained) >= max_unexplained:",
         killer="tests/test_testing.py::test_01a_pipelines_agree_on_shipped_scenes_where_a_wide_filter_spreads_differing_samples",
         why="max_unexplained samples are allowed: the bound fails only above it"),
    dict(name="image-non-finite-passes", file="testing/assertions.py",
         old="    if not finite.all():", new="    if False:",
         killer="tests/test_testing.py::test_07_non_finite_pixels_always_fail_and_a_flip_is_diagnosed",
         why="a pixel that is not finite always fails assert_image_matches"),
    dict(name="plugin-summary-only-with-out", file="../castline_pytest/plugin.py",
         old='(tally.ran and config.getini("castline_summary"))', new="False",
         killer="tests/test_testing.py::test_01c_the_summary_line_needs_an_assertion_or_castline_out",
         why="a run that made castline assertions ends with the summary line, with or without --castline-out"),
    # --- castline export (issue 27) ------------------------------------------------------------------
    dict(name="export-sensor-not-mirrored", file="reference/export.py",
         old='sensor["to_world"] = sensor["to_world"] @ mi.ScalarTransform4f().scale([-1.0, 1.0, 1.0])',
         new='sensor["to_world"] = sensor["to_world"]',
         killer="tests/test_export.py::test_01_the_exported_xml_and_dict_render_the_in_memory_translation_without_the_flip",
         why="the exported sensor is mirrored in x so that Mitsuba's image is castline's without the column flip"),
    dict(name="export-principal-point-not-mirrored", file="reference/export.py",
         old='sensor["principal_point_offset_x"] = -sensor["principal_point_offset_x"]',
         new='sensor["principal_point_offset_x"] = sensor["principal_point_offset_x"]',
         killer="tests/test_export.py::test_01_the_exported_xml_and_dict_render_the_in_memory_translation_without_the_flip",
         why="mirroring the sensor mirrors the integer pixel centres' half-pixel principal point shift too"),
    # --- the HTML report (issue 27) ----------------------------------------------------------------
    dict(name="report-png-floors", file="report/png.py",
         old="rgb = np.round(np.clip(", new="rgb = np.floor(np.clip(",
         killer="tests/test_report_html.py::test_01_png_bytes_are_the_8_bit_image_write_image_writes",
         why="the report's images are the 8-bit values castline's PNG files hold (rounded, not truncated)"),
    dict(name="report-colour-bar-one-sided", file="report/html.py",
         old="limit = max(float(np.abs(values[finite]).max())", new="limit = max(float(values[finite].max())",
         killer="tests/test_report_html.py::test_02_a_page_embeds_every_image_and_draws_symmetric_colour_bars",
         why="a signed heat map is symmetric about 0: its limit is the largest difference of either sign"),
    dict(name="report-opening-zoom-off-by-one", file="report/html.py",
         old="width * 2**step < SHOWN_WIDTH", new="width * 2**step <= SHOWN_WIDTH",
         killer="tests/test_report_html.py::test_03_a_section_opens_at_the_least_zoom_that_shows_256_pixels",
         why="a section opens at the least zoom that draws its images SHOWN_WIDTH pixels wide"),
    dict(name="progress-bar-without-its-delay", file="progress.py",
         old="        elif time.monotonic() - self._start >= DELAY:\n", new="        elif True:\n",
         killer="tests/test_progress.py::test_02_a_terminal_sees_no_bar_before_the_delay_and_then_the_count_so_far",
         why="a bar for work that ends within the delay only flickers, and costs tqdm's import"),
    dict(name="largest-channel-skips-the-last", file="metrics.py",
         old="    for c in range(1, image.shape[2]):\n",
         new="    for c in range(1, image.shape[2] - 1):\n",
         killer="tests/test_sheets.py::test_10_fills_and_finite_masks_equal_numpy_s_broadcast_and_reductions",
         why="the difference statistics and the heat map are of a pixel's largest channel, blue included"),
    dict(name="sheet-fill-reverses-the-colour", file="report/panels.py",
         old="    region[:] = np.tile(_eight_bit(colour), (region.shape[1], 1))\n",
         new="    region[:] = np.tile(_eight_bit(colour)[::-1], (region.shape[1], 1))\n",
         killer="tests/test_sheets.py::test_10_fills_and_finite_masks_equal_numpy_s_broadcast_and_reductions",
         why="the row copied into every row must hold the colour in r, g, b order"),
    dict(name="cli-without-the-allocator-settings", file="cli.py",
         old="    keep_freed_memory()\n", new="",
         killer="tests/test_allocator.py::test_03_the_console_script_sets_it_before_a_command_runs",
         why="without them each fresh array of a render faults its pages in again"),
    # --- issue 25 item 6: frames drawn in bands (castline.bands) -----------------------------------
    dict(name="band-rebuild-row-off-by-one", file="bands.py",
         old="out.world_position, sample0=s, row0=r0)", new="out.world_position, sample0=s, row0=r0 + 1)",
         killer="tests/test_bands.py::test_01_each_pipeline_in_bands_renders_the_whole_frame_bit_for_bit",
         why="a band's samples lie at their own rows of the frame: one row off moves every rebuilt sample"),
    dict(name="band-without-filter-margin", file="bands.py",
         old='reach = 0 if reconstruction is None or reconstruction.name == "box" else reconstruction.reach',
         new="reach = 0",
         killer="tests/test_bands.py::test_01_each_pipeline_in_bands_renders_the_whole_frame_bit_for_bit",
         why="a filter wider than a pixel needs the rows it reaches beyond the band's own"),
    dict(name="band-hits-count-the-margin", file="bands.py",
         old="self.drawn[name].hits += int(samples.hit[own].sum())",
         new="self.drawn[name].hits += int(samples.hit.sum())",
         killer="tests/test_bands.py::test_01_each_pipeline_in_bands_renders_the_whole_frame_bit_for_bit",
         why="the margin's samples belong to the neighbouring band: counted there, not twice"),
    # --- issue 25: the rasterizer's vectorised kernels and binning on the pool ------------------------
    dict(name="scanline-stepped-bound-misses-exact-multiples", file="core/raster/simd/cover_body.h",
         old="    if (r >= d) r -= d, q += 1;\n", new="    if (r > d) r -= d, q += 1;\n",
         killer="tests/test_raster.py::test_01_lattice_edges_through_samples_cover_each_interior_sample_exactly_once",
         why="a span's end is floor(rest / d) at every row: a remainder reaching d carries into the quotient"),
    dict(name="lee-row-drops-the-third-edge", file="core/raster/simd/cover_body.h",
         old="return !Masked || (v0 | v1 | v2) >= 0;", new="return !Masked || (v0 | v1) >= 0;",
         killer="tests/test_raster_kernels.py::test_01_every_clone_covers_and_depth_tests_as_the_brute_force_edge_test",
         why="LEE covers a sample inside all three edge functions"),
    dict(name="bin-chunks-share-their-cursors", file="core/raster/bin.cpp",
         old="next += counts[c * tiles + b], ++c)", new="++c)",
         killer="tests/test_raster_kernels.py::test_03_the_bins_on_one_and_two_threads_are_one_pass_in_submission_order",
         why="each chunk of triangles fills its own slots of a tile's list, after the earlier chunks' ones"),
    dict(name="rebuild-run-spans-two-triangles", file="core/raster/simd/rebuild_body.h",
         old="while (i1 < end && ids.tri[row + i1] == t) ++i1;",
         new="while (i1 < end && (ids.tri[row + i1] < 0) == (t < 0)) ++i1;",
         killer="tests/test_raster_kernels.py::test_02_every_clone_rebuilds_the_samples_as_numpy_evaluates_the_formulas",
         why="a run of lanes shares one triangle: the samples of the next one are rebuilt from their own"),
]

REPO = Path(__file__).resolve().parents[1]
COPIED = ("src", "tests", "scenes", "pyproject.toml")
PYTEST = [sys.executable, "-m", "pytest", "-q", "-x", "-m", "not slow", "-p", "no:cacheprovider"]
TIMEOUT = 900  # seconds for one suite run; a hang counts as killed ("timeout")
CORE_BUILD = REPO / "build" / "mutations"  # kept between runs: the mirror of src/core and its CMake build
BUILD_JOBS = "2"  # compile jobs (the 2-core machine)


def is_core(mutation):
    return mutation["file"].startswith("core/")


def relative(mutation):
    """The mutated file, relative to the repository."""
    return f"src/{mutation['file']}" if is_core(mutation) else f"src/castline/{mutation['file']}"


def apply(root, mutation, core=None):
    """Apply ``mutation`` inside the copy at ``root``; raise if the old text is not there exactly once.

    A C++ mutation is applied to ``core`` (a :class:`CoreBuild`) too, and the core it builds replaces
    the copy's; ``False`` when that core does not compile.
    """
    path = root / relative(mutation)
    text = path.read_text()
    count = text.count(mutation["old"])
    if count != 1:
        where = "pattern not found" if count == 0 else f"pattern found {count} times"
        raise SystemExit(f"{mutation['name']}: {where} in {relative(mutation)}: {mutation['old']!r}")
    path.write_text(text.replace(mutation["old"], mutation["new"]))
    if not is_core(mutation):
        return True
    core.mirror(root / "src" / "core")
    module = core.build()
    if module is not None:
        copy_core(root / "src" / "castline", module)
    return module is not None


class CoreBuild:
    """castline._core built from a mirror of some ``src/core`` in one persistent folder, incrementally.

    The mirror rewrites only the files whose bytes differ, so CMake's build compiles again only what
    they reach: a mutated file, and the same file once more when the next copy brings it back.
    """

    def __init__(self, folder=CORE_BUILD):
        self.sources, self.folder = folder / "core", folder / "build"

    def mirror(self, core):
        """Make the mirror's files those of the folder ``core``."""
        wanted = {p.relative_to(core): p for p in core.rglob("*") if p.is_file()}
        for path in [p for p in self.sources.rglob("*") if p.is_file()]:
            if path.relative_to(self.sources) not in wanted:
                path.unlink()
        for name, source in wanted.items():
            target = self.sources / name
            if not target.is_file() or target.read_bytes() != source.read_bytes():
                target.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(source, target)

    def build(self):
        """Configure once, build what changed: the path of the compiled module, or None (with the log) if it fails."""
        steps = [["cmake", "--build", str(self.folder), "--parallel", BUILD_JOBS]]
        if not (self.folder / "CMakeCache.txt").is_file():
            generator = ["-G", "Ninja"] if shutil.which("ninja") else []
            steps.insert(0, ["cmake", "-S", str(self.sources), "-B", str(self.folder), *generator,
                             "-DCMAKE_BUILD_TYPE=Release", f"-DPython_EXECUTABLE={sys.executable}"])
        for step in steps:
            done = subprocess.run(step, capture_output=True, text=True)
            if done.returncode != 0:
                print((done.stdout + done.stderr)[-3000:], file=sys.stderr)
                return None
        return self.folder / f"_core{sysconfig.get_config_var('EXT_SUFFIX')}"


def check_patterns(mutations, root=REPO):
    bad = []
    for m in mutations:
        path = root / relative(m)
        count = path.read_text().count(m["old"]) if path.is_file() else 0
        if count != 1:
            bad.append(f"{m['name']}: " + ("pattern not found" if count == 0 else f"pattern found {count} times")
                       + f" in {relative(m)}")
    return bad


def copy_tree(source_root, target):
    """Copy what the suite needs, and the ../shared sibling the tests may read."""
    target.mkdir(parents=True)
    for name in COPIED:
        src = source_root / name
        if src.is_dir():
            shutil.copytree(src, target / name, copy_function=shutil.copy2, symlinks=True,
                            ignore=shutil.ignore_patterns(".pytest_cache", "*.egg-info"))
        elif src.is_file():
            shutil.copy2(src, target / name)


def environment(root):
    env = importing_from(root / "src")
    env.pop("PYTEST_ADDOPTS", None)
    return env


def probe(root):
    """Check that a process started like the suite imports the copy's castline."""
    out = subprocess.run([sys.executable, "-c", "import castline; print(castline.__file__)"], cwd=root,
                         env=environment(root), capture_output=True, text=True, check=True).stdout.strip()
    if not Path(out).resolve().is_relative_to(root.resolve()):
        raise SystemExit(f"the copy imports {out}, not its own castline under {root}: mutations would be invisible")


FAILED = re.compile(r"^(?:FAILED|ERROR) (\S+)", re.MULTILINE)


def run_suite(root, extra=()):
    """Run the fast suite in the copy: (passed, first failing node id or reason, seconds).

    ``passed`` is None when pytest could not run the tests at all (that kills nothing).
    """
    start = time.perf_counter()
    try:
        done = subprocess.run(PYTEST + list(extra), cwd=root, env=environment(root), capture_output=True,
                              text=True, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        return False, f"timeout after {TIMEOUT} s", time.perf_counter() - start
    seconds = time.perf_counter() - start
    if done.returncode == 0:
        return True, "", seconds
    output = done.stdout + done.stderr
    if done.returncode == 3 and re.search(r"\b\d+ failed\b", output):
        # A failing hypothesis test ends in INTERNALERROR here: the hypothesis plugin's report hook meets a
        # DeprecationWarning, which filterwarnings = "error" raises.  Name the failure by a rerun without it.
        again = subprocess.run(PYTEST + list(extra) + ["-p", "no:hypothesispytest"], cwd=root, env=environment(root),
                               capture_output=True, text=True, timeout=TIMEOUT)
        match = FAILED.search(again.stdout)
        return False, (match.group(1) if match else "a test") + " (pytest INTERNALERROR in the hypothesis report)", seconds
    if done.returncode in (3, 4, 5):  # internal error, usage error (unknown test id), nothing collected
        tail = output.strip().splitlines()[-2:]
        return None, f"pytest could not run (exit {done.returncode}): " + " | ".join(tail), seconds
    match = FAILED.search(done.stdout)
    if match:
        return False, match.group(1), seconds
    tail = (done.stdout + done.stderr).strip().splitlines()[-3:]
    return False, f"exit {done.returncode}: " + " | ".join(tail), seconds


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--list", action="store_true", help="list the mutations and exit")
    parser.add_argument("--check", action="store_true", help="only check that every pattern matches once")
    parser.add_argument("--only", action="append", metavar="NAME", help="run only this mutation (repeatable)")
    parser.add_argument("--no-baseline", action="store_true", help="skip the unmutated baseline run")
    parser.add_argument("--keep", action="store_true", help="keep the copies (printed) for inspection")
    parser.add_argument("--killer-only", action="store_true",
                        help="run only each mutation's expected killer (quick check while writing a test)")
    parser.add_argument("--select", action="append", metavar="NODE",
                        help="run only these tests (pytest node ids, repeatable) instead of the suite")
    parser.add_argument("--deselect", action="append", metavar="NODE", default=[],
                        help="leave out a test that fails without any mutation (owned elsewhere; say so)")
    args = parser.parse_args(argv)
    deselect = [f"--deselect={node}" for node in args.deselect]

    names = [m["name"] for m in MUTATIONS]
    duplicates = {n for n in names if names.count(n) > 1}
    if duplicates:
        raise SystemExit(f"duplicate mutation names: {', '.join(sorted(duplicates))}")
    chosen = MUTATIONS
    if args.only:
        unknown = sorted(set(args.only) - set(names))
        if unknown:
            raise SystemExit(f"unknown mutation(s): {', '.join(unknown)} (see --list)")
        chosen = [m for m in MUTATIONS if m["name"] in args.only]
    if args.list:
        for m in chosen:
            print(f"{m['name']:<32} {relative(m):<35} {m['killer']}\n{'':<32} {m['why']}")
        return 0
    bad = check_patterns(chosen)
    if bad:
        print("\n".join(bad), file=sys.stderr)
        return 2
    if args.check:
        print(f"all {len(chosen)} patterns match exactly once")
        return 0

    work = Path(tempfile.mkdtemp(prefix="castline-mutations-"))
    shared = REPO.parent / "shared"
    if shared.is_dir():  # tests that read ../shared find it beside the copies as beside the repository
        (work / "shared").symlink_to(shared, target_is_directory=True)
    # One snapshot of the working tree, so every mutation sees the same sources even while others edit.
    snapshot = work / "snapshot"
    copy_tree(REPO, snapshot)
    results = []
    try:
        core = CoreBuild()
        core.mirror(snapshot / "src" / "core")
        built = core.build()
        if built is None:
            raise SystemExit(f"the unmutated core does not build in {core.folder}")
        unmutated = work / built.name  # every copy's core, kept apart: the build folder's changes with each mutation
        shutil.copy2(built, unmutated)
        baseline = work / "baseline"
        copy_tree(snapshot, baseline)
        copy_core(baseline / "src" / "castline", unmutated)
        probe(baseline)
        if not (args.no_baseline or args.killer_only or args.select):
            passed, reason, seconds = run_suite(baseline, deselect)
            print(f"baseline (unmutated): {'passes' if passed else 'FAILS: ' + reason} ({seconds:.0f} s)", flush=True)
            if not passed:
                print("the unmutated suite must pass first", file=sys.stderr)
                return 2
        if not args.keep:
            shutil.rmtree(baseline)
        for m in chosen:
            root = work / m["name"]
            copy_tree(snapshot, root)
            copy_core(root / "src" / "castline", unmutated)
            selection = args.select or ([m["killer"]] if args.killer_only else [])
            if apply(root, m, core):
                passed, failing, seconds = run_suite(root, selection + deselect)
            else:
                passed, failing, seconds = None, f"{relative(m)} does not compile (log above)", 0.0
            confirmed = ""
            if (passed is False and not args.select and not failing.startswith("timeout")
                    and not failing.startswith(m["killer"])):
                alone, reason, _ = run_suite(root, [m["killer"]])
                confirmed = {False: " (expected killer also fails)", True: f" (expected killer {m['killer']} PASSES)",
                             None: f" (expected killer cannot run: {reason})"}[alone]
            status = {True: "survived", False: "killed", None: "error"}[passed]
            results.append((m, status, failing, confirmed))
            print(f"{m['name']:<32} {status:<8} {failing}{confirmed} ({seconds:.0f} s)", flush=True)
            if not args.keep:
                shutil.rmtree(root)
    finally:
        if args.keep:
            print(f"copies kept in {work}")
        else:
            shutil.rmtree(work, ignore_errors=True)
    survivors = [m["name"] for m, status, _, _ in results if status == "survived"]
    errors = [m["name"] for m, status, _, _ in results if status == "error"]
    killed = len(results) - len(survivors) - len(errors)
    print(f"\n{killed} of {len(results)} mutations killed"
          + (f"; SURVIVED: {', '.join(survivors)}" if survivors else "")
          + (f"; NOT RUN (pytest or build error): {', '.join(errors)}" if errors else ""))
    return 1 if survivors or errors else 0


if __name__ == "__main__":
    sys.exit(main())
