# Google Benchmark programs (release build: cmake --preset bench); bench/run.sh runs them with
# the peers and prints the table recorded in bench/RESULTS.md.
find_package(benchmark REQUIRED)

add_executable(geometry_bench geometry_bench.cpp)
target_link_libraries(geometry_bench PRIVATE roadloop::geometry benchmark::benchmark)

add_executable(bench_polygons bench_polygons.cpp)
target_link_libraries(bench_polygons PRIVATE roadloop::geometry)

add_executable(anim_bench anim_bench.cpp)
target_link_libraries(anim_bench PRIVATE roadloop::scene benchmark::benchmark)

# The viewer's frame loop without a window (viewer/app.hpp): drag steps and playback.
if(TARGET roadloop_viewer_core)
  add_executable(frame_bench frame_bench.cpp)
  target_link_libraries(frame_bench PRIVATE roadloop_viewer_core benchmark::benchmark)
endif()

# Issue 9's checks (SPEC section 7): roadloop check, the viewer's live body tests, corners.
add_executable(check_bench check_bench.cpp)
target_link_libraries(check_bench PRIVATE roadloop::scene benchmark::benchmark)

# Issue 10 item 1: reading scene files, our reader against simdjson On-Demand and nlohmann.
find_package(simdjson REQUIRED)
add_executable(read_bench read_bench.cpp)
target_link_libraries(read_bench PRIVATE roadloop::scene simdjson::simdjson benchmark::benchmark)

# Issue 13 item 5: our spatial indexes against CGAL's box_intersection_d and AABB_tree and
# Boost.Geometry's rtree, on the product's workloads (CGAL's headers stay in this one file).
find_package(CGAL REQUIRED)
add_executable(index_bench index_bench.cpp)
target_link_libraries(index_bench PRIVATE roadloop::geometry CGAL::CGAL benchmark::benchmark)

# Issue 10 item 3's floor: CGAL's Delaunay and constrained Delaunay triangulations of the
# stars alone, beside geometry_bench's BM_Triangulate (CGAL's headers stay in this one file).
add_executable(cdt_floor_bench cdt_floor_bench.cpp)
target_link_libraries(cdt_floor_bench PRIVATE roadloop::geometry CGAL::CGAL benchmark::benchmark)

# Issue 10 items 5 and 6: the viewer's state at 10^6 vertices in memory, part by part, and what
# 1 000 single-vertex edits add to the undo history (a plain program printing tables).
if(TARGET roadloop_viewer_core)
  add_executable(memory_bench memory_bench.cpp)
  target_link_libraries(memory_bench PRIVATE roadloop_viewer_core)
endif()

# Issue 10 item 7: roadloop render's frame loop on scenes/large_star.json, step by step.
if(TARGET roadloop_render)
  add_executable(render_bench render_bench.cpp)
  target_link_libraries(render_bench PRIVATE roadloop::render benchmark::benchmark)
  target_compile_definitions(render_bench PRIVATE ROADLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# Issue 10 item 4's GL side: the viewer's drag step with the kept picture drawn again (EGL).
if(TARGET roadloop_render AND TARGET roadloop_viewer_core)
  add_executable(gl_frame_bench gl_frame_bench.cpp)
  target_link_libraries(gl_frame_bench PRIVATE roadloop_viewer_core roadloop::render
                        benchmark::benchmark)
endif()
