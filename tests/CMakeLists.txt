find_package(doctest REQUIRED)
include(doctest)

# One doctest executable per module (tests/<module>/*.cpp); each case is its own CTest test.
function(anima_test_suite module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target anima_tests_${module})
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp ${sources})
  target_link_libraries(${target} PRIVATE ${ARGN} doctest::doctest nlohmann_json::nlohmann_json)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    ANIMA_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    ANIMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ANIMA_BINARY_DIR="${PROJECT_BINARY_DIR}"
    ANIMA_CLI="$<TARGET_FILE:anima>")
  add_dependencies(${target} anima)
  anima_warnings(${target})
  doctest_discover_tests(${target} TEST_PREFIX "${module}/" WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
endfunction()

anima_test_suite(body anima_body)
anima_test_suite(face anima_face)
anima_test_suite(markup anima_markup)
anima_test_suite(scheduler anima_scheduler)
anima_test_suite(character anima_character)
anima_test_suite(realizer anima_realizer)
anima_test_suite(cli anima_realizer)
anima_test_suite(audio anima_audio)
anima_test_suite(speech anima_speech anima_audio)
anima_test_suite(api anima_api)

# examples/embed built against the installed tree (find_package(anima)). Not under the
# sanitizers: the installed library would need their runtime in the example too.
if(NOT ANIMA_SANITIZE)
  add_test(NAME embed/installed_package
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/embed/embed_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
endif()

anima_test_suite(viewer anima_viewer)

# The viewer in Debian's headless chromium against `anima serve` (tests/js/viewer/viewer_test.mjs).
# It skips (status 77) with a message when /usr/bin/chromium or the npm packages are missing.
# Serial: software GL on a shared machine is slow enough without other tests beside it. Not in
# sanitizer builds, which would time the browser rather than check the server.
find_program(ANIMA_NODE node)
if(ANIMA_NODE AND NOT ANIMA_SANITIZE)
  add_test(NAME viewer/browser
           COMMAND ${ANIMA_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/js/viewer/viewer_test.mjs
                   --anima $<TARGET_FILE:anima> --out ${PROJECT_BINARY_DIR}/viewer_test)
  set_tests_properties(viewer/browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 400 RUN_SERIAL TRUE)
endif()

# `anima serve`: protocol, fault and stdio tests against the built CLI (Beast clients).
anima_test_suite(server anima_server Boost::headers Threads::Threads)
if(TARGET anima_tests_server)
  target_compile_definitions(anima_tests_server PRIVATE BOOST_BEAST_USE_STD_STRING_VIEW)
  if(ANIMA_SANITIZE)
    target_compile_definitions(anima_tests_server PRIVATE ANIMA_SANITIZED)
  endif()
endif()

# The load measurement of issue 13 (and the benchmark client of docs/BENCHMARKS.md): 100 clients
# for a bounded time. `anima-serve-load --anima build/anima --seconds 30` is the full run.
add_executable(anima-serve-load ${CMAKE_CURRENT_SOURCE_DIR}/server/load/serve_load.cpp)
target_include_directories(anima-serve-load PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(anima-serve-load PRIVATE Boost::headers Threads::Threads nlohmann_json::nlohmann_json)
target_compile_definitions(anima-serve-load PRIVATE BOOST_BEAST_USE_STD_STRING_VIEW)
anima_warnings(anima-serve-load)
add_dependencies(anima-serve-load anima)
# Under the sanitizers it is a crash test only: their allocator does not give memory back.
set(anima_load_args --clients 100 --seconds 10)
if(ANIMA_SANITIZE)
  list(APPEND anima_load_args --no-memory-check)
endif()
add_test(NAME server/load COMMAND anima-serve-load --anima $<TARGET_FILE:anima> ${anima_load_args})
set_tests_properties(server/load PROPERTIES LABELS load TIMEOUT 60 RUN_SERIAL TRUE)

# Only with -DANIMA_ESPEAK=ON (tests/espeak: the GPL backend).
if(ANIMA_ESPEAK)
  anima_test_suite(espeak anima_speech_espeak anima_audio)
endif()
