# engine: the pipeline stages over plain data, and the command line (engine/cli).
add_library(plinth_engine STATIC
  cache_entry.cpp
  click_sets.cpp
  cluster_cache.cpp
  clusters.cpp
  datasets_path.cpp
  file_bytes.cpp
  heatmap.cpp
  heatmap_image.cpp
  model.cpp
  model_summary.cpp
  physics_referee.cpp
  placement.cpp
  placement_summary.cpp
  process_memory.cpp
  psb_classes.cpp
  read_assimp.cpp
  read_off.cpp
  read_pcd.cpp
  read_ply.cpp
  reach.cpp
  reach_map_check.cpp
  reach_map_file.cpp
  result_store.cpp
  render.cpp
  report.cpp
  robot.cpp
  robot_setup.cpp
  repair.cpp
  scene_export.cpp
  sweep.cpp
  sweep_spec_file.cpp
  text_scanner.cpp
  validation.cpp
)
target_include_directories(plinth_engine PUBLIC ${PROJECT_SOURCE_DIR})
# the report page's style and script, from reports/, as a generated header
file(READ ${PROJECT_SOURCE_DIR}/reports/report.css PLINTH_REPORT_CSS)
file(READ ${PROJECT_SOURCE_DIR}/reports/report.js PLINTH_REPORT_JS)
configure_file(report_assets.h.in ${PROJECT_BINARY_DIR}/generated/engine/report_assets.h @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/reports/report.css ${PROJECT_SOURCE_DIR}/reports/report.js)
target_include_directories(plinth_engine PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(plinth_engine PRIVATE
                           PLINTH_DATASETS_DEFAULT="${PLINTH_DATASETS_DEFAULT}")
target_link_libraries(plinth_engine
  PUBLIC plinth_kernels plinth_datasets nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp PkgConfig::URDFDOM SQLite::SQLite3 TBB::tbb yaml-cpp ${OpenCV_LIBS}
          plinth_warnings)

add_executable(plinth cli/main.cpp cli/demo.cpp cli/heatmap_command.cpp cli/mpi_world.cpp
               cli/stop_signals.cpp cli/sweep_command.cpp)
target_link_libraries(plinth PRIVATE plinth_engine CLI11::CLI11 TBB::tbb plinth_warnings)
# MPI only in the command line's world file: sweeps across ranks under mpirun
if(MPI_CXX_FOUND)
  target_link_libraries(plinth PRIVATE MPI::MPI_CXX)
  set_source_files_properties(cli/mpi_world.cpp PROPERTIES COMPILE_DEFINITIONS PLINTH_HAVE_MPI)
endif()
target_compile_definitions(plinth PRIVATE PLINTH_VERSION="${PROJECT_VERSION}")
