# The viewer page `anima serve` serves (viewer_assets.h): index.html and the script bundle, compiled
# into anima_viewer. The bundle is built by `node viewer/build.mjs` when viewer/node_modules is
# there (scripts/setup.sh installs it); without it the page says how to get it and bundled() is
# false. The check runs at build time, not only at configure time, so that installing the npm
# packages after configuring is picked up by the next build; embed_assets.cmake rebuilds the
# bundle only when a source is newer and rewrites the .cpp only when its content changes.

find_program(ANIMA_NODE node)
set(ANIMA_VIEWER_CPP ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
set(ANIMA_VIEWER_JS ${CMAKE_CURRENT_BINARY_DIR}/viewer.js)
add_custom_target(anima_viewer_assets
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR} -DNODE=${ANIMA_NODE}
          -DBUNDLE=${ANIMA_VIEWER_JS} -DOUT=${ANIMA_VIEWER_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  BYPRODUCTS ${ANIMA_VIEWER_CPP} ${ANIMA_VIEWER_JS}
  COMMENT "Viewer page and bundle"
  VERBATIM)

add_library(anima_viewer STATIC ${ANIMA_VIEWER_CPP})
add_dependencies(anima_viewer anima_viewer_assets)
target_include_directories(anima_viewer PUBLIC ${PROJECT_SOURCE_DIR})
anima_warnings(anima_viewer)
