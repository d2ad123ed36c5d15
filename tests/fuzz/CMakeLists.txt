# Fuzz harnesses, one per reader (fuzz_<name>.cpp).
#  - KINTRAJ_BUILD_FUZZERS (clang, `--preset fuzz`): one libFuzzer binary each,
#    fuzz_<name>, built with -fsanitize=fuzzer,address,undefined; scripts/ci-reliability.sh
#    runs them for a bounded time on corpus/<name>/.
#  - KINTRAJ_BUILD_TESTS (any compiler): kintraj_fuzz_replay runs every harness on its
#    seed corpus, so the seeds and the saved regression inputs are checked on every build.
set(KINTRAJ_FUZZ_HARNESSES frame_pair pfm flo camera trajectory_csv manifest sequence msrc12_csv
                           msrc12_tagstream msrc12_convert descriptor_cache)

if(KINTRAJ_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "KINTRAJ_BUILD_FUZZERS needs clang (libFuzzer); use `cmake --preset fuzz`")
  endif()
  foreach(name IN LISTS KINTRAJ_FUZZ_HARNESSES)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE kintraj::kintraj)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
                                                -fno-omit-frame-pointer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  endforeach()
endif()

if(KINTRAJ_BUILD_TESTS)
  set(_replay_srcs replay_main.cpp)
  foreach(name IN LISTS KINTRAJ_FUZZ_HARNESSES)
    list(APPEND _replay_srcs fuzz_${name}.cpp)
    # Renamed only in the replay binary (the fuzz_<name> binaries keep libFuzzer's names).
    set_property(SOURCE fuzz_${name}.cpp APPEND PROPERTY COMPILE_DEFINITIONS
      "$<$<STREQUAL:$<TARGET_PROPERTY:NAME>,kintraj_fuzz_replay>:LLVMFuzzerTestOneInput=kintraj_fuzz_one_${name};LLVMFuzzerInitialize=kintraj_fuzz_init_${name}>")
  endforeach()
  add_executable(kintraj_fuzz_replay ${_replay_srcs})
  target_link_libraries(kintraj_fuzz_replay PRIVATE kintraj::kintraj)
  foreach(name IN LISTS KINTRAJ_FUZZ_HARNESSES)
    add_test(NAME fuzz.replay_${name}
             COMMAND kintraj_fuzz_replay ${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz.replay_${name} PROPERTIES TIMEOUT 120 LABELS fuzz
                         ENVIRONMENT "KINTRAJ_FUZZ_TMP=${CMAKE_CURRENT_BINARY_DIR}")
  endforeach()
endif()
