find_package(GTest REQUIRED)

# Real frames for the `data` tests; they skip with a message when the folder is absent.
set(FACADE_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder holding kitti2015/ and karlsruhe-urban/")

add_library(facade_test_support STATIC test_support.cpp)
target_link_libraries(facade_test_support PUBLIC facade facade_pcd facade_evaluation GTest::gtest)
target_compile_definitions(facade_test_support PUBLIC
  FACADE_SHARED_DATA_DIR="${FACADE_SHARED_DATA_DIR}"
  FACADE_BINARY_DIR="${PROJECT_BINARY_DIR}"
  FACADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# facade_add_test(<name> LABELS <labels...> [LIBS <libs...>] [SOURCES <more .cpp>]): tests/<name>.cpp → one binary.
function(facade_add_test name)
  cmake_parse_arguments(T "" "" "LABELS;LIBS;SOURCES" ${ARGN})
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    message(WARNING "tests/${name}.cpp missing: test not built")
    return()
  endif()
  add_executable(${name} ${name}.cpp ${T_SOURCES})
  target_link_libraries(${name} PRIVATE facade_test_support GTest::gtest_main ${T_LIBS})
  target_compile_options(${name} PRIVATE ${FACADE_WARNINGS})
  # One ctest entry per binary: each process start loads PCL's ~200 shared libraries (≈0.4 s), too much per case.
  add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
endfunction()

if(FACADE_BUILD_TESTS)
  facade_add_test(test_plane LABELS unit)
  facade_add_test(test_plane_fit LABELS unit)
  facade_add_test(test_ground_plane LABELS unit)
  facade_add_test(test_io LABELS unit LIBS opencv_imgcodecs ${PCL_IO_LIBRARIES} nlohmann_json::nlohmann_json)
  facade_add_test(test_image_codec LABELS unit LIBS opencv_imgcodecs PNG::PNG)
  facade_add_test(test_uvd_cloud LABELS unit)
  facade_add_test(test_stereo LABELS unit)
  facade_add_test(test_calibration LABELS unit LIBS opencv_calib3d opencv_imgproc)
  facade_add_test(test_valid_point_sampler LABELS unit)
  facade_add_test(test_window_normal_estimation LABELS unit)
  facade_add_test(test_sac_model_normal_weighted_plane LABELS unit)
  facade_add_test(test_plane_candidates LABELS unit)
  # The candidates' split / merge / strip geometry and their records are private to the library: these tests include
  # their headers.
  facade_add_test(test_candidate_geometry LABELS unit)
  facade_add_test(test_candidate_set LABELS unit)
  facade_add_test(test_candidate_refit LABELS unit)
  facade_add_test(test_aggregation LABELS unit)
  facade_add_test(test_bma_features LABELS unit)
  facade_add_test(test_bma_classifier LABELS unit LIBS opencv_ml opencv_imgproc)
  # The stump trainer is private to the library: this test includes its header.
  facade_add_test(test_real_adaboost LABELS unit)
  if(TARGET test_real_adaboost)
    target_include_directories(test_real_adaboost PRIVATE ${PROJECT_SOURCE_DIR}/src)
  endif()
  # The stacked columns (the image score and its context) are private to the library: this test includes their header.
  facade_add_test(test_bma_stacked_columns LABELS unit)
  if(TARGET test_bma_stacked_columns)
    target_include_directories(test_bma_stacked_columns PRIVATE ${PROJECT_SOURCE_DIR}/src)
  endif()
  facade_add_test(test_evaluation LABELS unit)
  facade_add_test(test_dataset LABELS unit)
  facade_add_test(test_dataset_evaluation LABELS unit LIBS nlohmann_json::nlohmann_json)
  facade_add_test(test_pcl_baselines LABELS unit)
  # Boost.Graph's max-flow (header-only; find_package(PCL) has found Boost) is the reference solver: tests/boost_max_flow.h.
  facade_add_test(test_graph_cut_mrf LABELS unit LIBS Boost::headers)
  # GraphCutMrf's energy, quantiser and expansion graph are private to the library: this test includes their headers.
  facade_add_test(test_mrf_parts LABELS unit)
  facade_add_test(test_facade_tracker LABELS unit)
  # The fuzz seeds and the inputs the fuzzers once crashed on, through the fuzz targets' bodies (tests/fuzz).
  facade_add_test(test_fuzz_inputs LABELS unit SOURCES fuzz/fuzz_targets.cpp)
  if(TARGET test_fuzz_inputs)
    target_include_directories(test_fuzz_inputs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  facade_add_test(test_overlay LABELS unit)
  facade_add_test(test_facade_labeler LABELS unit)
  facade_add_test(test_facade_segmenter LABELS unit)
  # The coarser lattice of the MRF stages is private to the library: this test includes its header.
  facade_add_test(test_segmentation_lattice LABELS unit)
  facade_add_test(test_synthetic_scene LABELS unit)
  # The dispatch between the SSE2 and AVX2 kernels is private to the library: this test includes its header.
  facade_add_test(test_cpu_dispatch LABELS unit)
  if(TARGET test_cpu_dispatch)
    target_include_directories(test_cpu_dispatch PRIVATE ${PROJECT_SOURCE_DIR}/src)
  endif()
  facade_add_test(test_gold_planes LABELS slow)
  facade_add_test(test_facade_detection LABELS slow)
  facade_add_test(test_normal_weight_sweep LABELS slow SOURCES corner_sweep.cpp)
  facade_add_test(test_kitti LABELS data)
  if(FACADE_BUILD_APPS)
    facade_add_test(test_apps LABELS unit LIBS opencv_imgcodecs opencv_imgproc opencv_calib3d nlohmann_json::nlohmann_json)
    if(TARGET test_apps)
      foreach(app facade_planes facade_lift facade_stereo facade_synth facade_detect facade_train facade_classify facade_convert facade_eval)
        if(TARGET ${app})
          add_dependencies(test_apps ${app})
        endif()
      endforeach()
    endif()
    # The apps' heap policy (apps/app_common.h), in the apps' own static library.
    facade_add_test(test_app_heap LABELS unit LIBS facade_app_common)
    if(TARGET test_app_heap)
      target_include_directories(test_app_heap PRIVATE ${PROJECT_SOURCE_DIR}/apps)
    endif()
    # The consumer project builds against an install tree made inside the build folder.
    add_test(NAME package_consumer
      COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}
              -DWORK_DIR=${PROJECT_BINARY_DIR}/package_consumer -P ${CMAKE_CURRENT_SOURCE_DIR}/package_consumer/run.cmake)
    set_tests_properties(package_consumer PROPERTIES LABELS "slow" TIMEOUT 900)
  endif()
endif()

if(FACADE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
