// Writes the stored form of the built-in head (data/head.glb) from the ICT-FaceKit OBJ, with
// the parts and landmarks that model/ict_head.h names. A test checks that the stored file
// still equals what this gives.
#include <cstdio>

#include "facies/core/error.h"
#include "facies/core/io/gltf.h"
#include "facies/model/ict_head.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: bake_builtin_head KIT_DIR OUT.glb\n");
    return 2;
  }
  try {
    const facies::Mesh head = facies::BuildHeadFromKit(argv[1]);
    facies::WriteGltf(head, argv[2]);
    std::printf("wrote %s: %d vertices, %d faces, %zu parts, %zu landmarks\n", argv[2],
                head.NumVertices(), head.NumFaces(), head.parts.size(), head.landmarks.size());
  } catch (const facies::Error& e) {
    std::fprintf(stderr, "bake_builtin_head: %s\n", e.what());
    return 1;
  }
  return 0;
}
