# libFuzzer target (clang only): configure with -DTRITOQUAD_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++.
# The module and the target are built with AddressSanitizer and UndefinedBehaviorSanitizer.
add_executable(tritoquad_fuzz TriToQuadFuzz.cxx)
target_link_libraries(tritoquad_fuzz PRIVATE TriToQuad::Filters VTK::CommonCore
  VTK::CommonDataModel VTK::CommonExecutionModel)
target_include_directories(tritoquad_fuzz PRIVATE "${PROJECT_SOURCE_DIR}/Filters")
target_compile_options(tritoquad_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(tritoquad_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

# A short run on a copy of the seed corpus is part of the tests (a long run: see the README).
add_test(NAME FuzzShortRun
  COMMAND "${CMAKE_COMMAND}" -E env UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
    ASAN_OPTIONS=detect_leaks=0
    "$<TARGET_FILE:tritoquad_fuzz>" -max_total_time=30 -timeout=10
    "${CMAKE_CURRENT_BINARY_DIR}/corpus" "${CMAKE_CURRENT_SOURCE_DIR}/corpus")
set_tests_properties(FuzzShortRun PROPERTIES LABELS "fuzz" TIMEOUT 300)
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/corpus")
