# castline._core: the per-sample kernels in C++20, bound with nanobind, built by scikit-build-core
# (pyproject.toml's cmake.source-dir); see README.md here for how the files map to castline's modules.
cmake_minimum_required(VERSION 3.19...3.31)  # 3.19: execute_process(COMMAND_ERROR_IS_FATAL)
project(castline_core LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release: GCC's -O3)" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# castline relies on IEEE inf and NaN and on its operation order: no -ffast-math, and no fused
# multiply-add contraction anywhere (nanobind's own library included), so results do not depend on
# the CPU.  No -march=native: a wheel built here must run on any x86-64.
# Two of -ffast-math's parts that change no value, kept because the batched kernels vectorise only
# with them: -fno-math-errno (castline never reads errno; with it GCC must call the library for a
# square root) and -fno-trapping-math (castline never enables floating-point traps; with it GCC will
# not compute both sides of a select, such as a division a lane then discards).  Rounding, inf, NaN
# and the order of operations stay IEEE's: the golden record (tests/golden/) matches bit for bit.
add_compile_options(-ffp-contract=off -fno-fast-math -fno-math-errno -fno-trapping-math)

find_package(Python 3.11 COMPONENTS Interpreter Development.Module REQUIRED)
# nanobind's documented way: ask the nanobind Python package (a build requirement) for its CMake files.
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT COMMAND_ERROR_IS_FATAL ANY)
find_package(nanobind CONFIG REQUIRED)

# The kernels: plain C++ that never sees Python, compiled -O3 (nanobind builds its bindings for size).
add_library(castline_kernels STATIC
  clone_choice.cpp
  film/filters.cpp
  film/resolve.cpp
  raster/bsp/boxes.cpp
  raster/bsp/build.cpp
  raster/bsp/choice.cpp
  raster/bsp/cut.cpp
  raster/bsp/order.cpp
  raster/bsp/partition.cpp
  raster/bsp/plane.cpp
  raster/bin.cpp
  raster/derivatives.cpp
  raster/edge_tests.cpp
  raster/float_cover.cpp
  raster/lee.cpp
  raster/lines.cpp
  raster/painter.cpp
  raster/project.cpp
  raster/rebuild.cpp
  raster/scanline.cpp
  raster/simd/clones.cpp
  raster/simd/cover_clones.cpp
  raster/simd/cover_reference.cpp
  raster/simd/rebuild_clones.cpp
  raster/simd/rebuild_reference.cpp
  raster/traverse.cpp
  raster/warnock.cpp
  raycast/bare_rate.cpp
  raycast/embree_library.cpp
  raycast/embree_scene.cpp
  raycast/hits.cpp
  raycast/differentials.cpp
  raycast/primary.cpp
  raycast/simd/batch_clones.cpp
  raycast/simd/clones.cpp
  raycast/simd/reference.cpp
  raycast/secondary.cpp
  shading/frame.cpp
  shading/lambert.cpp
  shading/phong.cpp
  shading/blinn_phong.cpp
  shading/ggx.cpp
  shading/disney_reference.cpp
  shading/disney_mitsuba.cpp
  shading/models.cpp
  shading/brdf_rows.cpp
  shading/classic.cpp
  shading/physical.cpp
  shading/textured.cpp
  shading/samples.cpp
  shading/tile_gather.cpp
  shading/simd/clones.cpp
  shading/simd/phong_batch.cpp
  shading/simd/phong_clones.cpp
  shading/simd/phong_reference.cpp
  shading/simd/phong_tile.cpp
  textures/mipmap.cpp
  textures/sat.cpp
  textures/procedural.cpp
  textures/table.cpp
  environment/table.cpp
  environment/response.cpp
  environment/pass.cpp
  world/dropped_faces.cpp
  world/face_geometry.cpp)
target_include_directories(castline_kernels PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(castline_kernels PRIVATE -Wall -Wextra)
# The vectorised kernels' scalar references (shading/simd/, raster/simd/, raycast/simd/): their lanes one at a time.
set_source_files_properties(shading/simd/phong_reference.cpp raster/simd/cover_reference.cpp
                            raster/simd/rebuild_reference.cpp raycast/simd/reference.cpp
                            PROPERTIES COMPILE_OPTIONS "-fno-tree-vectorize;-fno-tree-slp-vectorize")
find_package(Threads REQUIRED)
target_link_libraries(castline_kernels PUBLIC Threads::Threads ${CMAKE_DL_LIBS})  # dlopen: the Embree library

nanobind_add_module(_core NB_STATIC bindings/module.cpp bindings/bsp.cpp bindings/differentials.cpp
                    bindings/environment.cpp bindings/film.cpp bindings/raster.cpp bindings/raycast.cpp
                    bindings/secondary.cpp bindings/shading.cpp bindings/shading_functions.cpp
                    bindings/textures.cpp bindings/threads.cpp bindings/world.cpp)
target_link_libraries(_core PRIVATE castline_kernels)
install(TARGETS _core LIBRARY DESTINATION castline)
