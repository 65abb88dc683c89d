// Writes a generated test mesh as binary PLY: `make_mesh OUT.ply TRIANGLES [--center X Y Z]
// [--radius R] [--bumpy]` (see makeSphereMesh): the 1M and 5M meshes of the benchmark, and the
// far-away sphere of the watertightness check.

#include <cstdio>
#include <cstdlib>
#include <string>

#include "kousen/geometry/sphere_mesh.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: make_mesh OUT.ply TRIANGLES [--center X Y Z] [--radius R] [--bumpy]\n");
    return 2;
  }
  kousen::Vec3 c{0, 0, 0};
  double radius = 1;
  bool bumpy = false;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--center" && i + 3 < argc) {
      for (int k = 0; k < 3; ++k) c[k] = float(std::atof(argv[++i]));
    } else if (a == "--radius" && i + 1 < argc) {
      radius = std::atof(argv[++i]);
    } else if (a == "--bumpy") {
      bumpy = true;
    }
  }
  const auto mesh = kousen::makeSphereMesh(c, radius, size_t(std::atof(argv[2])), bumpy);
  FILE* out = std::fopen(argv[1], "wb");
  if (!out) return std::perror(argv[1]), 1;
  std::fprintf(out,
               "ply\nformat binary_little_endian 1.0\nelement vertex %zu\nproperty float x\n"
               "property float y\nproperty float z\nelement face %zu\n"
               "property list uchar uint vertex_indices\nend_header\n",
               mesh->positions.size(), mesh->triangleCount());
  std::fwrite(mesh->positions.data(), sizeof(kousen::Vec3), mesh->positions.size(), out);
  for (size_t t = 0; t < mesh->indices.size(); t += 3) {
    const unsigned char three = 3;
    std::fwrite(&three, 1, 1, out);
    std::fwrite(&mesh->indices[t], 4, 3, out);
  }
  if (std::fclose(out) != 0) return std::perror(argv[1]), 1;
  std::fprintf(stderr, "make_mesh: %s: %zu triangles\n", argv[1], mesh->triangleCount());
  return 0;
}
