// A voxel-graded fin through the pipeline (docs/voxel-fins.md): nothing to match, since the genome chose
// the rigid fraction along the chord from the loaded resins; beside it, the fastest fin a Connex prints of
// the same planform and gait, by the same simulator; at export, a GrabCAD Voxel Print stack read back.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "export/voxel_part.h"
#include "pipeline/pipeline.h"

namespace finforge {

// match/matches.json ({"voxel": true, the field, its resins, the Connex comparison}) and
// match/printable_design.json (the evolved fin as it is).
void record_voxel_field(const PipelineDef& p, const FinDesign& best, const std::filesystem::path& dir,
                        const BatchProgress* progress);

// export/voxel/ (the layers, manifest.json, levels.3mf), export/fin.3mf (the levels: the report's view),
// export/voxel_readback.json (what the stack reads back as, and its speed).
VoxelPart export_voxel_blade(const PipelineDef& p, const FinDesign& printable,
                             const std::filesystem::path& dir);

// A voxel fin's bending stiffness EI(s) along the chord, as an SVG chart (log axis).
std::string voxel_stiffness_profile_svg(const FinDef& fin);

// The report's section 3 for a voxel fin: the field, the Connex comparison, the stack's read-back
// (`readback`: export/voxel_readback.json, null when absent); `stiffness_html` is the EI(s) figure.
void write_voxel_section(std::ostream& o, const nlohmann::json& matches, const nlohmann::json& readback,
                         const std::string& stiffness_html);

// The blade as a plain fin of its rigid resin: what the tab and the reference fin are chosen against.
FinDesign rigid_stand_in(const MaterialDatabase& db, const FinDesign& voxel_fin);

}  // namespace finforge
