// castline._core's rasterizer functions (src/core/raster/).
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <array>
#include <vector>

#include "bindings/arrays.h"
#include "bindings/module.h"
#include "raster/bin.h"
#include "raster/derivatives.h"
#include "raster/edge_tests.h"
#include "raster/lines.h"
#include "raster/painter.h"
#include "raster/project.h"
#include "raster/rebuild.h"
#include "raster/simd/clones.h"
#include "raster/traverse.h"
#include "raster/warnock.h"

namespace castline::bindings {
namespace {

using namespace nb::literals;
namespace raster = castline::raster;

using Corners = In<double, nb::shape<-1, 3, 2>>;    // ScreenTriangles.xy
using CornerZ = In<double, nb::shape<-1, 3>>;       // ScreenTriangles.z (and inv_w)
using Offsets = In<double, nb::shape<-1, 2>>;       // SamplePattern.kernel_arguments' offsets
using Jitter = In<int64_t, nb::shape<-1, 2>>;       // and its jitter_first, jitter_count
using Indices = In<int64_t, nb::shape<-1>>;
using Matrix = In<double, nb::shape<4, 4>>;
using Samples = Out<int32_t, nb::shape<-1, -1, -1>>;  // (k, height, width)

int64_t rows(const auto& a) { return static_cast<int64_t>(a.shape(0)); }

raster::TileGrid tile_grid(int64_t tile, int64_t tiles_x, int64_t width, int64_t height) {
  require(tile > 0 && width > 0 && height > 0 && tiles_x == (width + tile - 1) / tile,
          "tile > 0, a frame of width x height, tiles_x = ceil(width / tile)");
  return {tile, tiles_x, width, height};
}

int64_t tile_count(const raster::TileGrid& grid) { return grid.tiles_x * ((grid.height + grid.tile - 1) / grid.tile); }

using ChunkCounts = Out<int64_t, nb::shape<-1, -1>>;  // (chunks, tiles)

void count_bins(Corners xy, double lo_x, double hi_x, double lo_y, double hi_y, int64_t width, int64_t height,
                int64_t tile, int64_t tiles_x, ChunkCounts counts, int threads) {
  const auto grid = tile_grid(tile, tiles_x, width, height);
  require(rows(counts) == raster::bin_chunks(rows(xy)) && static_cast<int64_t>(counts.shape(1)) == tile_count(grid),
          "counts: one row per chunk of BIN_CHUNK triangles, one column per tile");
  nb::gil_scoped_release release;
  raster::count_bins(xy.data(), rows(xy), {lo_x, hi_x, lo_y, hi_y}, grid, counts.data(), threads);
}

void fill_bins(Corners xy, double lo_x, double hi_x, double lo_y, double hi_y, int64_t width, int64_t height,
               int64_t tile, int64_t tiles_x, Indices start, In<int64_t, nb::shape<-1, -1>> counts,
               Out<int64_t, nb::shape<-1>> items, int threads) {
  const auto grid = tile_grid(tile, tiles_x, width, height);
  require(rows(start) == tile_count(grid) + 1, "start: one per tile and the end");
  require(rows(counts) == raster::bin_chunks(rows(xy)) && static_cast<int64_t>(counts.shape(1)) == tile_count(grid),
          "counts: count_bins' (chunks, tiles)");
  require(rows(items) == start.data()[rows(start) - 1], "items: start[-1] entries");
  nb::gil_scoped_release release;
  raster::fill_bins(xy.data(), rows(xy), {lo_x, hi_x, lo_y, hi_y}, grid, start.data(), counts.data(), items.data(),
                    threads);
}

// The sample buffers of a traversal: tri (k, height, width), and the depth buffer in the camera's format.
raster::SampleBuffers sample_buffers(Samples& tri, Out<int32_t, nb::shape<-1, -1, -1>>& zbuf_i,
                                     Out<float, nb::shape<-1, -1, -1>>& zbuf_f, int32_t* seen, bool int_depth) {
  const auto same_shape = [&](const auto& a) {
    return a.shape(0) == tri.shape(0) && a.shape(1) == tri.shape(1) && a.shape(2) == tri.shape(2);
  };
  require(int_depth ? same_shape(zbuf_i) : same_shape(zbuf_f), "the depth buffer in use: tri_buf's shape");
  return {tri.data(), zbuf_i.data(), zbuf_f.data(), seen, static_cast<int64_t>(tri.shape(1)),
          static_cast<int64_t>(tri.shape(2)), int_depth};
}

struct TraversalFrame {
  raster::TileGrid grid;
  sampling::PatternArguments pattern;
  int64_t k;
};

TraversalFrame traversal_frame(const Indices& order, const Corners& xy, const CornerZ& z, const Offsets& offsets,
                               const Jitter& jitter_first, const Jitter& jitter_count, int64_t seed,
                               const Indices& bin_start, const Indices& bin_items, int64_t tiles_x, int64_t tile,
                               const Samples& tri) {
  const int64_t k = static_cast<int64_t>(tri.shape(0));
  const auto grid = tile_grid(tile, tiles_x, static_cast<int64_t>(tri.shape(2)), static_cast<int64_t>(tri.shape(1)));
  require(rows(z) == rows(xy), "z: one row per triangle");
  require(rows(order) == tile_count(grid) && rows(bin_start) == tile_count(grid) + 1,
          "order: one per tile; bin_start: one per tile and the end");
  require(rows(bin_items) == bin_start.data()[rows(bin_start) - 1], "bin_items: bin_start[-1] entries");
  return {grid, pattern_arguments(offsets, jitter_first, jitter_count, seed, k), k};
}

// A band of a frame of frame_height rows: the buffers hold rows row0 .. row0 + height - 1, and order lists
// tiles lying within them only.
void require_band(const Indices& order, const raster::TileGrid& grid, int64_t row0, int64_t rows) {
  require(row0 >= 0 && row0 % grid.tile == 0 && row0 + rows <= grid.height, "row0: a tile row of the frame");
  for (int64_t n = 0; n < static_cast<int64_t>(order.shape(0)); ++n) {
    const int64_t t = order.data()[n], y0 = t / grid.tiles_x * grid.tile;
    require(t >= 0 && t < tile_count(grid) && y0 >= row0 && std::min(y0 + grid.tile, grid.height) <= row0 + rows,
            "order: tiles within the band's rows");
  }
}

void traverse_tiles(Indices order, Corners xy, CornerZ z, Offsets offsets, Jitter jitter_first, Jitter jitter_count,
                    int64_t seed, Indices bin_start, Indices bin_items, int64_t tiles_x, int64_t tile, bool scanline,
                    bool int_depth, int64_t mode, int64_t layer, bool inclusive, bool float_coverage,
                    Out<int32_t, nb::shape<-1, -1, -1>> zbuf_i, Out<float, nb::shape<-1, -1, -1>> zbuf_f,
                    Out<int32_t, nb::shape<-1, -1, -1>> seen, Samples tri_buf, int threads, int64_t frame_height,
                    int64_t row0) {
  const bool band = frame_height >= 0;
  auto frame = band ? TraversalFrame{tile_grid(tile, tiles_x, static_cast<int64_t>(tri_buf.shape(2)), frame_height),
                                     pattern_arguments(offsets, jitter_first, jitter_count, seed,
                                                       static_cast<int64_t>(tri_buf.shape(0))),
                                     static_cast<int64_t>(tri_buf.shape(0))}
                    : traversal_frame(order, xy, z, offsets, jitter_first, jitter_count, seed, bin_start, bin_items,
                                      tiles_x, tile, tri_buf);
  if (band) {
    require(rows(z) == rows(xy) && rows(bin_start) == tile_count(frame.grid) + 1, "z, bin_start: the frame's");
    require_band(order, frame.grid, row0, static_cast<int64_t>(tri_buf.shape(1)));
  }
  require(mode >= 0 && mode <= 4, "mode: DEPTH_TEST, COUNT, OVERWRITE, LAYER or DEPTH_TEST_LAST");
  const auto rule = raster::DepthRule{static_cast<raster::Mode>(mode), layer};
  if (rule.mode == raster::Mode::layer)
    require(seen.shape(0) == tri_buf.shape(0) && seen.shape(1) == tri_buf.shape(1) &&
                seen.shape(2) == tri_buf.shape(2),
            "seen: tri_buf's shape in mode LAYER");
  auto buffers = sample_buffers(tri_buf, zbuf_i, zbuf_f, seen.data(), int_depth);
  buffers.row0 = band ? row0 : 0;
  nb::gil_scoped_release release;
  raster::traverse_tiles(order.data(), rows(order), {xy.data(), z.data()}, frame.pattern, frame.k,
                         {bin_start.data(), bin_items.data()}, frame.grid, {scanline, inclusive, rule, float_coverage}, buffers,
                         threads);
}

void warnock_tiles(Indices order, Corners xy, CornerZ z, Offsets offsets, Jitter jitter_first, Jitter jitter_count,
                   int64_t seed, Indices bin_start, Indices bin_items, int64_t tiles_x, int64_t tile, bool int_depth,
                   bool inclusive, Out<int32_t, nb::shape<-1, -1, -1>> zbuf_i,
                   Out<float, nb::shape<-1, -1, -1>> zbuf_f, Samples tri_buf,
                   Out<int64_t, nb::shape<-1, raster::warnock_stats>> stats, int threads) {
  const auto frame = traversal_frame(order, xy, z, offsets, jitter_first, jitter_count, seed, bin_start, bin_items,
                                     tiles_x, tile, tri_buf);
  require(rows(stats) == rows(order), "stats: one row per tile");
  const auto buffers = sample_buffers(tri_buf, zbuf_i, zbuf_f, nullptr, int_depth);
  nb::gil_scoped_release release;
  raster::warnock_tiles(order.data(), rows(order), {xy.data(), z.data()}, frame.pattern, frame.k,
                        {bin_start.data(), bin_items.data()}, frame.grid, inclusive, buffers, stats.data(), threads);
}

void rebuild_samples(int64_t lo, int64_t hi, In<int32_t, nb::shape<-1, -1, -1>> tri_buf, Corners xy, CornerZ inv_w,
                     Indices clip_slot, In<double, nb::shape<-1, 3, 3>> clip_bary, Indices face,
                     In<int32_t, nb::shape<-1>> face_object, Indices face_offset, Offsets offsets,
                     Jitter jitter_first, Jitter jitter_count, int64_t seed, In<int32_t, nb::shape<-1, 3>> faces,
                     In<double, nb::shape<-1, 3>> positions, Out<int32_t, nb::shape<-1>> object_id,
                     Out<int32_t, nb::shape<-1>> prim_id, Out<double, nb::shape<-1, 3>> bary,
                     Out<double, nb::shape<-1, 3>> world_position, int64_t sample0, int64_t row0) {
  require(sample0 >= 0 && row0 >= 0, "sample0, row0: where tri_buf lies in the frame");
  const raster::IdBuffer ids{tri_buf.data(), static_cast<int64_t>(tri_buf.shape(0)),
                             static_cast<int64_t>(tri_buf.shape(1)), static_cast<int64_t>(tri_buf.shape(2)), sample0,
                             row0};
  const int64_t n = ids.k * ids.height * ids.width;
  require(0 <= lo && lo <= hi && hi <= ids.k * ids.height, "lo .. hi: sample rows of tri_buf");
  require(rows(object_id) == n && rows(prim_id) == n && rows(bary) == n && rows(world_position) == n,
          "object_id, prim_id, bary, world_position: one row per sample of tri_buf");
  require(rows(inv_w) == rows(xy) && rows(clip_slot) == rows(xy) && rows(face) == rows(xy),
          "inv_w, clip_slot, face: one row per triangle");
  require(rows(face_object) == rows(faces), "face_object: one per face");
  require(sample0 + ids.k <= rows(offsets), "sample0: tri_buf's samples within the pattern's");
  const auto pattern = pattern_arguments(offsets, jitter_first, jitter_count, seed, rows(offsets));
  nb::gil_scoped_release release;
  raster::rebuild_samples(lo, hi, ids, {xy.data(), inv_w.data(), clip_slot.data(), clip_bary.data(), face.data()},
                          {face_object.data(), face_offset.data(), faces.data(), positions.data()}, pattern,
                          {object_id.data(), prim_id.data(), bary.data(), world_position.data()});
}

void project_vertices(In<double, nb::shape<-1, 3>> positions, Matrix ndc_from_world, Matrix screen, double side_x,
                      double side_y, double guard_x, double guard_y, bool has_far, Out<double, nb::shape<-1, 4>> clip,
                      Out<double, nb::shape<-1, 2>> xy, Out<double, nb::shape<-1>> z,
                      Out<uint8_t, nb::shape<-1>> outcode, int threads) {
  const int64_t n = rows(positions);
  require(rows(clip) == n && rows(xy) == n && rows(z) == n && rows(outcode) == n,
          "clip, xy, z, outcode: one per vertex");
  nb::gil_scoped_release release;
  raster::project_vertices(positions.data(), n, ndc_from_world.data(), screen.data(),
                           {side_x, side_y, guard_x, guard_y, has_far},
                           {clip.data(), xy.data(), z.data(), outcode.data()}, threads);
}

void classify_faces(In<int32_t, nb::shape<-1, 3>> faces, In<uint8_t, nb::shape<-1>> outcode,
                    In<bool, nb::shape<-1>> dropped, Out<int8_t, nb::shape<-1>> status, int threads) {
  require(rows(dropped) == rows(faces) && rows(status) == rows(faces), "dropped, status: one per face");
  nb::gil_scoped_release release;
  raster::classify_faces(faces.data(), rows(faces), outcode.data(), dropped.data(), status.data(), threads);
}

void emit_faces(In<int32_t, nb::shape<-1, 3>> faces, In<double, nb::shape<-1, 4>> clip,
                In<double, nb::shape<-1, 2>> vertex_xy, In<double, nb::shape<-1>> vertex_z,
                In<int8_t, nb::shape<-1>> status, Indices slot, Out<double, nb::shape<-1, 3, 2>> xy,
                Out<double, nb::shape<-1, 3>> z, Out<double, nb::shape<-1, 3>> inv_w, Out<int64_t, nb::shape<-1>> face,
                Out<int64_t, nb::shape<-1>> clip_slot, int threads) {
  require(rows(status) == rows(faces) && rows(slot) == rows(faces), "status, slot: one per face");
  require(rows(z) == rows(xy) && rows(inv_w) == rows(xy) && rows(face) == rows(xy) && rows(clip_slot) == rows(xy),
          "xy, z, inv_w, face, clip_slot: one row per triangle");
  nb::gil_scoped_release release;
  raster::emit_faces(faces.data(), rows(faces), clip.data(), vertex_xy.data(), vertex_z.data(), status.data(),
                     slot.data(), {xy.data(), z.data(), inv_w.data(), face.data(), clip_slot.data()}, threads);
}

void project_clip_points(In<double, nb::shape<-1, 4>> clip, Matrix screen, Out<double, nb::shape<-1, 2>> xy,
                         Out<double, nb::shape<-1>> z, Out<double, nb::shape<-1>> inv_w) {
  require(rows(xy) == rows(clip) && rows(z) == rows(clip) && rows(inv_w) == rows(clip), "xy, z, inv_w: one per point");
  nb::gil_scoped_release release;
  raster::project_clip_points(clip.data(), rows(clip), screen.data(), xy.data(), z.data(), inv_w.data());
}

void sample_edge_tests(Corners xy, CornerZ z, Offsets offsets, Jitter jitter_first, Jitter jitter_count, int64_t seed,
                       int64_t width, Indices tri, Indices sample, Indices col, Indices row,
                       Out<bool, nb::shape<-1>> inside_snapped, Out<bool, nb::shape<-1>> on_snapped_edge,
                       Out<bool, nb::shape<-1>> inside_exact, Out<double, nb::shape<-1>> edge_gap,
                       Out<double, nb::shape<-1>> plane_z, bool float_coverage) {
  const int64_t n = rows(tri);
  require(rows(sample) == n && rows(col) == n && rows(row) == n && rows(inside_snapped) == n &&
              rows(on_snapped_edge) == n && rows(inside_exact) == n && rows(edge_gap) == n && rows(plane_z) == n,
          "tri, sample, col, row and the outputs: one per query");
  const auto pattern = pattern_arguments(offsets, jitter_first, jitter_count, seed, rows(offsets));
  nb::gil_scoped_release release;
  raster::sample_edge_tests({xy.data(), z.data()}, pattern, width,
                            {tri.data(), sample.data(), col.data(), row.data(), n},
                            {inside_snapped.data(), on_snapped_edge.data(), inside_exact.data(), edge_gap.data(),
                             plane_z.data()},
                            float_coverage);
}

void bary_derivatives(In<int32_t, nb::shape<-1>> object_id, In<int32_t, nb::shape<-1>> prim_id, int64_t width,
                      int64_t height, Indices face_offset, In<int32_t, nb::shape<-1, 3>> faces,
                      In<double, nb::shape<-1, 3>> positions, Matrix screen_from_world, Offsets offsets,
                      Jitter jitter_first, Jitter jitter_count, int64_t seed, Out<double, nb::shape<-1, 4>> out,
                      int threads) {
  const int64_t n = rows(object_id);
  require(rows(prim_id) == n && rows(out) == n, "prim_id, out: one row per sample");
  require(width > 0 && height > 0 && n % (width * height) == 0, "samples: whole frames of width x height");
  const auto pattern = pattern_arguments(offsets, jitter_first, jitter_count, seed, n / (width * height));
  nb::gil_scoped_release release;
  raster::bary_derivatives({object_id.data(), prim_id.data(), n, width, height},
                           {face_offset.data(), faces.data(), positions.data()}, screen_from_world.data(), pattern,
                           out.data(), threads);
}

int64_t midpoint_line(int64_t x0, int64_t y0, int64_t x1, int64_t y1, Out<int64_t, nb::shape<-1, 2>> out) {
  const int64_t dx = x1 > x0 ? x1 - x0 : x0 - x1, dy = y1 > y0 ? y1 - y0 : y0 - y1;
  require(rows(out) > (dx > dy ? dx : dy), "out: a row per pixel of the line");
  return raster::midpoint_line(x0, y0, x1, y1, out.data());
}

void draw_wire(In<double, nb::shape<-1, 2, 2>> segments, In<double, nb::shape<-1, 2>> z,
               In<double, nb::shape<-1, -1>> depth, double offset, In<double, nb::shape<3>> color,
               Out<float, nb::shape<-1, -1, 3>> image) {
  require(rows(z) == rows(segments), "z: one row per segment");
  require(image.shape(0) == depth.shape(0) && image.shape(1) == depth.shape(1), "image: depth's (height, width)");
  const raster::WireTarget target{depth.data(), image.data(), static_cast<int64_t>(depth.shape(0)),
                                  static_cast<int64_t>(depth.shape(1))};
  nb::gil_scoped_release release;
  raster::draw_wire(segments.data(), z.data(), rows(segments), offset, color.data(), target);
}

using PairArray = nb::ndarray<nb::numpy, int64_t, nb::shape<-1, 2>>;

PairArray candidate_pairs(Indices bin_start, Indices bin_items, int64_t tiles_x, int64_t tile, int64_t width,
                          int64_t height, Corners xy, CornerZ z) {
  const auto grid = tile_grid(tile, tiles_x, width, height);
  require(rows(bin_start) == tile_count(grid) + 1, "bin_start: one per tile and the end");
  require(rows(z) == rows(xy), "z: one row per triangle");
  auto* pairs = new std::vector<std::array<int64_t, 2>>();
  {
    nb::gil_scoped_release release;
    *pairs = raster::candidate_pairs({bin_start.data(), bin_items.data()}, grid, {xy.data(), z.data()});
  }
  const size_t count = pairs->size();
  if (pairs->empty()) pairs->push_back({0, 0});  // a valid pointer for the empty array
  nb::capsule owner(pairs, [](void* p) noexcept { delete static_cast<std::vector<std::array<int64_t, 2>>*>(p); });
  return PairArray(pairs->data()->data(), {count, 2}, owner);
}

void pair_relations(In<int64_t, nb::shape<-1, 2>> pairs, Corners xy, CornerZ z, Out<int8_t, nb::shape<-1>> relation,
                    Out<double, nb::shape<-1>> overlap,
                    Out<double, nb::shape<-1, raster::polygon_corners, 2>> polygons,
                    Out<int64_t, nb::shape<-1>> sizes) {
  const int64_t n = rows(pairs);
  require(rows(relation) == n && rows(overlap) == n && rows(polygons) == n && rows(sizes) == n,
          "relation, overlap, polygons, sizes: one row per pair");
  nb::gil_scoped_release release;
  raster::pair_relations(pairs.data(), n, {xy.data(), z.data()},
                         {relation.data(), overlap.data(), polygons.data(), sizes.data()});
}

}  // namespace

// The rasterizer's vectorised kernels' clones (src/core/raster/simd/clones.h); CASTLINE_RASTER_CLONE is
// read here, at import, so a bad value fails the import with its one line.
void bind_raster_clones(nb::module_& m) {
  raster::simd::selected_clone();
  m.def("raster_clones", &raster::simd::supported_clones,
        "The rasterizer clones this CPU runs, narrowest first: 'reference' (scalar), 'sse2', 'avx2', 'avx512f'.");
  m.def("raster_clone", &raster::simd::selected_clone, "The rasterizer clone in use.");
  m.def("set_raster_clone", &raster::simd::select_clone, "name"_a,
        "Cover and rebuild with clone `name` from now on (ValueError when this CPU does not run it).");
}

void bind_raster(nb::module_& m) {
  bind_raster_clones(m);
  m.def("count_bins", &count_bins, "xy"_a.noconvert(), "lo_x"_a, "hi_x"_a, "lo_y"_a, "hi_y"_a, "width"_a, "height"_a,
        "tile"_a, "tiles_x"_a, "counts"_a.noconvert(), "threads"_a,
        "counts[c, b] = the screen triangles of chunk c (BIN_CHUNK triangles) of xy (T, 3, 2) that tile b receives; "
        "lo_x .. hi_y bound the sample offsets (src/core/raster/bin.h).");
  m.def("fill_bins", &fill_bins, "xy"_a.noconvert(), "lo_x"_a, "hi_x"_a, "lo_y"_a, "hi_y"_a, "width"_a, "height"_a,
        "tile"_a, "tiles_x"_a, "start"_a.noconvert(), "counts"_a.noconvert(), "items"_a.noconvert(), "threads"_a,
        "items[start[b]:start[b + 1]] = the triangles of tile b in submission order, chunk by chunk on the pool.");
  m.attr("BIN_CHUNK") = raster::bin_chunk;
  m.def("traverse_tiles", &traverse_tiles, "order"_a.noconvert(), "xy"_a.noconvert(), "z"_a.noconvert(),
        "offsets"_a.noconvert(), "jitter_first"_a.noconvert(), "jitter_count"_a.noconvert(), "seed"_a,
        "bin_start"_a.noconvert(), "bin_items"_a.noconvert(), "tiles_x"_a, "tile"_a, "scanline"_a, "int_depth"_a,
        "mode"_a, "layer"_a, "inclusive"_a, "float_coverage"_a, "zbuf_i"_a.noconvert(), "zbuf_f"_a.noconvert(), "seen"_a.noconvert(),
        "tri_buf"_a.noconvert(), "threads"_a, "frame_height"_a = -1, "row0"_a = 0,
        "Cover the samples (k, height, width) of every tile with its binned triangles: LEE or scan-line, "
        "then the depth mode (castline.raster.traverse; src/core/raster/traverse.h).  With frame_height >= 0 "
        "the buffers hold rows row0 .. row0 + height - 1 of a frame of frame_height rows, and order its tiles there.");
  m.attr("DEPTH_TEST") = static_cast<int64_t>(raster::Mode::depth_test);
  m.attr("COUNT") = static_cast<int64_t>(raster::Mode::count);
  m.attr("OVERWRITE") = static_cast<int64_t>(raster::Mode::overwrite);
  m.attr("LAYER") = static_cast<int64_t>(raster::Mode::layer);
  m.attr("DEPTH_TEST_LAST") = static_cast<int64_t>(raster::Mode::depth_test_last);
  m.def("warnock_tiles", &warnock_tiles, "order"_a.noconvert(), "xy"_a.noconvert(), "z"_a.noconvert(),
        "offsets"_a.noconvert(), "jitter_first"_a.noconvert(), "jitter_count"_a.noconvert(), "seed"_a,
        "bin_start"_a.noconvert(), "bin_items"_a.noconvert(), "tiles_x"_a, "tile"_a, "int_depth"_a, "inclusive"_a,
        "zbuf_i"_a.noconvert(), "zbuf_f"_a.noconvert(), "tri_buf"_a.noconvert(), "stats"_a.noconvert(), "threads"_a,
        "Warnock's subdivision of every tile: the z-buffer's ids and depths, and (tiles, 6) statistics "
        "(src/core/raster/warnock.h).");
  m.attr("WARNOCK_STATS") = static_cast<int64_t>(raster::warnock_stats);
  m.def("rebuild_samples", &rebuild_samples, "lo"_a, "hi"_a, "tri_buf"_a.noconvert(), "xy"_a.noconvert(),
        "inv_w"_a.noconvert(), "clip_slot"_a.noconvert(), "clip_bary"_a.noconvert(), "face"_a.noconvert(),
        "face_object"_a.noconvert(), "face_offset"_a.noconvert(), "offsets"_a.noconvert(),
        "jitter_first"_a.noconvert(), "jitter_count"_a.noconvert(), "seed"_a, "faces"_a.noconvert(),
        "positions"_a.noconvert(), "object_id"_a.noconvert(), "prim_id"_a.noconvert(), "bary"_a.noconvert(),
        "world_position"_a.noconvert(), "sample0"_a = 0, "row0"_a = 0,
        "Sample rows lo .. hi - 1 of tri_buf rebuilt: object, primitive, source barycentrics, world point "
        "(src/core/raster/rebuild.h); tri_buf holds the frame's samples sample0 .. and rows row0 ...");
  m.def("project_vertices", &project_vertices, "positions"_a.noconvert(), "ndc_from_world"_a.noconvert(),
        "screen"_a.noconvert(), "side_x"_a, "side_y"_a, "guard_x"_a, "guard_y"_a, "has_far"_a, "clip"_a.noconvert(),
        "xy"_a.noconvert(), "z"_a.noconvert(), "outcode"_a.noconvert(), "threads"_a,
        "Clip coordinates, outcodes and (in front of the near plane) screen positions of every vertex "
        "(src/core/raster/project.h).");
  m.def("classify_faces", &classify_faces, "faces"_a.noconvert(), "outcode"_a.noconvert(), "dropped"_a.noconvert(),
        "status"_a.noconvert(), "threads"_a, "Per face: 0 dropped, 1 drawn as is, -1 needs homogeneous clipping.");
  m.def("emit_faces", &emit_faces, "faces"_a.noconvert(), "clip"_a.noconvert(), "vertex_xy"_a.noconvert(),
        "vertex_z"_a.noconvert(), "status"_a.noconvert(), "slot"_a.noconvert(), "xy"_a.noconvert(), "z"_a.noconvert(),
        "inv_w"_a.noconvert(), "face"_a.noconvert(), "clip_slot"_a.noconvert(), "threads"_a,
        "Every face of status 1 into its row slot[f] of the screen triangles, unclipped.");
  m.def("project_clip_points", &project_clip_points, "clip"_a.noconvert(), "screen"_a.noconvert(), "xy"_a.noconvert(),
        "z"_a.noconvert(), "inv_w"_a.noconvert(), "Screen position, z and 1/w of (n, 4) clip points with w > 0.");
  m.def("sample_edge_tests", &sample_edge_tests, "xy"_a.noconvert(), "z"_a.noconvert(), "offsets"_a.noconvert(),
        "jitter_first"_a.noconvert(), "jitter_count"_a.noconvert(), "seed"_a, "width"_a, "tri"_a.noconvert(),
        "sample"_a.noconvert(), "col"_a.noconvert(), "row"_a.noconvert(), "inside_snapped"_a.noconvert(),
        "on_snapped_edge"_a.noconvert(), "inside_exact"_a.noconvert(), "edge_gap"_a.noconvert(),
        "plane_z"_a.noconvert(), "float_coverage"_a = false,
        "The traversal's coverage (fixed point, or float64 with float_coverage) beside the exact one, per "
        "(triangle, sample) query "
        "(src/core/raster/edge_tests.h).");
  m.def("bary_derivatives", &bary_derivatives, "object_id"_a.noconvert(), "prim_id"_a.noconvert(), "width"_a,
        "height"_a, "face_offset"_a.noconvert(), "faces"_a.noconvert(), "positions"_a.noconvert(),
        "screen_from_world"_a.noconvert(), "offsets"_a.noconvert(), "jitter_first"_a.noconvert(),
        "jitter_count"_a.noconvert(), "seed"_a, "out"_a.noconvert(), "threads"_a,
        "(n, 4) d(b1, b2)/dx, d(b1, b2)/dy of every sample, analytic per triangle (src/core/raster/derivatives.h).");
  m.def("midpoint_line", &midpoint_line, "x0"_a, "y0"_a, "x1"_a, "y1"_a, "out"_a.noconvert(),
        "The pixels of the integer line (x0, y0)-(x1, y1) into out (n, 2) int64; returns how many.");
  m.def("draw_wire", &draw_wire, "segments"_a.noconvert(), "z"_a.noconvert(), "depth"_a.noconvert(), "offset"_a,
        "color"_a.noconvert(), "image"_a.noconvert(),
        "Screen segments (m, 2, 2) with z (m, 2) drawn into image (h, w, 3) float32 through depth (h, w) "
        "(src/core/raster/lines.h).");
  m.def("candidate_pairs", &candidate_pairs, "bin_start"_a.noconvert(), "bin_items"_a.noconvert(), "tiles_x"_a,
        "tile"_a, "width"_a, "height"_a, "xy"_a.noconvert(), "z"_a.noconvert(),
        "(n, 2) int64 pairs (a < b) whose screen boxes and depth ranges overlap (src/core/raster/painter.h).");
  m.attr("POLYGON_CORNERS") = raster::polygon_corners;
  m.attr("A_FRONT") = static_cast<int64_t>(raster::a_front);
  m.attr("B_FRONT") = static_cast<int64_t>(raster::b_front);
  m.attr("CROSSING") = static_cast<int64_t>(raster::crossing);
  m.attr("TIED") = static_cast<int64_t>(raster::tied);
  m.def("pair_relations", &pair_relations, "pairs"_a.noconvert(), "xy"_a.noconvert(), "z"_a.noconvert(),
        "relation"_a.noconvert(), "overlap"_a.noconvert(), "polygons"_a.noconvert(), "sizes"_a.noconvert(),
        "Per pair: the footprints' intersection polygon (n, 9, 2), its area, and the depth relation.");
}

}  // namespace castline::bindings
