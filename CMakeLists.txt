cmake_minimum_required(VERSION 3.25)
project(anima VERSION 0.1.0 LANGUAGES CXX)

# Anima: a behaviour-markup interpreter and character realizer. See README.md and docs/.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The module libraries also go into the shared libanima (the embedding API).
if(NOT DEFINED CMAKE_POSITION_INDEPENDENT_CODE)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()
# Position-independent code may still inline and call directly within the library: nothing relies
# on interposing its functions.
add_compile_options(-fno-semantic-interposition)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ANIMA_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(ANIMA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ANIMA_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(ANIMA_BENCH "Build anima-bench (Google Benchmark)" ON)
option(ANIMA_TESTS "Build the doctest suites" ON)
# eSpeak NG is GPL-3.0-or-later: with this on, anima and the test binaries link it and are GPL.
option(ANIMA_ESPEAK "Build the optional eSpeak NG speech backend (--tts espeak; GPL, off by default)" OFF)
set(ANIMA_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under CTest")

find_package(pugixml REQUIRED)
# Debian's libpugixml-dev ships the static library too: linked in, its accessors are direct
# calls rather than calls through the PLT (the reader makes a few hundred per block), and the
# binaries need no libpugixml.so at run time.
if(TARGET pugixml::static)
  set(ANIMA_PUGIXML pugixml::static)
else()
  set(ANIMA_PUGIXML pugixml::pugixml)
endif()
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

# Warnings are per target (ACL's habit), never global: third-party headers stay quiet.
function(anima_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string (GCC bug 105329).
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(ANIMA_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(ANIMA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# One library per module folder; sources are the folder's .cpp files, except those under the
# sub-folders named after EXCLUDE (optional backends with a target of their own).
function(anima_module name dir)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "EXCLUDE")
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  foreach(sub IN LISTS arg_EXCLUDE)
    list(FILTER sources EXCLUDE REGEX "^${CMAKE_CURRENT_SOURCE_DIR}/${dir}/${sub}/")
  endforeach()
  if(sources)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    anima_warnings(${name})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
endfunction()

# Links a module; while a module folder has no sources yet its target is INTERFACE.
function(anima_link name)
  get_target_property(type ${name} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    list(REMOVE_ITEM ARGN PUBLIC PRIVATE)
    target_link_libraries(${name} INTERFACE ${ARGN})
  else()
    target_link_libraries(${name} ${ARGN})
  endif()
endfunction()

anima_module(anima_body body)
anima_link(anima_body PUBLIC glm::glm)

anima_module(anima_face face)
anima_link(anima_face PUBLIC glm::glm)

anima_module(anima_markup markup)
anima_link(anima_markup PRIVATE ${ANIMA_PUGIXML})

anima_module(anima_scheduler scheduler)
anima_link(anima_scheduler PUBLIC anima_markup)

# Character I/O: glTF in and out; tinygltf stays inside this target.
anima_module(anima_character character)
anima_link(anima_character PUBLIC anima_body anima_face PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)

anima_module(anima_realizer realizer)
anima_link(anima_realizer PUBLIC anima_scheduler anima_body anima_face anima_character
                      PRIVATE nlohmann_json::nlohmann_json)
# The built-in gesture lexicon, a data file compiled in (realizer/behaviors/gesture_lexicon.h).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/realizer/data/gestures.json ANIMA_GESTURES_JSON)
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/realizer/data/gestures_data.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/gestures_data.cpp @ONLY)
target_sources(anima_realizer PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated/gestures_data.cpp)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/realizer/data/gestures.json)

# Audio files, resampling, mixing and live output; OpenAL stays inside this target.
find_package(OpenAL REQUIRED)
anima_module(anima_audio audio)
anima_link(anima_audio PRIVATE OpenAL::OpenAL)

# Speech synthesis (Flite, BSD-like: speech/NOTICE) and prerecorded speech; libflite stays inside.
find_path(ANIMA_FLITE_INCLUDE_DIR flite/flite.h REQUIRED)
set(ANIMA_FLITE_LIBRARIES)
foreach(lib flite_cmu_us_kal flite_cmu_us_kal16 flite_cmu_us_awb flite_cmu_us_rms flite_cmu_us_slt
            flite_usenglish flite_cmulex flite)
  find_library(ANIMA_LIB_${lib} ${lib} REQUIRED)
  list(APPEND ANIMA_FLITE_LIBRARIES ${ANIMA_LIB_${lib}})
endforeach()
anima_module(anima_speech speech EXCLUDE espeak)
anima_link(anima_speech PUBLIC anima_scheduler anima_markup anima_face anima_audio PRIVATE ${ANIMA_FLITE_LIBRARIES})
target_include_directories(anima_speech SYSTEM PRIVATE ${ANIMA_FLITE_INCLUDE_DIR})
target_link_libraries(anima_speech PRIVATE nlohmann_json::nlohmann_json)
# The realizer plays and lip-syncs what the voice says.
target_link_libraries(anima_realizer PUBLIC anima_speech)

# The embedding API (include/anima/anima.h): a module the CLI links, and the installed shared
# library anima::anima, which exports nothing but that header's symbols.
anima_module(anima_api api)
target_include_directories(anima_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
anima_link(anima_api PUBLIC anima_realizer)
target_compile_definitions(anima_api PRIVATE ANIMA_VERSION="${PROJECT_VERSION}")

add_library(anima_shared SHARED ${CMAKE_CURRENT_SOURCE_DIR}/api/realizer.cpp)
add_library(anima::anima ALIAS anima_shared)
set_target_properties(anima_shared PROPERTIES OUTPUT_NAME anima EXPORT_NAME anima
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(anima_shared PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(anima_shared PRIVATE ANIMA_VERSION="${PROJECT_VERSION}")
target_link_libraries(anima_shared PRIVATE anima_realizer)
# The modules' own symbols stay inside.
target_link_options(anima_shared PRIVATE -Wl,--exclude-libs,ALL)
anima_warnings(anima_shared)

# The viewer page `anima serve` serves: index.html and its bundled script (viewer/CMakeLists.txt).
add_subdirectory(viewer)

# The optional eSpeak NG backend (speech/espeak/, never in the default build: GPL).
if(ANIMA_ESPEAK)
  find_path(ANIMA_ESPEAK_INCLUDE_DIR espeak-ng/speak_lib.h REQUIRED)
  find_library(ANIMA_LIB_espeak espeak-ng REQUIRED)
  file(GLOB espeak_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/speech/espeak/*.cpp)
  add_library(anima_speech_espeak STATIC ${espeak_sources})
  target_link_libraries(anima_speech_espeak PUBLIC anima_speech PRIVATE ${ANIMA_LIB_espeak})
  target_include_directories(anima_speech_espeak SYSTEM PRIVATE ${ANIMA_ESPEAK_INCLUDE_DIR})
  anima_warnings(anima_speech_espeak)
endif()

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(anima ${cli_sources})
target_link_libraries(anima PRIVATE anima_api anima_realizer nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(anima PRIVATE ANIMA_VERSION="${PROJECT_VERSION}")
if(ANIMA_ESPEAK)
  target_link_libraries(anima PRIVATE anima_speech_espeak)
  target_compile_definitions(anima PRIVATE ANIMA_HAVE_ESPEAK=1)
endif()
anima_warnings(anima)

# `anima serve` (docs/SERVER.md) on the embedding API; Boost.Beast and Asio (headers only, Debian's
# libboost-dev) stay inside this target. The viewer page is served when its target exists.
find_package(Boost 1.74 REQUIRED CONFIG)
find_package(Threads REQUIRED)
anima_module(anima_server server)
target_link_libraries(anima_server PUBLIC anima_api PRIVATE anima_realizer anima_character Boost::headers Threads::Threads
                                           nlohmann_json::nlohmann_json $<TARGET_NAME_IF_EXISTS:anima_viewer>)
target_compile_definitions(anima_server PRIVATE $<$<TARGET_EXISTS:anima_viewer>:ANIMA_HAVE_VIEWER>
                                                BOOST_ASIO_NO_DEPRECATED BOOST_BEAST_USE_STD_STRING_VIEW)
target_link_libraries(anima PRIVATE anima_server)

if(ANIMA_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(anima-bench ${bench_sources} ${CMAKE_CURRENT_SOURCE_DIR}/bench/main/bench_main.cpp
                           ${CMAKE_CURRENT_SOURCE_DIR}/bench/loop/dom_walk.cpp)
  target_link_libraries(anima-bench PRIVATE anima_realizer ${ANIMA_PUGIXML} benchmark::benchmark)
  target_link_libraries(anima-bench PRIVATE anima_speech anima_api)  # bench/speech_bench.cpp, bench/live_bench.cpp
  anima_warnings(anima-bench)
  # Instruction counts under callgrind (scripts/instruction_counts.sh).
  add_executable(anima-bench-loop ${CMAKE_CURRENT_SOURCE_DIR}/bench/loop/loop_main.cpp
                                ${CMAKE_CURRENT_SOURCE_DIR}/bench/loop/dom_walk.cpp)
  target_link_libraries(anima-bench-loop PRIVATE anima_scheduler anima_markup ${ANIMA_PUGIXML})
  anima_warnings(anima-bench-loop)
endif()

# `cmake --install`: the CLI, libanima, its header and a CMake package (find_package(anima)).
include(CMakePackageConfigHelpers)
install(TARGETS anima RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS anima_shared EXPORT animaTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/include/anima/anima.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/anima)
install(EXPORT animaTargets NAMESPACE anima:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/anima)
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/animaConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/animaConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/anima)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/animaConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/animaConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/animaConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/anima)

if(ANIMA_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(ANIMA_FUZZ)
  add_subdirectory(fuzz)
endif()
