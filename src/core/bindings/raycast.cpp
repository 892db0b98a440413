// castline._core's ray-caster functions and the Embree scene class (src/core/raycast/).
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/vector.h>

#include <memory>
#include <tuple>
#include <vector>

#include "bindings/arrays.h"
#include "bindings/module.h"
#include "raycast/bare_rate.h"
#include "raycast/embree.h"
#include "raycast/embree_scene.h"
#include "raycast/hits.h"
#include "raycast/primary.h"
#include "raycast/simd/clones.h"

namespace castline::bindings {
namespace {

using namespace nb::literals;

using Vertices = In<float, nb::shape<-1, 3>>;
using Faces = In<int32_t, nb::shape<-1, 3>>;
using Matrix = In<double, nb::shape<4, 4>>;
using Point = In<double, nb::shape<3>>;

// An Embree scene of (vertices (n, 3) float32, faces (m, 3) int32) per object; keeps nothing of Python.
std::unique_ptr<castline::embree::CommittedScene> new_scene(const std::vector<std::tuple<Vertices, Faces>>& meshes,
                                                            bool robust) {
  std::vector<castline::embree::MeshView> views;
  for (const auto& [vertices, faces] : meshes)
    views.push_back({vertices.data(), static_cast<int64_t>(vertices.shape(0)), faces.data(),
                     static_cast<int64_t>(faces.shape(0))});
  nb::gil_scoped_release release;
  return std::make_unique<castline::embree::CommittedScene>(views, robust);
}

void scene_intersect(const castline::embree::CommittedScene& scene, In<float, nb::shape<-1, 3>> origins,
                     In<float, nb::shape<-1, 3>> directions, Out<int32_t, nb::shape<-1>> geom_id,
                     Out<int32_t, nb::shape<-1>> prim_id, Out<float, nb::shape<-1>> u, Out<float, nb::shape<-1>> v) {
  const auto n = static_cast<int64_t>(origins.shape(0));
  require(directions.shape(0) == origins.shape(0) && geom_id.shape(0) == origins.shape(0) &&
              prim_id.shape(0) == origins.shape(0) && u.shape(0) == origins.shape(0) && v.shape(0) == origins.shape(0),
          "origins, directions, geom_id, prim_id, u, v: one row per ray");
  nb::gil_scoped_release release;
  castline::raycast::intersect_rows(scene, n, origins.data(), directions.data(), geom_id.data(), prim_id.data(),
                                    u.data(), v.data());
}

int64_t count_hits(const castline::embree::CommittedScene& scene, In<float, nb::shape<-1, 3>> origins,
                   In<float, nb::shape<-1, 3>> directions, int threads) {
  require(directions.shape(0) == origins.shape(0), "origins, directions: one row per ray");
  nb::gil_scoped_release release;
  return castline::raycast::count_hits(scene, static_cast<int64_t>(origins.shape(0)), origins.data(),
                                       directions.data(), threads);
}

// The rows a rebuild writes: ids, barycentrics and points (n), and the depth buffer format's z (n, or 0).
castline::raycast::HitRows hit_rows(int64_t n, Out<int32_t, nb::shape<-1>>& object_id,
                                    Out<int32_t, nb::shape<-1>>& prim_id, Out<double, nb::shape<-1, 3>>& bary,
                                    Out<double, nb::shape<-1, 3>>& world_position, Out<float, nb::shape<-1>>& z_float,
                                    Out<int32_t, nb::shape<-1>>& z_int, bool int_depth) {
  require(static_cast<int64_t>(object_id.shape(0)) == n && static_cast<int64_t>(prim_id.shape(0)) == n &&
              static_cast<int64_t>(bary.shape(0)) == n && static_cast<int64_t>(world_position.shape(0)) == n,
          "object_id, prim_id, bary, world_position: one row per sample");
  if (int_depth)
    require(static_cast<int64_t>(z_int.shape(0)) == n, "z_int: one per sample with an int z-buffer");
  else
    require(static_cast<int64_t>(z_float.shape(0)) == n, "z_float: one per sample with a float z-buffer");
  return {object_id.data(), prim_id.data(), bary.data(), world_position.data(), z_float.data(), z_int.data()};
}

using FaceOffset = In<int64_t, nb::shape<-1>>;
using Positions = In<double, nb::shape<-1, 3>>;

void trace_pattern(int64_t lo, int64_t width, int64_t height, In<double, nb::shape<-1, 2>> offsets,
                   In<int64_t, nb::shape<-1, 2>> jitter_first, In<int64_t, nb::shape<-1, 2>> jitter_count,
                   int64_t seed, Matrix world_from_screen, double z_far, Point frame,
                   const castline::embree::CommittedScene& scene, FaceOffset face_offset, Faces faces,
                   Positions positions, Matrix screen_from_world, int64_t maxint, bool int_depth,
                   Out<int32_t, nb::shape<-1>> object_id, Out<int32_t, nb::shape<-1>> prim_id,
                   Out<double, nb::shape<-1, 3>> bary, Out<double, nb::shape<-1, 3>> world_position,
                   Out<float, nb::shape<-1>> z_float, Out<int32_t, nb::shape<-1>> z_int) {
  const auto n = static_cast<int64_t>(object_id.shape(0));
  const auto count = static_cast<int64_t>(offsets.shape(0));
  require(lo >= 0 && lo + n <= count * width * height, "lo .. lo + n: samples of the frame");
  const castline::raycast::PrimaryRays rays{pattern_arguments(offsets, jitter_first, jitter_count, seed, count), width,
                                           height, world_from_screen.data(), z_far, frame.data()};
  const auto rows = hit_rows(n, object_id, prim_id, bary, world_position, z_float, z_int, int_depth);
  nb::gil_scoped_release release;
  castline::raycast::trace_pattern(lo, n, rays, scene, {face_offset.data(), faces.data(), positions.data()},
                                   {screen_from_world.data(), maxint, int_depth}, rows);
}

void trace_frame(int threads, int64_t tile_rows, int64_t width, int64_t height, In<double, nb::shape<-1, 2>> offsets,
                 In<int64_t, nb::shape<-1, 2>> jitter_first, In<int64_t, nb::shape<-1, 2>> jitter_count, int64_t seed,
                 Matrix world_from_screen, double z_far, Point frame, const castline::embree::CommittedScene& scene,
                 FaceOffset face_offset, Faces faces, Positions positions, Matrix screen_from_world, int64_t maxint,
                 bool int_depth, Out<int32_t, nb::shape<-1>> object_id, Out<int32_t, nb::shape<-1>> prim_id,
                 Out<double, nb::shape<-1, 3>> bary, Out<double, nb::shape<-1, 3>> world_position,
                 Out<float, nb::shape<-1>> z_float, Out<int32_t, nb::shape<-1>> z_int) {
  const auto n = static_cast<int64_t>(object_id.shape(0));
  const auto count = static_cast<int64_t>(offsets.shape(0));
  require(n == count * width * height, "object_id ...: one row per sample of the frame");
  require(tile_rows > 0, "tile_rows: at least one sample");
  const castline::raycast::PrimaryRays rays{pattern_arguments(offsets, jitter_first, jitter_count, seed, count), width,
                                           height, world_from_screen.data(), z_far, frame.data()};
  const auto rows = hit_rows(n, object_id, prim_id, bary, world_position, z_float, z_int, int_depth);
  nb::gil_scoped_release release;
  castline::raycast::trace_frame(n, tile_rows, threads, rays, scene,
                                 {face_offset.data(), faces.data(), positions.data()},
                                 {screen_from_world.data(), maxint, int_depth}, rows);
}

void generate_pattern_rays(int64_t lo, int64_t width, int64_t height, In<double, nb::shape<-1, 2>> offsets,
                           In<int64_t, nb::shape<-1, 2>> jitter_first, In<int64_t, nb::shape<-1, 2>> jitter_count,
                           int64_t seed, Matrix world_from_screen, double z_far, Point frame,
                           Out<double, nb::shape<-1, 3>> origins, Out<double, nb::shape<-1, 3>> directions) {
  const auto n = static_cast<int64_t>(origins.shape(0));
  const auto count = static_cast<int64_t>(offsets.shape(0));
  require(directions.shape(0) == origins.shape(0), "origins, directions: one row per ray");
  require(lo >= 0 && lo + n <= count * width * height, "lo .. lo + n: samples of the frame");
  const castline::raycast::PrimaryRays rays{pattern_arguments(offsets, jitter_first, jitter_count, seed, count), width,
                                           height, world_from_screen.data(), z_far, frame.data()};
  nb::gil_scoped_release release;
  castline::raycast::generate_pattern_rays(lo, n, rays, origins.data(), directions.data());
}

void generate_rays(In<double, nb::shape<-1, 2>> positions, Matrix world_from_screen, double z_far, Point frame,
                   Out<double, nb::shape<-1, 3>> origins, Out<double, nb::shape<-1, 3>> directions) {
  require(origins.shape(0) == positions.shape(0) && directions.shape(0) == positions.shape(0),
          "origins, directions: one row per position");
  const castline::raycast::PrimaryRays rays{{}, 0, 0, world_from_screen.data(), z_far, frame.data()};
  nb::gil_scoped_release release;
  castline::raycast::generate_rays(positions.data(), static_cast<int64_t>(positions.shape(0)), rays, origins.data(),
                                   directions.data());
}

void rebuild_hits(In<int32_t, nb::shape<-1>> geom_id, In<int32_t, nb::shape<-1>> prim, In<float, nb::shape<-1>> u,
                  In<float, nb::shape<-1>> v, In<double, nb::shape<-1, 3>> origins,
                  In<double, nb::shape<-1, 3>> directions, Point frame, FaceOffset face_offset, Faces faces,
                  Positions positions, Matrix screen_from_world, int64_t maxint, bool int_depth,
                  Out<int32_t, nb::shape<-1>> object_id, Out<int32_t, nb::shape<-1>> prim_id,
                  Out<double, nb::shape<-1, 3>> bary, Out<double, nb::shape<-1, 3>> world_position,
                  Out<float, nb::shape<-1>> z_float, Out<int32_t, nb::shape<-1>> z_int) {
  const auto n = static_cast<int64_t>(geom_id.shape(0));
  require(static_cast<int64_t>(prim.shape(0)) == n && static_cast<int64_t>(u.shape(0)) == n &&
              static_cast<int64_t>(v.shape(0)) == n && static_cast<int64_t>(origins.shape(0)) == n &&
              static_cast<int64_t>(directions.shape(0)) == n,
          "geom_id, prim_id, u, v, origins, directions: one row per ray");
  const auto rows = hit_rows(n, object_id, prim_id, bary, world_position, z_float, z_int, int_depth);
  nb::gil_scoped_release release;
  castline::raycast::rebuild_hits(n, geom_id.data(), prim.data(), u.data(), v.data(), origins.data(),
                                  directions.data(), frame.data(), {face_offset.data(), faces.data(), positions.data()},
                                  {screen_from_world.data(), maxint, int_depth}, rows);
}

}  // namespace

// The ray caster's vectorised batch kernels' clones (src/core/raycast/simd/clones.h); CASTLINE_RAYCAST_CLONE is
// read here, at import, so a bad value fails the import with its one line.
void bind_raycast_clones(nb::module_& m) {
  castline::raycast::simd::selected_clone();
  m.def("raycast_clones", &castline::raycast::simd::supported_clones,
        "The ray caster clones this CPU runs, narrowest first: 'reference' (scalar), 'sse2', 'avx2', 'avx512f'.");
  m.def("raycast_clone", &castline::raycast::simd::selected_clone, "The ray caster clone in use.");
  m.def("set_raycast_clone", &castline::raycast::simd::select_clone, "name"_a,
        "Generate primary rays and rebuild hits with clone `name` from now on (ValueError when this CPU does "
        "not run it).");
}

void bind_raycast(nb::module_& m) {
  bind_raycast_clones(m);
  m.def("load_embree", &castline::embree::load, "path"_a,
        "Load the Embree 4 library at path once per process: '' on success, else why not (raycast/embree.h).");
  nb::class_<castline::embree::CommittedScene>(m, "EmbreeScene",
                                               "One committed Embree scene; geometry ids are the meshes' indices.")
      .def(nb::new_(&new_scene), "meshes"_a, "robust"_a,
           "meshes: [(vertices (n, 3) float32 relative to the scene's origin, faces (m, 3) int32)], robust: "
           "Embree's watertight mode")
      .def("intersect", &scene_intersect, "origins"_a.noconvert(), "directions"_a.noconvert(), "geom_id"_a.noconvert(),
           "prim_id"_a.noconvert(), "u"_a.noconvert(), "v"_a.noconvert(),
           "First hits of (n, 3) float32 rays: geom_id, prim_id (-1: miss), u, v (embreex run's outputs).");
  m.def("count_hits", &count_hits, "scene"_a, "origins"_a.noconvert(), "directions"_a.noconvert(), "threads"_a,
        "How many (n, 3) float32 rays hit: Embree's bare rate, nothing else (src/core/raycast/bare_rate.h).");
  m.def("trace_pattern", &trace_pattern, "lo"_a, "width"_a, "height"_a, "offsets"_a.noconvert(),
        "jitter_first"_a.noconvert(), "jitter_count"_a.noconvert(), "seed"_a, "world_from_screen"_a.noconvert(),
        "z_far"_a, "frame"_a.noconvert(), "scene"_a, "face_offset"_a.noconvert(), "faces"_a.noconvert(),
        "positions"_a.noconvert(), "screen_from_world"_a.noconvert(), "maxint"_a, "int_depth"_a,
        "object_id"_a.noconvert(), "prim_id"_a.noconvert(), "bary"_a.noconvert(), "world_position"_a.noconvert(),
        "z_float"_a.noconvert(), "z_int"_a.noconvert(),
        "Samples lo, lo + 1, ... of the frame traced through the scene: the surface samples' rows "
        "(castline.raycast.trace; src/core/raycast/primary.h).");
  m.def("trace_frame", &trace_frame, "threads"_a, "tile_rows"_a, "width"_a, "height"_a, "offsets"_a.noconvert(),
        "jitter_first"_a.noconvert(), "jitter_count"_a.noconvert(), "seed"_a, "world_from_screen"_a.noconvert(),
        "z_far"_a, "frame"_a.noconvert(), "scene"_a, "face_offset"_a.noconvert(), "faces"_a.noconvert(),
        "positions"_a.noconvert(), "screen_from_world"_a.noconvert(), "maxint"_a, "int_depth"_a,
        "object_id"_a.noconvert(), "prim_id"_a.noconvert(), "bary"_a.noconvert(), "world_position"_a.noconvert(),
        "z_float"_a.noconvert(), "z_int"_a.noconvert(),
        "Every sample of the frame traced, its tiles on the core's pool (visibility alone; src/core/raycast/primary.h).");
  m.def("generate_pattern_rays", &generate_pattern_rays, "lo"_a, "width"_a, "height"_a, "offsets"_a.noconvert(),
        "jitter_first"_a.noconvert(), "jitter_count"_a.noconvert(), "seed"_a, "world_from_screen"_a.noconvert(),
        "z_far"_a, "frame"_a.noconvert(), "origins"_a.noconvert(), "directions"_a.noconvert(),
        "The float64 rays of samples lo, lo + 1, ...: origins relative to frame, unit directions (n, 3).");
  m.def("generate_rays", &generate_rays, "positions"_a.noconvert(), "world_from_screen"_a.noconvert(), "z_far"_a,
        "frame"_a.noconvert(), "origins"_a.noconvert(), "directions"_a.noconvert(),
        "The float64 rays through (n, 2) screen positions (castline.rays.screen_ray).");
  m.def("rebuild_hits", &rebuild_hits, "geom_id"_a.noconvert(), "prim_id"_a.noconvert(), "u"_a.noconvert(),
        "v"_a.noconvert(), "origins"_a.noconvert(), "directions"_a.noconvert(), "frame"_a.noconvert(),
        "face_offset"_a.noconvert(), "faces"_a.noconvert(), "positions"_a.noconvert(),
        "screen_from_world"_a.noconvert(), "maxint"_a, "int_depth"_a, "object_id"_a.noconvert(),
        "prim_id_out"_a.noconvert(), "bary"_a.noconvert(), "world_position"_a.noconvert(), "z_float"_a.noconvert(),
        "z_int"_a.noconvert(),
        "Surface-sample rows from Embree's hits of the float64 rays (src/core/raycast/hits.h).");
}

}  // namespace castline::bindings
