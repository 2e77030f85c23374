// The PolyJet materials database and the printer profile beside it (materials/*.json, embedded in the
// binary at build time). Every number keeps its provenance, so that a derived or estimated value is
// never shown as a published one.
#pragma once

#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/fin_material.h"

namespace finforge {

enum class Provenance {
  kPublished,  // a manufacturer's data sheet (the source says how directly it was seen)
  kMeasured,   // a paper, cited in the source
  kDerived,    // from Shore hardness through a named formula
  kEstimated,  // the source says how
};

const char* provenance_name(Provenance provenance);

// A property's range, in SI units (Pa, kg/m^3) or Shore points.
struct PropertyRange {
  double min = 0.0;
  double max = 0.0;
  Provenance provenance = Provenance::kEstimated;
  std::string source;   // free text: who says so, how sure; published: the document and its table
  std::string formula;  // derived values only: "qi_shore_a"
  std::string status;   // published values: "verified", "second-hand" or "unverified" (how it was seen)
};

// A single value with its provenance (Poisson's ratio, loss factor).
struct PropertyValue {
  double value = 0.0;
  Provenance provenance = Provenance::kEstimated;
  std::string source;
};

// One resin slot of a digital material: the resins that can fill it (the data sheet's "FLX980 /
// FLX930": either Tango makes the same material), first the one the sheet names first.
struct MaterialBase {
  std::vector<std::string> codes;  // other entries of the database
  std::string role;                // "primary" or "secondary"
};

struct Material {
  std::string code;                         // Stratasys code, unique per generation: "RGD835", "FLX9870-DM"
  std::vector<std::string> aliases;         // other codes the data sheet gives the same material
  std::string name;                         // "VeroWhitePlus"
  std::string family;                       // "Vero rigid", "rubber-like digital", ...
  std::string generation = "any";           // the resins it assumes loaded: "tango", "agilus30" or "any"
  bool digital = false;                     // mixed by the printer from `bases`
  std::vector<MaterialBase> bases;          // digital materials only
  bool printable_alone = true;              // false: only a component of a digital material
  std::optional<PropertyRange> modulus_pa;  // Young's (tensile) modulus, Pa; none if not alone
  std::optional<PropertyRange> shore;       // hardness points
  char shore_scale = 0;                     // 'A' or 'D'
  std::optional<PropertyRange> density_kg_m3;
  std::optional<PropertyValue> poisson_ratio;  // 0 .. 0.5
  std::optional<PropertyValue> loss_factor;    // tan delta near 1 Hz at 20-25 C
  // The data sheet's other columns, where published (tensile, D-638 / D-412; flexural, D-790;
  // docs/materials.md): strength and elongation are kept as limits (elongation as a fraction, 0.55 =
  // 55 %); the flexural modulus, where published, is the one the fin bends with (bending_modulus()).
  std::optional<PropertyRange> tensile_strength_pa, elongation_at_break, flexural_modulus_pa;
  std::string note;
  std::array<double, 3> display_rgb{0.8, 0.8, 0.8};  // 0..1, for 3MF display colours and figures

  // The modulus range a fin of this material bends with: the flexural modulus (D-790, a bending test)
  // where the data sheet publishes one, else Young's modulus; nullptr when it has neither.
  const PropertyRange* bending_modulus() const;
  bool bends_with_flexural_modulus() const { return flexural_modulus_pa && modulus_pa; }
  // The log-midpoint sqrt(min max) of bending_modulus(), Pa: the "nominal" modulus everywhere.
  double nominal_modulus_pa() const;
  // Midpoint of the density range, or the fin default (Vero's 1170 kg/m^3) if unknown.
  double nominal_density_kg_m3() const;
  // Every resin this material can be jetted from, one list per slot (a base resin: itself).
  std::vector<std::vector<std::string>> resin_slots() const;
};

struct PrinterProfile {
  std::string name;
  std::string generation = "tango";  // the rubber-like resins loaded: "tango" or "agilus30"
  double tray_x_m = 0.34, tray_y_m = 0.34, tray_z_m = 0.2;  // build envelope, m
  double layer_high_quality_m = 16e-6, layer_digital_material_m = 30e-6;
  double min_feature_m = 0.6e-3;            // thinnest wall the printer reliably makes, m
  double thickness_error_min_m = -0.15e-3;  // printed minus nominal plate thickness, m
  double thickness_error_max_m = 0.15e-3;
  double max_thickness_to_height = 0.1;  // above it the thin-plate stiffness formula fails
  int model_materials_loaded = 2;        // base materials jetted at once
  std::string default_tab_material = "RGD835";
  // GrabCAD Voxel Print (J-series): a material per voxel of this size, m; false on a Connex.
  bool voxel_print = false;
  double voxel_x_m = 0, voxel_y_m = 0, voxel_layer_m = 0;
  // The printer's state: the base resins in its cartridges now (at most model_materials_loaded). Empty:
  // not said, and every grade counts as printable (the database before printers had a state).
  std::vector<std::string> loaded_resins;
  bool loaded_by_default = false;  // the printer file's state: a pipeline's or experiment's replaces it
};

// What a fin reads of a printable material: its nominal values (the log-midpoint modulus, the mid
// density, the Poisson ratio and loss factor when known) with the published ranges. The one place a
// database entry becomes a fin's material.
FinMaterial fin_material(const Material& material);

class MaterialDatabase : public MaterialCatalogue {
 public:
  MaterialDatabase(std::vector<Material> materials, PrinterProfile printer);
  // A printable code's fin material (MaterialCatalogue); InputError naming `field` for an unknown code or
  // one that does not print on its own.
  FinMaterial fin_material(const std::string& code, const std::string& field) const override;

  const std::vector<Material>& materials() const { return materials_; }
  const PrinterProfile& printer() const { return printer_; }
  // By code or alias, among the materials of the printer's generation.
  const Material* find(const std::string& code) const;
  // Throws InputError naming `field`, the code and a few known codes.
  const Material& at(const std::string& code, const std::string& field = "material") const;
  // Materials with a modulus that print alone and that the loaded resins jet, stiffest last (ties by
  // code): what a fin can be made of on this printer as it is loaded.
  std::vector<const Material*> printable() const;

  // The printer's state (materials/printer_state.cpp). The same database with `resins` loaded: each a
  // base resin of the database, none twice, at most model_materials_loaded; an InputError naming
  // `field` otherwise. {"any"}: no state (cartridges changed between jobs; every grade offered, a plate
  // split into jobs by the resins it needs).
  MaterialDatabase with_loaded_resins(const std::vector<std::string>& resins, const std::string& field,
                                      bool by_default = false) const;
  // A pipeline's or experiment's "resins": replaces the printer file's state; one said by the caller
  // (--resins, resins=) that differs is refused, naming `field`: the printer has one state.
  MaterialDatabase with_file_resins(const std::vector<std::string>& resins, const std::string& field) const;
  // Whether every resin slot of `material` is filled by a loaded resin (always, with no state given).
  bool jettable(const Material& material) const;
  // Empty when jettable, else "'CODE' needs A or B + C, and the printer has D + E loaded".
  std::string unjettable_reason(const Material& material) const;
  // An InputError naming `field` when `material` is not jettable: the resins it needs, those loaded.
  void check_jettable(const Material& material, const std::string& field) const;
  // The resin filling each slot of `material`: a loaded one where the slot allows it, else the data
  // sheet's first choice.
  std::vector<std::string> resins_for(const Material& material) const;
  // "FLX930 + RGD835": the loaded resins for messages ("any resin" with no state given).
  std::string loaded_text() const;
  // The documents it was read from, {"materials": ..., "printer": ...} (null for one built in code): what
  // an MPI worker is sent, so that every rank resolves codes in the same catalogue.
  const nlohmann::json& documents() const { return documents_; }
  void set_documents(nlohmann::json documents) { documents_ = std::move(documents); }

 private:
  std::vector<Material> materials_;
  PrinterProfile printer_;
  nlohmann::json documents_;
};

// Validates (min <= max, positive values, unique codes, known provenance tags, bases that exist,
// derived values that match their formula) and throws InputError naming the entry and the field.
MaterialDatabase material_database_from_json(const nlohmann::json& materials,
                                             const std::string& materials_source,
                                             const nlohmann::json& printer,
                                             const std::string& printer_source);
// Empty paths take the embedded files.
MaterialDatabase read_material_database(const std::string& materials_path = "",
                                        const std::string& printer_path = "");
// The embedded database, loaded once. Only the entry points (the CLI, the Python module, tests) call it;
// a library is handed a database.
const MaterialDatabase& default_material_database();
std::shared_ptr<const MaterialDatabase> shared_default_material_database();
// The same materials on the embedded Connex350 profile, loaded as that file says: the printer a J-series
// voxel fin is compared with (the fastest fin a Connex lab prints of the same planform and gait).
MaterialDatabase on_the_embedded_connex(const MaterialDatabase& db);
// From documents() of another database (an MPI worker's copy of rank 0's).
MaterialDatabase material_database_from_documents(const nlohmann::json& documents, const std::string& source);

// Gent's (1958) Shore A to Young's modulus proxy, Pa: E = 0.0981 (56 + 7.62336 S) / (0.137505 (254 - 2.54 S))
// MPa. Valid only above ~A40 and divergent towards A100: kept for comparison, not used by the database.
double gent_modulus_from_shore_a(double shore_a);

// Qi, Joyce & Boyce (2003): the neo-Hookean initial modulus whose durometer reading is S,
// S = 100 erf(3.186e-4 sqrt(E / Pa)), inverted. Defined for 0 < S < 100; used over A20..A99.
double qi_modulus_from_shore_a(double shore_a);
// The factor a derived modulus range is widened by on both ends (docs/materials.md): the mapping's error
// against measured Tango and the spread of durometer readings.
constexpr double kQiModelErrorFactor = 1.25;
// Qi's range alone for Shore A lo..hi, Pa: Qi at each end, widened by kQiModelErrorFactor.
PropertyRange qi_modulus_range(double shore_a_min, double shore_a_max);
// The sheet's secant modulus at break, tensile strength / elongation at break, Pa, over both ranges
// (lowest strength over longest elongation .. highest over shortest); none without both columns. A
// derived modulus range is widened to cover it (docs/materials.md).
std::optional<PropertyRange> secant_modulus_at_break(const Material& m);

// The resins a set of materials needs loaded at once, choosing among each slot's alternatives so that
// as few as possible are needed (ties: the data sheet's first choice). Sorted.
std::vector<std::string> resins_needed(const std::vector<const Material*>& materials);

nlohmann::json material_to_json(const Material& material);

}  // namespace finforge
