// castline._core's shading pass: the scene tables and the per-sample kernels (src/core/shading/).
#include <nanobind/nanobind.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "bindings/arrays.h"
#include "bindings/module.h"
#include "bindings/tables.h"
#include "shading/frame.h"
#include "shading/samples.h"
#include "shading/simd/clones.h"
#include "shading/simd/phong_batch.h"
#include "threads.h"

namespace castline::bindings {
namespace {

using namespace nb::literals;

template <typename T>
using Rows3 = Out<T, nb::shape<-1, 3>>;

// SurfaceSamples' rows of one call, checked against the output's rows.
shading::SampleRows sample_rows(const Vector<int32_t>& object_id, const Vector<int32_t>& prim_id,
                                const In<double, nb::shape<-1, 3>>& bary,
                                const In<double, nb::shape<-1, 3>>& world_position,
                                const In<double, nb::shape<-1, 3>>& eye_points,
                                const In<double, nb::shape<-1, 4>>& bary_derivatives, size_t rows) {
  const auto n = object_id.shape(0);
  require(n == rows && prim_id.shape(0) == n && bary.shape(0) == n && world_position.shape(0) == n,
          "object_id, prim_id, bary, world_position, out: one row per sample");
  require(eye_points.shape(0) == 0 || eye_points.shape(0) == n, "eye_points: one row per sample, or none");
  require(bary_derivatives.shape(0) == 0 || bary_derivatives.shape(0) == n, "bary_derivatives: one row per sample, or none");
  return {static_cast<int64_t>(n),
          object_id.data(),
          prim_id.data(),
          bary.data(),
          world_position.data(),
          eye_points.shape(0) ? eye_points.data() : nullptr,
          bary_derivatives.shape(0) ? bary_derivatives.data() : nullptr};
}

template <typename T>
void shade_samples(const MeshTable& mesh, const LightingTable& lighting, const TextureTableArrays* textures,
                   double footprint, Vector<int32_t> object_id, Vector<int32_t> prim_id,
                   In<double, nb::shape<-1, 3>> bary, In<double, nb::shape<-1, 3>> world_position,
                   In<double, nb::shape<-1, 3>> eye_points, In<double, nb::shape<-1, 4>> bary_derivatives,
                   Vector<int64_t> face_slot, In<double, nb::shape<-1, 3, 3>> corner_colors,
                   In<double, nb::shape<3>> background, Rows3<T> out) {
  const auto rows = sample_rows(object_id, prim_id, bary, world_position, eye_points, bary_derivatives, out.shape(0));
  require(!textures || mesh.view.uvs, "uvs: a textured scene's shader needs them");
  const shading::FaceColors faces{face_slot.data(), corner_colors.data(), background.data()};
  const shading::SampleTextures tex{textures ? &textures->view : nullptr, footprint};
  nb::gil_scoped_release release;
  shading::shade_samples(rows, mesh.view, faces, lighting.view, tex, out.data());
}

void shade_points(const LightingTable& lighting, In<double, nb::shape<-1, 3>> points,
                  In<double, nb::shape<-1, 3>> normals, In<double, nb::shape<-1, 3>> tangents, Vector<int32_t> obj,
                  Rows3<double> out) {
  const auto n = points.shape(0);
  require(normals.shape(0) == n && tangents.shape(0) == n && obj.shape(0) == n && out.shape(0) == n,
          "points, normals, tangents, obj, out: one row per point");
  nb::gil_scoped_release release;
  shading::shade_points(static_cast<int64_t>(n), points.data(), normals.data(), tangents.data(), obj.data(),
                        lighting.view, out.data());
}

void mark_faces(Vector<int32_t> object_id, Vector<int32_t> prim_id, Vector<int32_t> object_mode,
                Vector<int64_t> face_offset, int32_t mode, Out<bool, nb::shape<-1>> marked) {
  require(prim_id.shape(0) == object_id.shape(0), "object_id, prim_id: one per sample");
  const auto n = static_cast<int64_t>(object_id.shape(0));
  nb::gil_scoped_release release;
  for (int64_t s = 0; s < n; ++s) {  // every face of a `mode` object that some sample sees
    const int32_t obj = object_id.data()[s];
    if (obj >= 0 && object_mode.data()[obj] == mode) marked.data()[face_offset.data()[obj] + prim_id.data()[s]] = true;
  }
}

constexpr int64_t face_rows = 8192;  // faces per task: a fixed tiling (threads never change a result)

void face_uv_derivatives(In<double, nb::shape<-1, 3>> positions, In<double, nb::shape<-1, 2>> uvs,
                         Matrix2<int32_t> faces, Vector<int32_t> face_object, Vector<bool> has_uvs,
                         Out<double, nb::shape<-1, 6>> out, int threads) {
  require(uvs.shape(0) == positions.shape(0), "uvs: one row per vertex");
  require(faces.shape(1) == 3 && face_object.shape(0) == faces.shape(0) && out.shape(0) == faces.shape(0),
          "faces (F, 3), face_object (F,), out (F, 6)");
  const shading::UvMesh mesh{positions.data(), uvs.data(), faces.data(), face_object.data(), has_uvs.data()};
  double* rows = out.data();
  nb::gil_scoped_release release;
  run_tiles(static_cast<int64_t>(faces.shape(0)), face_rows, threads,
            [&](int64_t lo, int64_t hi) { shading::face_uv_derivatives(mesh, lo, hi, rows); });
}

void normal_rows(const MeshTable& mesh, Vector<int64_t> face, In<double, nb::shape<-1, 3>> bary, Vector<bool> flat,
                 Rows3<double> out) {
  const auto n = face.shape(0);
  require(bary.shape(0) == n && flat.shape(0) == n && out.shape(0) == n, "face, bary, flat, out: one row per hit");
  nb::gil_scoped_release release;
  for (size_t s = 0; s < n; ++s) {
    const double* b = bary.data() + 3 * s;
    const shading::Vec3 v = shading::sample_normal(face.data()[s], flat.data()[s], b[0], b[1], b[2], mesh.view);
    double* o = out.data() + 3 * s;
    o[0] = v.x, o[1] = v.y, o[2] = v.z;
  }
}

shading::simd::PhongBatch phong_batch(const MeshTable& mesh, const LightingTable& lighting, Vector<int32_t> object_id,
                                      Vector<int32_t> prim_id, In<double, nb::shape<-1, 3>> bary,
                                      In<double, nb::shape<-1, 3>> world_position, int32_t model) {
  const auto n = object_id.shape(0);
  require(prim_id.shape(0) == n && bary.shape(0) == n && world_position.shape(0) == n,
          "object_id, prim_id, bary, world_position: one row per sample");
  const shading::SampleRows rows{static_cast<int64_t>(n), object_id.data(), prim_id.data(), bary.data(),
                                 world_position.data(), nullptr, nullptr};
  require(shading::simd::has_lanes(model), "model: a model with lanes (not the mirror)");
  nb::gil_scoped_release release;
  return shading::simd::gather_phong_batch(rows, mesh.view, lighting.view, model);
}

double shade_phong_batch(const shading::simd::PhongBatch& batch, const MeshTable& mesh, const LightingTable& lighting,
                         const std::string& clone, bool hot) {
  const shading::simd::PhongKernel kernel = shading::simd::kernel_of(clone, batch.model);
  nb::gil_scoped_release release;
  return shading::simd::shade_phong_batch(batch, mesh.view, lighting.view, kernel, hot);
}

// The vectorised shading's clones (src/core/shading/simd/clones.h); CASTLINE_SHADING_CLONE is read here,
// at import, so a bad value fails the import with its one line.
void bind_shading_clones(nb::module_& m) {
  shading::simd::selected_clone();
  m.def("shading_clones", &shading::simd::supported_clones,
        "The shading clones this CPU runs, narrowest first: 'reference' (scalar), 'sse2', 'avx2', 'avx512f'.");
  m.def("shading_clone", &shading::simd::selected_clone, "The shading clone in use.");
  m.def("set_shading_clone", &shading::simd::select_clone, "name"_a,
        "Shade with clone `name` from now on (ValueError when this CPU does not run it).");
  nb::class_<shading::simd::PhongBatch>(m, "PhongBatch",
                                        "Every hit of a call on one model's lanes, in the kernel's lanes (phong_batch.h).")
      .def_ro("hits", &shading::simd::PhongBatch::hits)
      .def_prop_ro("calls", [](const shading::simd::PhongBatch& b) { return b.lanes.size(); })
      .def_prop_ro("hot_hits", [](const shading::simd::PhongBatch& b) {
        return b.lanes.empty() ? int64_t{0} : static_cast<int64_t>(b.lanes.size()) * b.lanes[b.fullest].count;
      }, "The lanes a hot shade() shades: calls x the fullest call's lanes.")
      .def("shade", &shade_phong_batch, "mesh"_a, "lighting"_a, "clone"_a, "hot"_a = false,
           "Shade every lane with clone `clone` (the colours are dropped); the sum of the red channel.  hot: "
           "as many calls, each on the fullest call's lanes (in cache: the arithmetic alone).");
  m.def("phong_batch", &phong_batch, "mesh"_a, "lighting"_a, "object_id"_a.noconvert(), "prim_id"_a.noconvert(),
        "bary"_a.noconvert(), "world_position"_a.noconvert(), "model"_a = 0,
        "The lanes shade_samples gives model `model`'s kernel (0: classic) for these camera samples (no textures).");
}

}  // namespace

void bind_tables(nb::module_& m) {
  nb::class_<LightingTable>(m, "Lighting", "The material table, lights and lighting frames (castline.shading.shader).")
      .def(nb::init<std::optional<Vector<int32_t>>, Matrix2<double>, Vector<double>, Matrix2<double>, Array3<double>,
                    Array3<double>, Array3<double>, Matrix2<double>, Vector<double>>(),
           "model"_a.noconvert().none(), "params"_a.noconvert(), "constant_eye"_a.noconvert(), "objects"_a.noconvert(),
           "space_from_world"_a.noconvert(), "normal_matrix"_a.noconvert(), "light_dirs"_a.noconvert(),
           "light_colors"_a.noconvert(), "ambient"_a.noconvert(),
           "model (M,) int32 or None (every material classic), params (M, W), constant_eye (M,), objects (O, 8), "
           "space_from_world (O, 4, 4), normal_matrix (O, 3, 3), light_dirs (O, L, 3), light_colors (L, 3), "
           "ambient (3,) or (0,)");
  nb::class_<MeshTable>(m, "ShadingMesh", "The world's triangles as the shader reads them (castline.world.WorldMesh).")
      .def(nb::init<Vector<int32_t>, Vector<int64_t>, Matrix2<int32_t>, Matrix2<double>, Matrix2<double>,
                    Matrix2<double>, Matrix2<double>, Vector<double>, bool>(),
           "object_mode"_a.noconvert(), "face_offset"_a.noconvert(), "faces"_a.noconvert(), "normals"_a.noconvert(),
           "face_normals"_a.noconvert(), "frames"_a.noconvert(), "uvs"_a.noconvert(), "w_vertex"_a.noconvert(),
           "screen"_a,
           "object_mode (O,) int32, face_offset (O + 1,) int64, faces (F, 3) int32, normals (V, 3), face_normals "
           "(F, 3), frames (F, 6) or (0, 6), uvs (V, 2) or (0, 2), w_vertex (V,) (screen-linear weights)");
  nb::class_<TextureTableArrays>(m, "TextureTable", "castline.shading.texture_table.TextureTable.args() for the kernels.")
      .def(nb::init<Matrix2<double>, Array3<double>, Matrix2<int64_t>, Vector<double>, Matrix2<int64_t>,
                    Matrix2<int64_t>, Vector<double>, Array3<double>>(),
           "info"_a.noconvert(), "colors"_a.noconvert(), "levels"_a.noconvert(), "texels"_a.noconvert(),
           "permutations"_a.noconvert(), "slots"_a.noconvert(), "bump_scale"_a.noconvert(),
           "model_from_world"_a.noconvert());
  nb::class_<EnvironmentArrays>(m, "EnvironmentTable",
                                "castline.shading.environment_table.EnvironmentTable.args() for the kernels.")
      .def(nb::init<Vector<double>, Matrix2<double>, Vector<double>, Matrix2<int64_t>, Vector<int64_t>,
                    Vector<double>, Vector<double>, Vector<int64_t>>(),
           "info"_a.noconvert(), "env_from_world"_a.noconvert(), "texels"_a.noconvert(), "levels"_a.noconvert(),
           "first"_a.noconvert(), "background"_a.noconvert(), "irradiance_texels"_a.noconvert(),
           "irradiance_level"_a.noconvert());
}

void bind_shading(nb::module_& m) {
  bind_tables(m);
  const char* shade_doc =
      "Colour every sample into out (n, 3) float32 or float64: background, flat, Gouraud or Phong, textured "
      "where textures is a TextureTable (src/core/shading/samples.h).  eye_points (n, 3): the secondary rays' "
      "origins, or (0, 3) for camera samples; bary_derivatives (n, 4) or (0, 4).";
  m.def("shade_samples", &shade_samples<float>, "mesh"_a, "lighting"_a, "textures"_a.none(), "footprint"_a,
        "object_id"_a.noconvert(), "prim_id"_a.noconvert(), "bary"_a.noconvert(), "world_position"_a.noconvert(),
        "eye_points"_a.noconvert(), "bary_derivatives"_a.noconvert(), "face_slot"_a.noconvert(),
        "corner_colors"_a.noconvert(), "background"_a.noconvert(), "out"_a.noconvert(), shade_doc);
  m.def("shade_samples", &shade_samples<double>, "mesh"_a, "lighting"_a, "textures"_a.none(), "footprint"_a,
        "object_id"_a.noconvert(), "prim_id"_a.noconvert(), "bary"_a.noconvert(), "world_position"_a.noconvert(),
        "eye_points"_a.noconvert(), "bary_derivatives"_a.noconvert(), "face_slot"_a.noconvert(),
        "corner_colors"_a.noconvert(), "background"_a.noconvert(), "out"_a.noconvert(), shade_doc);
  m.def("shade_points", &shade_points, "lighting"_a, "points"_a.noconvert(), "normals"_a.noconvert(),
        "tangents"_a.noconvert(), "obj"_a.noconvert(), "out"_a.noconvert(),
        "Colours of (n, 3) world points with normals and tangent guesses of objects obj (flat and Gouraud).");
  m.def("mark_faces", &mark_faces, "object_id"_a.noconvert(), "prim_id"_a.noconvert(), "object_mode"_a.noconvert(),
        "face_offset"_a.noconvert(), "mode"_a, "marked"_a.noconvert(),
        "marked[f] = True for every face of a `mode` object that some sample sees.");
  m.def("face_uv_derivatives", &face_uv_derivatives, "positions"_a.noconvert(), "uvs"_a.noconvert(),
        "faces"_a.noconvert(), "face_object"_a.noconvert(), "has_uvs"_a.noconvert(), "out"_a.noconvert(),
        "threads"_a, "dp/du, dp/dv of every face into out (F, 6) (src/core/shading/frame.h).");
  m.def("normal_rows", &normal_rows, "mesh"_a, "face"_a.noconvert(), "bary"_a.noconvert(), "flat"_a.noconvert(),
        "out"_a.noconvert(),
        "The normal each hit is shaded with: the face's under flat shading, else the interpolated one.");
  bind_shading_clones(m);
}

}  // namespace castline::bindings
