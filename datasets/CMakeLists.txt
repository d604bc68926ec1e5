# datasets: generators of the analytic models (code, not copies) and the manifests and fetch
# scripts for real data, which lives outside the repository (../shared/datasets).
add_library(plinth_datasets STATIC
  generated/box_union.cpp
  generated/generated_models.cpp
  generated/revolve.cpp
)
target_include_directories(plinth_datasets PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(plinth_datasets PUBLIC plinth_kernels PRIVATE plinth_warnings)
