#include "export/mesh_files.h"

#include <Model/COM/NMR_DLLInterfaces.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <unistd.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "core/files.h"
#include "core/uuid.h"

namespace finforge {
namespace {

constexpr double kMmPerM = 1000.0;

// ---- STL through assimp ----

std::unique_ptr<aiScene> scene_of(const TriangleMesh& mesh) {
  auto scene = std::make_unique<aiScene>();
  // Without this flag assimp 5.2.5 treats the mesh as "verbose" and writes wrong facet normals.
  scene->mFlags |= AI_SCENE_FLAGS_NON_VERBOSE_FORMAT;
  scene->mRootNode = new aiNode("fin");
  scene->mRootNode->mNumMeshes = 1;
  scene->mRootNode->mMeshes = new unsigned[1]{0};
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial* [1] { new aiMaterial() };
  scene->mNumMeshes = 1;
  scene->mMeshes = new aiMesh* [1] { new aiMesh() };
  aiMesh& m = *scene->mMeshes[0];
  m.mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  m.mMaterialIndex = 0;
  m.mNumVertices = static_cast<unsigned>(mesh.vertices.size());
  m.mVertices = new aiVector3D[m.mNumVertices];
  for (unsigned i = 0; i < m.mNumVertices; ++i)
    m.mVertices[i] = aiVector3D(static_cast<ai_real>(mesh.vertices[i][0] * kMmPerM),
                                static_cast<ai_real>(mesh.vertices[i][1] * kMmPerM),
                                static_cast<ai_real>(mesh.vertices[i][2] * kMmPerM));
  m.mNumFaces = static_cast<unsigned>(mesh.triangles.size());
  m.mFaces = new aiFace[m.mNumFaces];
  for (unsigned i = 0; i < m.mNumFaces; ++i) {
    m.mFaces[i].mNumIndices = 3;
    m.mFaces[i].mIndices = new unsigned[3]{mesh.triangles[i][0], mesh.triangles[i][1], mesh.triangles[i][2]};
  }
  return scene;
}

// ---- 3MF through lib3mf's C interface ----

using namespace NMR;

// Owns one lib3mf handle.
struct Handle {
  PLib3MFBase* p = nullptr;
  Handle() = default;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : p(other.p) { other.p = nullptr; }
  ~Handle() {
    if (p != nullptr) lib3mf_release(p);
  }
};

void check(LIB3MFRESULT result, const char* what, PLib3MFBase* instance = nullptr) {
  if (result == LIB3MF_OK) return;
  std::string message = std::string("3mf: ") + what + " failed";
  DWORD code = 0;
  LPCSTR text = nullptr;
  if (instance != nullptr && lib3mf_getlasterror(instance, &code, &text) == LIB3MF_OK && text != nullptr)
    message += std::string(": ") + text;
  throw std::runtime_error(message);
}

// lib3mf's string getters: called once for the size, once for the text.
template <typename Get>
std::string read_string(Get get) {
  ULONG needed = 0;
  if (get(nullptr, 0, &needed) != LIB3MF_OK) return "";
  std::string s(needed + 1, '\0');
  if (get(s.data(), needed + 1, &needed) != LIB3MF_OK) return "";
  s.resize(needed);
  return s;
}

}  // namespace

void write_stl(const std::string& path, const TriangleMesh& mesh, bool ascii) {
  const std::unique_ptr<aiScene> scene = scene_of(mesh);
  // Into memory, then the one atomic write (core/files.h): a full disk keeps the earlier file.
  Assimp::Exporter exporter;
  const aiExportDataBlob* blob = exporter.ExportToBlob(scene.get(), ascii ? "stl" : "stlb");
  if (blob == nullptr)
    throw std::runtime_error("stl: writing " + path + " failed: " + exporter.GetErrorString());
  std::string bytes;
  for (const aiExportDataBlob* b = blob; b != nullptr; b = b->next)
    bytes.append(static_cast<const char*>(b->data), b->size);
  write_file_atomically(path, bytes);
}

namespace {

// Each part as a components object over its bodies' mesh objects, with one build item.
void add_parts(PLib3MFBase* model, const std::vector<std::string>& order,
               std::map<std::string, std::vector<Handle>>& objects, const PrintJob& job) {
  const std::string identity = job.metadata.count("Description") ? job.metadata.at("Description") : "";
  for (const std::string& part : order) {
    Handle components;
    check(lib3mf_model_addcomponentsobject(model, &components.p), "adding a part", model);
    check(lib3mf_object_setnameutf8(components.p, part.c_str()), "naming a part", components.p);
    check(lib3mf_object_setuuidutf8(components.p, uuid_v5("part " + part + " " + identity).c_str()),
          "setting a part's UUID", components.p);
    int k = 0;
    for (Handle& object : objects[part]) {
      Handle component;
      check(lib3mf_componentsobject_addcomponent(components.p, object.p, nullptr, &component.p),
            "adding a body to a part", components.p);
      check(
          lib3mf_component_setuuidutf8(
              component.p, uuid_v5("component " + part + " " + std::to_string(k++) + " " + identity).c_str()),
          "setting a component's UUID", component.p);
    }
    Handle item;
    check(lib3mf_model_addbuilditem(model, components.p, nullptr, &item.p), "adding a build item", model);
    check(lib3mf_builditem_setuuidutf8(item.p, uuid_v5("item " + part + " " + identity).c_str()),
          "setting a build item's UUID", item.p);
  }
}

}  // namespace

void write_3mf(const std::string& path, const PrintJob& job) {
  Handle model;
  check(lib3mf_createmodel(&model.p), "creating a model");
  check(lib3mf_model_setunit(model.p, MODELUNIT_MILLIMETER), "setting the unit", model.p);
  Handle group;
  check(lib3mf_model_addbasematerialgroup(model.p, &group.p), "adding the base materials", model.p);
  DWORD group_id = 0;
  check(lib3mf_resource_getresourceid(group.p, &group_id), "reading the material group id", group.p);
  std::map<std::string, DWORD> material_index;
  for (const PrintMaterial& m : job.materials) {
    const auto byte = [](double c) {
      return static_cast<BYTE>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
    };
    const BYTE r = byte(m.display_rgb[0]), g = byte(m.display_rgb[1]), b = byte(m.display_rgb[2]);
    DWORD index = 0;
    check(lib3mf_basematerial_addmaterialutf8(group.p, m.name.c_str(), r, g, b, &index), "adding a material",
          group.p);
    // After adding: the add call leaves alpha at 0 in 1.8.1.
    check(lib3mf_basematerial_setdisplaycolorrgba(group.p, index, r, g, b, 255), "setting a colour", group.p);
    material_index[m.name] = index;
  }
  std::vector<std::string> part_order;
  std::map<std::string, std::vector<Handle>> part_objects;
  for (const PrintBody& body : job.bodies) {
    const auto found = material_index.find(body.material_name);
    if (found == material_index.end())
      throw std::logic_error("3mf: body " + body.name + " names material " + body.material_name +
                             ", not in the job");
    Handle object;
    check(lib3mf_model_addmeshobject(model.p, &object.p), "adding an object", model.p);
    check(lib3mf_object_setnameutf8(object.p, body.name.c_str()), "naming an object", object.p);
    std::vector<MODELMESHVERTEX> vertices(body.mesh.vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i)
      for (int k = 0; k < 3; ++k)
        vertices[i].m_fPosition[k] = static_cast<FLOAT>(body.mesh.vertices[i][k] * kMmPerM);
    std::vector<MODELMESHTRIANGLE> triangles(body.mesh.triangles.size());
    for (std::size_t i = 0; i < triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) triangles[i].m_nIndices[k] = body.mesh.triangles[i][k];
    check(lib3mf_meshobject_setgeometry(object.p, vertices.data(), static_cast<DWORD>(vertices.size()),
                                        triangles.data(), static_cast<DWORD>(triangles.size())),
          "setting an object's mesh", object.p);
    Handle handler;
    check(lib3mf_object_createdefaultpropertyhandler(object.p, &handler.p), "adding an object-level material",
          object.p);
    check(lib3mf_defaultpropertyhandler_setbasematerial(handler.p, group_id, found->second),
          "setting an object-level material", handler.p);
    // UUIDs from the content (UUID v5), not lib3mf's random ones: the same job makes the same bytes.
    const std::string identity = job.metadata.count("Description") ? job.metadata.at("Description") : "";
    check(lib3mf_object_setuuidutf8(object.p, uuid_v5("object " + body.name + " " + identity).c_str()),
          "setting an object's UUID", object.p);
    if (!body.part.empty()) {
      if (std::find(part_order.begin(), part_order.end(), body.part) == part_order.end())
        part_order.push_back(body.part);
      part_objects[body.part].push_back(std::move(object));
      continue;
    }
    Handle item;
    check(lib3mf_model_addbuilditem(model.p, object.p, nullptr, &item.p), "adding a build item", model.p);
    check(lib3mf_builditem_setuuidutf8(item.p, uuid_v5("item " + body.name + " " + identity).c_str()),
          "setting a build item's UUID", item.p);
  }
  add_parts(model.p, part_order, part_objects, job);
  check(lib3mf_model_setbuilduuidutf8(
            model.p,
            uuid_v5("build " + (job.metadata.count("Description") ? job.metadata.at("Description") : ""))
                .c_str()),
        "setting the build's UUID", model.p);
  for (const auto& [key, value] : job.metadata)
    check(lib3mf_model_addmetadatautf8(model.p, key.c_str(), value.c_str()), "adding metadata", model.p);
  Handle writer;
  check(lib3mf_model_querywriter(model.p, "3mf", &writer.p), "making a writer", model.p);
  ULONG64 size = 0;
  check(lib3mf_writer_getstreamsize(writer.p, &size), ("sizing " + path).c_str(), writer.p);
  std::string bytes(static_cast<std::size_t>(size), '\0');
  check(lib3mf_writer_writetobuffer(writer.p, reinterpret_cast<BYTE*>(bytes.data()), size),
        ("writing " + path).c_str(), writer.p);
  write_file_atomically(path, bytes);
}

TriangleMesh read_stl(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  if (scene == nullptr || scene->mNumMeshes == 0)
    throw std::runtime_error("stl: reading " + path + " failed: " + importer.GetErrorString());
  // Welded by exact position: assimp's own joining keeps vertices apart whose facet normals differ.
  TriangleMesh out;
  std::map<std::array<float, 3>, std::uint32_t> index_of;
  for (unsigned k = 0; k < scene->mNumMeshes; ++k) {
    const aiMesh& m = *scene->mMeshes[k];
    std::vector<std::uint32_t> welded(m.mNumVertices);
    for (unsigned i = 0; i < m.mNumVertices; ++i) {
      const aiVector3D& v = m.mVertices[i];
      const auto [at, added] =
          index_of.try_emplace({v.x, v.y, v.z}, static_cast<std::uint32_t>(out.vertices.size()));
      if (added) out.vertices.push_back({v.x / kMmPerM, v.y / kMmPerM, v.z / kMmPerM});
      welded[i] = at->second;
    }
    for (unsigned i = 0; i < m.mNumFaces; ++i) {
      if (m.mFaces[i].mNumIndices != 3) continue;
      const unsigned* f = m.mFaces[i].mIndices;
      out.triangles.push_back({welded[f[0]], welded[f[1]], welded[f[2]]});
    }
  }
  return out;
}

namespace {

using MaterialTable = std::map<std::pair<DWORD, DWORD>, std::pair<std::string, std::array<std::uint8_t, 4>>>;

void read_metadata(PLib3MFBase* model, ReadThreeMf& out) {
  DWORD count = 0;
  check(lib3mf_model_getmetadatacount(model, &count), "counting metadata", model);
  for (DWORD i = 0; i < count; ++i) {
    const std::string key = read_string([&](LPSTR buffer, ULONG size, ULONG* needed) {
      return lib3mf_model_getmetadatakeyutf8(model, i, buffer, size, needed);
    });
    out.metadata[key] = read_string([&](LPSTR buffer, ULONG size, ULONG* needed) {
      return lib3mf_model_getmetadatavalueutf8(model, i, buffer, size, needed);
    });
  }
}

// Every base material: (group id, index) -> name and display colour.
MaterialTable read_materials(PLib3MFBase* model, ReadThreeMf& out) {
  MaterialTable materials;
  Handle groups;
  check(lib3mf_model_getbasematerials(model, &groups.p), "listing materials", model);
  BOOL more = false;
  while (lib3mf_resourceiterator_movenext(groups.p, &more) == LIB3MF_OK && more) {
    Handle group;
    check(lib3mf_resourceiterator_getcurrent(groups.p, &group.p), "reading a material group", groups.p);
    DWORD id = 0, n = 0;
    lib3mf_resource_getresourceid(group.p, &id);
    lib3mf_basematerial_getcount(group.p, &n);
    for (DWORD i = 0; i < n; ++i) {
      const std::string name = read_string([&](LPSTR buffer, ULONG size, ULONG* needed) {
        return lib3mf_basematerial_getnameutf8(group.p, i, buffer, size, needed);
      });
      std::array<std::uint8_t, 4> rgba{};
      lib3mf_basematerial_getdisplaycolor(group.p, i, &rgba[0], &rgba[1], &rgba[2], &rgba[3]);
      materials[{id, i}] = {name, rgba};
      out.material_names.push_back(name);
    }
  }
  return materials;
}

ReadObject read_object(PLib3MFBase* object, const MaterialTable& materials) {
  ReadObject o;
  o.name = read_string([&](LPSTR buffer, ULONG size, ULONG* needed) {
    return lib3mf_object_getnameutf8(object, buffer, size, needed);
  });
  DWORD nv = 0, nt = 0;
  lib3mf_meshobject_getvertexcount(object, &nv);
  lib3mf_meshobject_gettrianglecount(object, &nt);
  std::vector<MODELMESHVERTEX> vertices(nv);
  std::vector<MODELMESHTRIANGLE> triangles(nt);
  if (nv > 0)
    check(lib3mf_meshobject_getvertices(object, vertices.data(), nv, nullptr), "reading vertices", object);
  if (nt > 0)
    check(lib3mf_meshobject_gettriangleindices(object, triangles.data(), nt, nullptr), "reading triangles",
          object);
  for (const auto& v : vertices)
    o.mesh.vertices.push_back(
        {v.m_fPosition[0] / kMmPerM, v.m_fPosition[1] / kMmPerM, v.m_fPosition[2] / kMmPerM});
  for (const auto& t : triangles)
    o.mesh.triangles.push_back({t.m_nIndices[0], t.m_nIndices[1], t.m_nIndices[2]});
  BOOL sound = false;
  lib3mf_meshobject_ismanifoldandoriented(object, &sound);
  o.lib3mf_manifold_and_oriented = sound != 0;
  Handle handler;
  if (lib3mf_object_createdefaultpropertyhandler(object, &handler.p) == LIB3MF_OK) {
    DWORD group = 0, index = 0;
    if (lib3mf_defaultpropertyhandler_getbasematerial(handler.p, &group, &index) == LIB3MF_OK) {
      const auto found = materials.find({group, index});
      if (found != materials.end()) {
        o.material_name = found->second.first;
        o.display_rgba = found->second.second;
      }
    }
  }
  return o;
}

}  // namespace

ReadThreeMf read_3mf(const std::string& path) {
  ReadThreeMf out;
  Handle model;
  check(lib3mf_createmodel(&model.p), "creating a model");
  {
    Handle reader;
    check(lib3mf_model_queryreader(model.p, "3mf", &reader.p), "making a reader", model.p);
    check(lib3mf_reader_readfromfileutf8(reader.p, path.c_str()), ("reading " + path).c_str(), reader.p);
  }
  DWORD unit = 0;
  check(lib3mf_model_getunit(model.p, &unit), "reading the unit", model.p);
  out.unit = static_cast<int>(unit);
  read_metadata(model.p, out);
  const MaterialTable materials = read_materials(model.p, out);
  Handle objects;
  check(lib3mf_model_getmeshobjects(model.p, &objects.p), "listing objects", model.p);
  BOOL more = false;
  while (lib3mf_resourceiterator_movenext(objects.p, &more) == LIB3MF_OK && more) {
    Handle object;
    check(lib3mf_resourceiterator_getcurrent(objects.p, &object.p), "reading an object", objects.p);
    out.objects.push_back(read_object(object.p, materials));
  }
  Handle parts;
  check(lib3mf_model_getcomponentsobjects(model.p, &parts.p), "listing parts", model.p);
  while (lib3mf_resourceiterator_movenext(parts.p, &more) == LIB3MF_OK && more) {
    Handle part;
    check(lib3mf_resourceiterator_getcurrent(parts.p, &part.p), "reading a part", parts.p);
    std::pair<std::string, std::vector<std::string>> entry;
    entry.first = read_string([&](LPSTR buffer, ULONG size, ULONG* needed) {
      return lib3mf_object_getnameutf8(part.p, buffer, size, needed);
    });
    DWORD count = 0;
    lib3mf_componentsobject_getcomponentcount(part.p, &count);
    for (DWORD i = 0; i < count; ++i) {
      Handle component, object;
      check(lib3mf_componentsobject_getcomponent(part.p, i, &component.p), "reading a component", part.p);
      check(lib3mf_component_getobjectresource(component.p, &object.p), "reading a component's object",
            component.p);
      entry.second.push_back(read_string([&](LPSTR buffer, ULONG size, ULONG* needed) {
        return lib3mf_object_getnameutf8(object.p, buffer, size, needed);
      }));
    }
    out.parts.push_back(std::move(entry));
  }
  Handle items;
  check(lib3mf_model_getbuilditems(model.p, &items.p), "listing build items", model.p);
  while (lib3mf_builditemiterator_movenext(items.p, &more) == LIB3MF_OK && more) ++out.build_items;
  return out;
}

}  // namespace finforge
