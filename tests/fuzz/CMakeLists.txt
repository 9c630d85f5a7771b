# libFuzzer executables (docs/errors.md, "Fuzzing"): one per body of fuzz_targets.h, each reading one kind of input
# file from arbitrary bytes. Built with -DFACADE_BUILD_FUZZERS=ON under Clang, with ASan + UBSan; .ci/run runs each
# for a fixed time from its seed corpus, corpus/<executable>/. Inputs a fuzzer crashed on, once fixed, go to
# regressions/<executable>/: test_fuzz_inputs runs them and the corpus in the ordinary suite.
add_library(facade_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(facade_fuzz_targets PUBLIC facade facade_pcd)
target_compile_options(facade_fuzz_targets PRIVATE ${FACADE_WARNINGS})
foreach(pair fuzz_image:readImageInput fuzz_pcd:readPcdInput fuzz_model:readModelInput
        fuzz_documents:readDocumentInput)
  string(REPLACE ":" ";" pair ${pair})
  list(GET pair 0 target)
  list(GET pair 1 body)
  add_executable(${target} fuzz_entry.cpp)
  target_compile_definitions(${target} PRIVATE FACADE_FUZZ_TARGET=${body})
  target_link_libraries(${target} PRIVATE facade_fuzz_targets)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_options(${target} PRIVATE ${FACADE_WARNINGS})
endforeach()
