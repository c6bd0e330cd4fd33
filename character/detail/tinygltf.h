#pragma once
// Private: the one place tinygltf's header is included. The Debian library is built with its
// defaults (STB image and image-write on, nlohmann JSON), so no TINYGLTF_* define is set here;
// TINYGLTF_IMPLEMENTATION lives in libtinygltf.so.

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wall"
#pragma GCC diagnostic ignored "-Wextra"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wshadow"
#include <tiny_gltf.h>
#pragma GCC diagnostic pop
