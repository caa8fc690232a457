# Fuzz targets (libFuzzer) and their replay tests. docs/FUZZING.md tells how
# to run them; tools/ci/fuzz.sh runs them all.
#
# A target is one source file NAME_fuzz.cpp defining LLVMFuzzerTestOneInput,
# its seed inputs in corpus/NAME/ and the inputs of fixed findings in
# regressions/NAME/, registered with one line at the end of this file:
#
#     rbpf_add_fuzz_target(NAME LIBS...)
#
# With RBPF_FUZZ=ON (clang, `cmake --preset fuzz`) that builds NAME_fuzz, a
# libFuzzer binary (-fsanitize=fuzzer,address,undefined); the libraries it
# links are compiled with coverage instrumentation and the same sanitizers.
# With RBPF_BUILD_TESTS (the ordinary build, any compiler, the cross builds)
# it builds NAME_fuzz_replay, the same source with replay_main.cpp, and the
# ctest test fuzz_replay_NAME (label "fuzz") that feeds it every file of
# corpus/NAME/ and regressions/NAME/.

set(RBPF_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
if(RBPF_BUILD_TESTS)
  # The replay driver, compiled once for every NAME_fuzz_replay.
  add_library(rbpf_fuzz_replay_main OBJECT replay_main.cpp)
endif()

if(RBPF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RBPF_FUZZ=ON needs clang (libFuzzer): cmake --preset fuzz, "
                        "or -DCMAKE_CXX_COMPILER=clang++ (compiler here: ${CMAKE_CXX_COMPILER_ID})")
  endif()
  set(RBPF_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined
                         -fno-omit-frame-pointer -g)
  # `cmake --build --preset fuzz` builds this target: every NAME_fuzz.
  add_custom_target(rbpf_fuzz_all)
endif()

# Compiles a library of this project for fuzzing (coverage + sanitizers), once.
function(rbpf_fuzz_instrument lib)
  if(NOT TARGET ${lib})
    return()
  endif()
  get_target_property(type ${lib} TYPE)
  get_target_property(imported ${lib} IMPORTED)
  get_target_property(done ${lib} RBPF_FUZZ_INSTRUMENTED)
  if(imported OR done OR NOT type MATCHES "STATIC_LIBRARY|OBJECT_LIBRARY")
    return()
  endif()
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link ${RBPF_FUZZ_SANITIZE})
  target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
  set_target_properties(${lib} PROPERTIES RBPF_FUZZ_INSTRUMENTED ON)
  # Its own project libraries too (rbpf_app_support -> rbpf_core).
  get_target_property(deps ${lib} LINK_LIBRARIES)
  foreach(dep IN LISTS deps)
    if(dep MATCHES "^rbpf_")
      rbpf_fuzz_instrument(${dep})
    endif()
  endforeach()
endfunction()

function(rbpf_add_fuzz_target name)
  set(libs ${ARGN})
  set(source ${RBPF_FUZZ_DIR}/${name}_fuzz.cpp)
  if(RBPF_FUZZ)
    add_executable(${name}_fuzz ${source})
    target_include_directories(${name}_fuzz PRIVATE ${RBPF_FUZZ_DIR})
    target_compile_options(${name}_fuzz PRIVATE -fsanitize=fuzzer ${RBPF_FUZZ_SANITIZE})
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name}_fuzz PRIVATE ${libs})
    foreach(lib IN LISTS libs)
      rbpf_fuzz_instrument(${lib})
    endforeach()
    add_dependencies(rbpf_fuzz_all ${name}_fuzz)
  endif()
  if(RBPF_BUILD_TESTS)
    add_executable(${name}_fuzz_replay ${source} $<TARGET_OBJECTS:rbpf_fuzz_replay_main>)
    target_include_directories(${name}_fuzz_replay PRIVATE ${RBPF_FUZZ_DIR})
    target_link_libraries(${name}_fuzz_replay PRIVATE ${libs})
    add_test(NAME fuzz_replay_${name}
             COMMAND ${name}_fuzz_replay ${RBPF_FUZZ_DIR}/corpus/${name} ${RBPF_FUZZ_DIR}/regressions/${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz)
  endif()
endfunction()

# --- targets: one line each ---------------------------------------------------
rbpf_add_fuzz_target(carmen_line rbpf_io)
rbpf_add_fuzz_target(carmen_reader rbpf_io ZLIB::ZLIB)
rbpf_add_fuzz_target(config_json rbpf_app_support)
rbpf_add_fuzz_target(config_set rbpf_app_support)
rbpf_add_fuzz_target(byte_size rbpf_app_support)
rbpf_add_fuzz_target(board_profile rbpf_app_support)
rbpf_add_fuzz_target(lcm_input rbpf_lcm)
