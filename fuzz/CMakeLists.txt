# libFuzzer targets (clang only; -DANIMA_FUZZ=ON). The ASan/UBSan flags come from ANIMA_SANITIZE.
# Each target gets a CTest test fuzz/<name> that runs for ANIMA_FUZZ_SECONDS on a seed corpus
# copied into the build tree (so new inputs found by a run never land in the source tree).
#
# Add a reader's target with one line:  anima_fuzz_target(fml fuzz_fml.cpp fml)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ANIMA_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# anima_fuzz_target(name source seed_dir [libraries...])
#   name      test and executable suffix: fuzz_<name>, CTest fuzz/<name>
#   source    file in fuzz/
#   seed_dir  folder under tests/data/conformance whose files seed the corpus, or a list of globs
#             relative to tests/data (e.g. "assets/*.glb;fuzz/gltf/*") for other inputs
function(anima_fuzz_target name source seed_dir)
  set(target fuzz_${name})
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${source})
  set(libs ${ARGN})
  if(NOT libs)
    set(libs anima_markup)
  endif()
  target_link_libraries(${target} PRIVATE ${libs})
  # Coverage feedback from the code under test, not only from the harness.
  foreach(lib ${libs})
    if(TARGET ${lib})
      get_target_property(type ${lib} TYPE)
      if(type STREQUAL "STATIC_LIBRARY")
        target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
      endif()
    endif()
  endforeach()
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  anima_warnings(${target})

  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  if(seed_dir MATCHES "[*]")
    list(TRANSFORM seed_dir PREPEND ${PROJECT_SOURCE_DIR}/tests/data/)
    file(GLOB seeds ${seed_dir})
  else()
    file(GLOB_RECURSE seeds ${PROJECT_SOURCE_DIR}/tests/data/conformance/${seed_dir}/*.xml
                            ${PROJECT_SOURCE_DIR}/tests/data/conformance/${seed_dir}/*.bml
                            ${PROJECT_SOURCE_DIR}/tests/data/conformance/${seed_dir}/*.fml
                            ${PROJECT_SOURCE_DIR}/tests/data/conformance/${seed_dir}/*.vhml
                            ${PROJECT_SOURCE_DIR}/tests/data/conformance/${seed_dir}/*.mpml)
  endif()
  file(MAKE_DIRECTORY ${corpus})
  set(n 0)
  foreach(seed ${seeds})
    math(EXPR n "${n} + 1")
    get_filename_component(base ${seed} NAME)
    configure_file(${seed} ${corpus}/seed-${n}-${base} COPYONLY)
  endforeach()

  if(ANIMA_TESTS)
    add_test(NAME fuzz/${name}
             COMMAND ${target} -max_total_time=${ANIMA_FUZZ_SECONDS} -timeout=1 -rss_limit_mb=2048
                     -print_final_stats=1 ${corpus})
    set_tests_properties(fuzz/${name} PROPERTIES TIMEOUT 0 LABELS fuzz)
  endif()
endfunction()

anima_fuzz_target(bml fuzz_bml.cpp bml anima_realizer anima_scheduler anima_markup)
anima_fuzz_target(fml fuzz_fml.cpp fml anima_markup)
anima_fuzz_target(vhml fuzz_vhml.cpp vhml anima_markup)
anima_fuzz_target(mpml fuzz_mpml.cpp mpml anima_markup)
anima_fuzz_target(gltf fuzz_gltf.cpp "assets/*.glb;fuzz/gltf/*.gltf;fuzz/gltf/*.glb" anima_character)
# The whole of `anima realize` (read, plan, realize on the default character, timeline JSON),
# seeded with the BML conformance files; capped at 20 s of clock at 10 fps per input.
anima_fuzz_target(realize fuzz_realize.cpp bml anima_realizer anima_scheduler anima_markup anima_character anima_body anima_face)
