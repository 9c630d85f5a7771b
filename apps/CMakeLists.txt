# One command per file; shared flag parsing and exit-code handling live in app_common.
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)

add_library(facade_app_common STATIC app_common.cpp output_set.cpp frame_list.cpp sequence.cpp)
target_link_libraries(facade_app_common PUBLIC facade Boost::program_options PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(facade_app_common PRIVATE ${FACADE_WARNINGS})
# The shipped classifier models (gray and colour): the installed copies first, then those in this source tree.
target_compile_definitions(facade_app_common PRIVATE
  FACADE_INSTALLED_MODEL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/facade"
  FACADE_SOURCE_MODEL_DIR="${PROJECT_SOURCE_DIR}/data")

set(FACADE_APPS facade_detect facade_planes facade_lift facade_stereo facade_synth facade_train facade_classify facade_convert facade_eval)
set(FACADE_PCD_APPS facade_lift)  # reads PCD files (pcl_io); writing them is in the core
set(FACADE_EVALUATION_APPS facade_synth facade_train facade_convert facade_eval)
foreach(app IN LISTS FACADE_APPS)
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${app}.cpp)
    message(WARNING "apps/${app}.cpp missing: app not built")
    list(REMOVE_ITEM FACADE_APPS ${app})
    continue()
  endif()
  add_executable(${app} ${app}.cpp)
  target_link_libraries(${app} PRIVATE facade_app_common nlohmann_json::nlohmann_json opencv_imgproc)
  # What a robot runs links the core library (PCD writing included); PCD reading, training, conversion and evaluation
  # the rest.
  if(app IN_LIST FACADE_PCD_APPS)
    target_link_libraries(${app} PRIVATE facade_pcd)
  endif()
  if(app IN_LIST FACADE_EVALUATION_APPS)
    target_link_libraries(${app} PRIVATE facade_evaluation)
  endif()
  target_compile_options(${app} PRIVATE ${FACADE_WARNINGS})
  # Apps land at the top of the build tree so the README's commands are short.
  set_target_properties(${app} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endforeach()
install(TARGETS ${FACADE_APPS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(model bma_default.yml bma_default_color.yml)
  if(EXISTS ${PROJECT_SOURCE_DIR}/data/${model})
    install(FILES ${PROJECT_SOURCE_DIR}/data/${model} DESTINATION ${CMAKE_INSTALL_DATADIR}/facade)
  endif()
endforeach()
