// encode_vdb IN.vdb OUT.isoz: what `isoz encode IN.vdb -o OUT.isoz` writes.
#include <cstdio>
#include <fstream>

#include "isoz/core/codec/surface_vertices.h"
#include "isoz/input.h"
#include "isoz/input/vertex_placement.h"

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  try {
    const isoz::InputGrid grid = isoz::loadInput(argv[1]);
    const isoz::BuiltOctree built = isoz::buildOctree(grid);
    const std::vector<isoz::Vec3> vertices =
        isoz::placeVertices(grid, built.octree, isoz::surfaceVertices(built.octree), isoz::defaultPlacement(grid));
    const std::vector<std::uint8_t> bytes = isoz::encodeStream(built.octree, built.header, {}, nullptr, &vertices);
    std::ofstream(argv[2], std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    std::printf("%zu bytes\n", bytes.size());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "encode_vdb: %s\n", e.what());
    return 1;
  }
  return 0;
}
