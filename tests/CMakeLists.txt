# tests: GoogleTest, mirroring the source paths (tests/kernels/x_test.cpp tests kernels/x.cpp).
# One binary; ctest runs each test on its own (gtest_discover_tests).
include(GoogleTest)
add_subdirectory(fuzz)
set(PLINTH_TEST_SOURCES
  datasets/fetch_psb_test.cpp
  datasets/generated/generated_models_test.cpp
  engine/cli/main_test.cpp
  engine/click_sets_test.cpp
  engine/cluster_cache_test.cpp
  engine/heatmap_test.cpp
  engine/heatmap_image_test.cpp
  engine/clusters_test.cpp
  engine/model_test.cpp
  engine/physics_referee_test.cpp
  engine/placement_test.cpp
  engine/psb_classes_test.cpp
  engine/read_assimp_test.cpp
  engine/read_off_test.cpp
  engine/read_pcd_test.cpp
  engine/read_ply_test.cpp
  engine/reach_map_check_test.cpp
  engine/reach_map_file_test.cpp
  engine/reach_test.cpp
  engine/render_test.cpp
  engine/robot_test.cpp
  engine/repair_test.cpp
  engine/report_test.cpp
  engine/scene_export_test.cpp
  engine/shared_datasets_test.cpp
  engine/sweep_spec_file_test.cpp
  engine/sweep_test.cpp
  engine/validation_test.cpp
  fuzz/fuzz_targets_test.cpp
  kernels/arm_chain_test.cpp
  kernels/arm_kinematics_test.cpp
  kernels/cluster_bounds_test.cpp
  kernels/cluster_samples_test.cpp
  kernels/convex_decomposition_test.cpp
  kernels/convex_hull_2d_test.cpp
  kernels/convex_hull_3d_test.cpp
  kernels/face_adjacency_test.cpp
  kernels/face_components_test.cpp
  kernels/grid_cells_test.cpp
  kernels/grid_triangulation_test.cpp
  kernels/lzf_decompress_test.cpp
  kernels/mesh_collision_test.cpp
  kernels/mesh_integrals_test.cpp
  kernels/min_area_rectangle_test.cpp
  kernels/orient_faces_test.cpp
  kernels/parallel_for_test.cpp
  kernels/planar_clusters_test.cpp
  kernels/plane_fit_test.cpp
  kernels/ray_scene_test.cpp
  kernels/reach_map_test.cpp
  kernels/rigid_drop_test.cpp
  kernels/settle_support_test.cpp
  kernels/support_raster_test.cpp
  kernels/upper_hull_facet_test.cpp
  kernels/slab_section_test.cpp
  kernels/band_mask_test.cpp
  kernels/spatial_partition_test.cpp
  kernels/union_find_test.cpp
  kernels/polygon_margin_test.cpp
  kernels/polygon_triangulation_test.cpp
  kernels/radix_queue_test.cpp
  kernels/weld_vertices_test.cpp
)

# sanitizer builds test what their sanitizer finds most in, to keep CI in its budget:
# ASan+UBSan the readers, caches, stores, sweeps, the command line and every kernel;
# TSan the code that runs in parallel (the face adjacency, the clustering kernel and its
# concurrent unions, the convex decomposition, the reach map, the placement search and the sweep)
set(PLINTH_TSAN_TEST_SOURCES
  engine/placement_test.cpp
  engine/sweep_test.cpp
  kernels/convex_decomposition_test.cpp
  kernels/face_adjacency_test.cpp
  kernels/parallel_for_test.cpp
  kernels/planar_clusters_test.cpp
  kernels/reach_map_test.cpp
  kernels/union_find_test.cpp
)
if(PLINTH_SANITIZE MATCHES "thread")
  set(PLINTH_TEST_SOURCES ${PLINTH_TSAN_TEST_SOURCES})
elseif(PLINTH_SANITIZE)
  list(FILTER PLINTH_TEST_SOURCES EXCLUDE REGEX
       "(fetch_psb|generated_models|heatmap|heatmap_image|physics_referee|psb_classes|reach|reach_map_check|render|report|robot|scene_export|shared_datasets|validation)_test")
endif()
add_executable(plinth_tests ${PLINTH_TEST_SOURCES})
target_link_libraries(plinth_tests PRIVATE plinth_engine plinth_fuzz_targets GTest::gmock_main TBB::tbb SQLite::SQLite3 ${OpenCV_LIBS}
                      plinth_warnings)
target_compile_definitions(plinth_tests PRIVATE
  PLINTH_BINARY="$<TARGET_FILE:plinth>"
  PLINTH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PLINTH_ROBOTS="${PROJECT_SOURCE_DIR}/datasets/robots"
  PLINTH_SWEEPS="${PROJECT_SOURCE_DIR}/datasets/sweeps"
  PLINTH_DATASETS_SOURCE="${PROJECT_SOURCE_DIR}/datasets"
  PLINTH_README="${PROJECT_SOURCE_DIR}/README.md"
  PLINTH_FUZZ_REGRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions")
if(MPI_CXX_FOUND)
  target_compile_definitions(plinth_tests PRIVATE PLINTH_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(plinth_tests plinth)
gtest_discover_tests(plinth_tests DISCOVERY_TIMEOUT 60)
