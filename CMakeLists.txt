cmake_minimum_required(VERSION 3.20)
# C is enabled because Debian's VTK config (pulled in by PCL) looks for MPI::MPI_C.
project(facade VERSION 0.1.0 LANGUAGES C CXX)

# facade: building facade detection, segmentation and plane estimation for stereo frames.
# Layout: include/facade (public headers), src (library), apps (one command each), tests (gtest + bench).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FACADE_BUILD_APPS "Build the command-line apps" ON)
option(FACADE_BUILD_TESTS "Build the gtest suite" ON)
option(FACADE_BUILD_BENCHMARKS "Build the Google Benchmark targets (never run by ctest)" ON)
option(BUILD_SHARED_LIBS "Build libfacade as a shared library (keeps PCL io / VTK out of every link)" ON)
option(FACADE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FACADE_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (Clang; implies FACADE_SANITIZE)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Only the PCL components the library uses: keeps configure and link lean.
find_package(PCL 1.12 REQUIRED COMPONENTS common sample_consensus features filters io segmentation)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d ml)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)

if(FACADE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FACADE_BUILD_FUZZERS needs Clang (libFuzzer): configure with CXX=clang++ CC=clang")
  endif()
  set(FACADE_SANITIZE ON)
  # Coverage for libFuzzer's guidance in everything built here; the fuzz targets link the fuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(FACADE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting malloc's 16-byte alignment under ASan and frees through its own offset header; then memory
  # that uninstrumented Debian PCL allocated for an Eigen-aligned container (OrganizedMultiPlaneSegmentation's
  # covariances) is freed here the other way. Keep PCL's choice: glibc's and ASan's malloc are 16-byte aligned.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

set(FACADE_WARNINGS -Wall -Wextra)

# Three libraries. facade (facade::facade): what a robot links — lifting, normals, the SAC model, candidate planes,
# the classifier, the MRF, the segmenter, stereo and calibration, image / disparity / planes.json / dataset folder I/O.
# facade_pcd (facade::pcd): PCD files, apart because pcl_io loads VTK. facade_evaluation (facade::evaluation):
# the evaluation and its report, the synthetic renderer and the PCL baselines.
add_library(facade
  src/errors.cpp
  src/calibration.cpp
  src/yaml_lint.cpp
  src/plane.cpp
  src/plane_fit.cpp
  src/ground_plane.cpp
  src/io.cpp
  src/image_header.cpp
  src/image_codec.cpp
  src/pcd_writer.cpp
  src/dataset.cpp
  src/stereo.cpp
  src/stereo_rectification.cpp
  src/uvd_cloud.cpp
  src/valid_point_sampler.cpp
  src/window_normal_estimation.cpp
  src/sac_model_normal_weighted_plane.cpp
  src/candidate_support.cpp
  src/candidate_kernels.cpp
  src/candidate_geometry.cpp
  src/candidate_set.cpp
  src/candidate_refit.cpp
  src/candidate_ransac.cpp
  src/plane_candidates.cpp
  src/cpu_dispatch.cpp
  src/aggregation.cpp
  src/bma_features.cpp
  src/bma_feature_maps.cpp
  src/bma_feature_tables.cpp
  src/real_adaboost.cpp
  src/bma_model.cpp
  src/bma_stacked_columns.cpp
  src/bma_model_file.cpp
  src/bma_classifier.cpp
  src/mrf_problem.cpp
  src/mrf_quantiser.cpp
  src/mrf_expansion.cpp
  src/graph_cut_mrf.cpp
  src/overlay.cpp
  src/facade_labeler.cpp
  src/facade_crease_split.cpp
  src/facade_segmenter.cpp
  src/segmentation_lattice.cpp
  src/facade_tracker.cpp
  src/facade_sequence.cpp
)
add_library(facade::facade ALIAS facade)
target_include_directories(facade PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(facade PRIVATE ${FACADE_WARNINGS})
# RANSAC's inner loop (SampleConsensusModelNormalWeightedPlane::countWithinDistance) clamps a cosine with std::min;
# GCC vectorises that only when it may evaluate comparisons speculatively, i.e. without trapping math. The flag
# changes no result (no reassociation, no contraction): it only states that nothing here relies on FP exceptions.
set_source_files_properties(src/sac_model_normal_weighted_plane.cpp PROPERTIES
  COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-trapping-math>")
# PCL's CMake exports plain variables, not targets: public because the PCL-style class headers include PCL.
target_include_directories(facade SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_compile_definitions(facade PUBLIC ${PCL_DEFINITIONS})
target_link_libraries(facade
  PUBLIC ${PCL_COMMON_LIBRARIES} ${PCL_SAMPLE_CONSENSUS_LIBRARIES} ${PCL_FEATURES_LIBRARIES}
         ${PCL_FILTERS_LIBRARIES} Eigen3::Eigen opencv_core
  PRIVATE Threads::Threads opencv_imgproc opencv_calib3d opencv_ml PNG::PNG ${CMAKE_DL_LIBS}
          nlohmann_json::nlohmann_json)
set_target_properties(facade PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0 POSITION_INDEPENDENT_CODE ON)
# OpenCV's imgcodecs (~140 shared libraries: GDAL, GDCM, ...) only for the image formats libpng and the PNM reader
# do not cover, loaded by libfacade on first use from beside itself (src/image_codec.cpp).
add_library(facade_imgcodecs MODULE src/imgcodecs_plugin.cpp)
target_compile_options(facade_imgcodecs PRIVATE ${FACADE_WARNINGS})
target_link_libraries(facade_imgcodecs PRIVATE opencv_core opencv_imgcodecs)
set_target_properties(facade_imgcodecs PROPERTIES LIBRARY_OUTPUT_DIRECTORY $<TARGET_FILE_DIR:facade>)
add_dependencies(facade facade_imgcodecs)

add_library(facade_pcd src/pcd_io.cpp)
add_library(facade::pcd ALIAS facade_pcd)
target_compile_options(facade_pcd PRIVATE ${FACADE_WARNINGS})
target_link_libraries(facade_pcd PUBLIC facade PRIVATE ${PCL_IO_LIBRARIES})
set_target_properties(facade_pcd PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0 POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME pcd)

add_library(facade_evaluation
  src/evaluation.cpp
  src/dataset_evaluation.cpp
  src/evaluation_report.cpp
  src/pcl_baselines.cpp
  src/synthetic_scene.cpp
  src/synthetic_classic_layout.cpp
  src/synthetic_classic_render.cpp
  src/synthetic_camera.cpp
  src/synthetic_street_layout.cpp
  src/synthetic_street_render.cpp
  src/synthetic_street_shading.cpp
)
add_library(facade::evaluation ALIAS facade_evaluation)
target_compile_options(facade_evaluation PRIVATE ${FACADE_WARNINGS})
target_link_libraries(facade_evaluation
  PUBLIC facade
  PRIVATE ${PCL_SEGMENTATION_LIBRARIES} ${PCL_FEATURES_LIBRARIES} Threads::Threads opencv_imgproc opencv_calib3d
          nlohmann_json::nlohmann_json)
set_target_properties(facade_evaluation PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0
  POSITION_INDEPENDENT_CODE ON EXPORT_NAME evaluation)

if(FACADE_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(FACADE_BUILD_TESTS OR FACADE_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FACADE_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

# ---- install + package config: find_package(facade) then link facade::facade ----
install(TARGETS facade_imgcodecs LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS facade facade_pcd facade_evaluation EXPORT facadeTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/facade DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT facadeTargets NAMESPACE facade:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/facade)
configure_package_config_file(cmake/facadeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/facadeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/facade)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/facadeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/facadeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/facadeConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/facade)
