// Writes a small seed corpus of valid .gtn files for the fuzzer (into the directory given).
#include "../test/TestMeshes.h"
#include "gatun/Gatun.h"

#include <cstdio>
#include <string>

using namespace gatun;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIR\n", argv[0]);
    return 2;
  }
  std::vector<Mesh> meshes;
  meshes.push_back(testing::latticeMesh(3, 3, 2, false));
  meshes.push_back(testing::latticeMesh(2, 3, 2, true));
  meshes.push_back(testing::singleTet());
  meshes.push_back(testing::emptyMesh());
  Mesh withArrays = testing::latticeMesh(3, 2, 2, false);
  testing::addAllArrayKinds(withArrays);
  meshes.push_back(withArrays);
  int n = 0;
  for (const Mesh& m : meshes)
    for (int variant = 0; variant < 4; ++variant) {
      // Order kept or not, one piece (version 1) or three (version 2).
      const bool keep = variant % 2 == 0;
      std::vector<uint8_t> bytes;
      EncoderOptions o;
      o.keepOriginalOrder = keep;
      o.pieces = variant < 2 ? 1 : 3;
      if (!encode(m, o, bytes).isOk()) return 1;
      std::string path = std::string(argv[1]) + "/seed" + std::to_string(n++) + ".gtn";
      if (!writeFile(path, bytes).isOk()) return 1;
    }
  return 0;
}
