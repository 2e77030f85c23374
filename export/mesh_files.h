// Printable files: STL through assimp, 3MF through lib3mf (assimp 5.2.5's 3MF writer is broken), and
// reading both back. Units on disk are millimetres; meshes in memory are in metres. Every file is
// written to a temporary name and renamed, so a failure leaves nothing half-written.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "export/fin_mesh.h"

namespace finforge {

void write_stl(const std::string& path, const TriangleMesh& mesh, bool ascii);

// One body of a 3MF: a named object with one base material at object level.
struct PrintBody {
  std::string name;           // "fin1 blade"
  TriangleMesh mesh;          // placed on the tray, m
  std::string material_name;  // the base material it is made of (a database code)
  // "": a build item of its own. Otherwise the part it belongs to: the bodies of one part become one
  // components object (one build item), so a slicer places them as one multi-material part.
  std::string part;
};

struct PrintMaterial {
  std::string name;                     // database code, e.g. "FLX9885-DM"
  std::array<double, 3> display_rgb{};  // 0..1
};

struct PrintJob {
  std::vector<PrintMaterial> materials;
  std::vector<PrintBody> bodies;
  std::map<std::string, std::string> metadata;  // "Title", "Application", "Description", ...
};

void write_3mf(const std::string& path, const PrintJob& job);

// The whole file back, through assimp: every facet (vertices joined).
TriangleMesh read_stl(const std::string& path);

struct ReadObject {
  std::string name;
  TriangleMesh mesh;
  std::string material_name;  // object-level base material ("" if none)
  std::array<std::uint8_t, 4> display_rgba{};
  bool lib3mf_manifold_and_oriented = false;
};

struct ReadThreeMf {
  int unit = -1;  // lib3mf's unit code; 1 = millimetre
  std::vector<ReadObject> objects;
  std::vector<std::string> material_names;
  std::map<std::string, std::string> metadata;
  int build_items = 0;
  // Components objects: the part's name and the names of its mesh objects, in order.
  std::vector<std::pair<std::string, std::vector<std::string>>> parts;
};

ReadThreeMf read_3mf(const std::string& path);

}  // namespace finforge
