// libFuzzer: arbitrary bytes as a mesh file of each format through OpenMesh's readers and the polygon importer.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "genusmap/io/read_polygons.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* extensions[] = {".off", ".obj", ".ply", ".stl"};
  const std::string path =
      "/tmp/genusmap-fuzz-" + std::to_string(getpid()) + extensions[data[0] % 4];
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    genusmap::read_polygons(path);
  } catch (const std::invalid_argument&) {
  }
  std::remove(path.c_str());
  return 0;
}
