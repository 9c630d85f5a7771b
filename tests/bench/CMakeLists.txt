find_package(benchmark REQUIRED)

# Google Benchmark targets: built with the project (FACADE_BUILD_BENCHMARKS), run by hand, never ctest tests.
# Results and the command lines that produced them: docs/benchmarks.md.

# facade_add_benchmark(<name> [LIBS <extra libs...>]): tests/bench/<name>.cpp → ${PROJECT_BINARY_DIR}/bench/<name>.
function(facade_add_benchmark name)
  cmake_parse_arguments(B "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp steady_heap.cpp)  # steady_heap.cpp: glibc's heap fixed before main
  target_link_libraries(${name} PRIVATE facade facade_evaluation benchmark::benchmark ${B_LIBS})
  target_compile_options(${name} PRIVATE ${FACADE_WARNINGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()

# PCL's organised and SAC pipelines are the baselines: their libraries are linked here only.
facade_add_benchmark(bench_candidates
  LIBS ${PCL_SEGMENTATION_LIBRARIES} ${PCL_FEATURES_LIBRARIES} ${PCL_SEARCH_LIBRARIES} opencv_core)
# The MRF on grid energies like the app's, on the grid max-flow and on Boost.Graph's (tests/boost_max_flow.h).
facade_add_benchmark(bench_mrf LIBS opencv_core Boost::headers)

# The MRF stages and the whole segmenter, per preset.
facade_add_benchmark(bench_segmentation LIBS opencv_core)

# pcl_baseline_run: PCL's plane pipelines as a whole process on files, beside the apps' whole-process times.
add_executable(pcl_baseline_run pcl_baseline_run.cpp)
target_link_libraries(pcl_baseline_run PRIVATE facade facade_evaluation)
if(TARGET facade_app_common)  # the apps' heap policy, so that both run the same way
  target_link_libraries(pcl_baseline_run PRIVATE facade_app_common)
  target_include_directories(pcl_baseline_run PRIVATE ${PROJECT_SOURCE_DIR}/apps)
  target_compile_definitions(pcl_baseline_run PRIVATE FACADE_APP_HEAP_POLICY=1)
endif()
target_compile_options(pcl_baseline_run PRIVATE ${FACADE_WARNINGS})
set_target_properties(pcl_baseline_run PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# kitti_report: candidate planes of the KITTI 2015 frames against their ground truth (docs/kitti.md).
add_executable(kitti_report kitti_report.cpp)
target_link_libraries(kitti_report PRIVATE facade facade_evaluation)
target_compile_options(kitti_report PRIVATE ${FACADE_WARNINGS})
set_target_properties(kitti_report PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# Accuracy and experiment tools behind docs/plane_candidates.md, docs/normal_weight.md and docs/facade_labeling.md.
foreach(tool candidates_accuracy normal_weight_sweep detection_accuracy far_facades)
  add_executable(${tool} ${tool}.cpp)
  target_link_libraries(${tool} PRIVATE facade facade_evaluation)
  target_compile_options(${tool} PRIVATE ${FACADE_WARNINGS})
  set_target_properties(${tool} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()
target_sources(normal_weight_sweep PRIVATE ${PROJECT_SOURCE_DIR}/tests/corner_sweep.cpp)
target_include_directories(normal_weight_sweep PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(candidates_accuracy PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(far_facades PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(detection_accuracy PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(kitti_report PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# classifier_accuracy: the three classifiers of the paper's Table 1 on two dataset folders (docs/bma.md).
add_executable(classifier_accuracy classifier_accuracy.cpp)
target_link_libraries(classifier_accuracy PRIVATE facade facade_evaluation opencv_core)
target_compile_options(classifier_accuracy PRIVATE ${FACADE_WARNINGS})
set_target_properties(classifier_accuracy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)

# BMA+D classification stages with the shipped model.
facade_add_benchmark(bench_classifier LIBS opencv_core)
target_compile_definitions(bench_classifier PRIVATE FACADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The whole chain with the shipped models, classification to facades (docs/benchmarks.md, "End to end").
facade_add_benchmark(bench_pipeline LIBS opencv_core)
target_compile_definitions(bench_pipeline PRIVATE FACADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Stereo matching timed apart: the KITTI pair (../shared/data) and a synthetic SGBM pair (docs/benchmarks.md).
facade_add_benchmark(bench_stereo LIBS opencv_core)
target_compile_definitions(bench_stereo PRIVATE FACADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
