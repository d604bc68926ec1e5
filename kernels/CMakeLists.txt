# kernels: hot loops over plain arrays, one algorithm per file; nothing here knows of files,
# models, sweeps or the command line.
add_library(plinth_kernels STATIC
  arm_chain.cpp
  arm_kinematics.cpp
  band_mask.cpp
  cluster_bounds.cpp
  cluster_samples.cpp
  convex_decomposition.cpp
  convex_hull_2d.cpp
  convex_hull_3d.cpp
  face_adjacency.cpp
  face_components.cpp
  grid_triangulation.cpp
  lzf_decompress.cpp
  mesh_collision.cpp
  mesh_integrals.cpp
  min_area_rectangle.cpp
  orient_faces.cpp
  planar_clusters.cpp
  plane_fit.cpp
  polygon_margin.cpp
  polygon_triangulation.cpp
  reach_map.cpp
  rigid_drop.cpp
  ray_scene.cpp
  settle_support.cpp
  support_raster.cpp
  upper_hull_facet.cpp
  slab_section.cpp
  spatial_partition.cpp
  weld_vertices.cpp
)
target_include_directories(plinth_kernels PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(plinth_kernels SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
# (no kernel reads errno: without it sqrt and the like compile to single instructions, with no
# error branch; the same values)
target_compile_options(plinth_kernels PRIVATE -fno-math-errno)
target_link_libraries(plinth_kernels PUBLIC Eigen3::Eigen PRIVATE SuiteSparse::CXSparse embree fcl PkgConfig::BULLET HACD::HACD ${orocos_kdl_LIBRARIES} TBB::tbb
                      plinth_warnings)
