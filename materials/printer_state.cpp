// The printer's state: which base resins are in its cartridges. One setting (--resins, a pipeline's or
// printer file's "resins"), read here once; every choice of a material asks jettable() through printable().
#include <algorithm>

#include "core/error.h"
#include "core/files.h"
#include "core/json_reader.h"
#include "materials/material_database.h"

namespace finforge {

extern const char* const kEmbeddedPrinterJson;  // embedded_materials.cpp

namespace {

std::string joined(const std::vector<std::string>& codes, const char* separator) {
  std::string out;
  for (const std::string& c : codes) out += (out.empty() ? "" : separator) + c;
  return out;
}

}  // namespace

MaterialDatabase MaterialDatabase::with_loaded_resins(const std::vector<std::string>& resins,
                                                      const std::string& field, bool by_default) const {
  if (resins.size() == 1 && resins.front() == "any") {  // cartridges changed per job: every grade offered
    MaterialDatabase out = *this;
    out.printer_.loaded_resins.clear();
    out.printer_.loaded_by_default = by_default;
    if (out.documents_.is_object() && out.documents_["printer"].is_object())
      out.documents_["printer"].erase("loaded_resins");
    return out;
  }
  const auto slots = static_cast<std::size_t>(printer_.model_materials_loaded);
  if (resins.empty() || resins.size() > slots)
    throw InputError(field + ": " + std::to_string(resins.size()) + " resins (expected 1 .. " +
                     std::to_string(slots) + ": the " + printer_.name + " loads " + std::to_string(slots) +
                     " model resins at once; or any, for cartridges changed between jobs)");
  std::vector<std::string> codes;
  for (std::size_t i = 0; i < resins.size(); ++i) {
    const std::string at = field + "[" + std::to_string(i) + "]";
    const Material& m = this->at(resins[i], at);
    if (m.digital)
      throw InputError(
          at + ": '" + clip_for_message(resins[i]) +
          "' is a digital material, mixed by the printer (expected a base resin in a cartridge, such as " +
          joined(m.resin_slots().front(), " or ") + ")");
    if (std::find(codes.begin(), codes.end(), m.code) != codes.end())
      throw InputError(at + ": '" + m.code + "' is loaded twice (expected different resins)");
    codes.push_back(m.code);
  }
  MaterialDatabase out = *this;
  out.printer_.loaded_resins = codes;
  out.printer_.loaded_by_default = by_default;
  nlohmann::json documents = documents_;
  if (documents.is_object() && documents["printer"].is_object())
    documents["printer"]["loaded_resins"] = codes;
  out.documents_ = std::move(documents);
  return out;
}

MaterialDatabase MaterialDatabase::with_file_resins(const std::vector<std::string>& resins,
                                                    const std::string& field) const {
  MaterialDatabase out = with_loaded_resins(resins, field);
  const std::vector<std::string>& before = printer_.loaded_resins;
  if (!before.empty() && !printer_.loaded_by_default && before != out.printer_.loaded_resins)
    throw InputError(field + ": " + out.loaded_text() + " differs from the " + loaded_text() +
                     " loaded by --resins (expected one printer state: drop one of them)");
  return out;
}

bool MaterialDatabase::jettable(const Material& material) const {
  const std::vector<std::string>& loaded = printer_.loaded_resins;
  if (loaded.empty()) return true;
  const auto slots = material.resin_slots();
  return std::all_of(slots.begin(), slots.end(), [&](const std::vector<std::string>& slot) {
    return std::any_of(slot.begin(), slot.end(), [&](const std::string& r) {
      return std::find(loaded.begin(), loaded.end(), r) != loaded.end();
    });
  });
}

std::string MaterialDatabase::unjettable_reason(const Material& material) const {
  if (jettable(material)) return "";
  std::string needs;
  for (const auto& slot : material.resin_slots())
    needs += (needs.empty() ? "" : " + ") + joined(slot, " or ");
  return "'" + material.code + "' needs " + needs + ", and the printer has " + loaded_text() + " loaded";
}

void MaterialDatabase::check_jettable(const Material& material, const std::string& field) const {
  const std::string reason = unjettable_reason(material);
  if (!reason.empty())
    throw InputError(field + ": " + reason + " (expected a material of the loaded resins, or --resins with " +
                     "the ones it needs)");
}

std::vector<std::string> MaterialDatabase::resins_for(const Material& material) const {
  const std::vector<std::string>& loaded = printer_.loaded_resins;
  std::vector<std::string> out;
  for (const auto& slot : material.resin_slots()) {
    const auto it = std::find_if(slot.begin(), slot.end(), [&](const std::string& r) {
      return std::find(loaded.begin(), loaded.end(), r) != loaded.end();
    });
    out.push_back(it != slot.end() ? *it : slot.front());
  }
  return out;
}

std::string MaterialDatabase::loaded_text() const {
  return printer_.loaded_resins.empty() ? "any resin" : joined(printer_.loaded_resins, " + ");
}

// The embedded Connex350's file, read back: its materials are the caller's, its state the file's.
MaterialDatabase on_the_embedded_connex(const MaterialDatabase& db) {
  const nlohmann::json& d = db.documents();
  if (!d.is_object() || !d.contains("materials")) return read_material_database();
  return material_database_from_json(
      d["materials"], "materials", parse_json_text(kEmbeddedPrinterJson, "connex350_printer.json (embedded)"),
      "printer");
}

}  // namespace finforge
