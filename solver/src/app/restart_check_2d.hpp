// What a checkpoint must hold before a 2-D run resumes from it (`sluice run --restart`): the
// fingerprint of this scene (Scene::fingerprint: the same geometry, numerics and physics; title,
// time.end, [output] and [[probe]] may differ), the fields and values the run reads, each of the
// right size and in range, and a time the run has not passed. A checkpoint from another scene, a
// coarser dr, a moved wall or a damaged value would otherwise resume silently or overflow the
// vertex index.
#pragma once

#include <string>

#include "boundary_mesh_2d.hpp"
#include "field_set.hpp"
#include "scene_spec.hpp"

namespace sluice {

// The counters that carry the scene's fingerprint in a checkpoint: one per fingerprinted item.
inline std::string fingerprint_counter(const std::string& item) {
  return "scene_fingerprint." + item;
}

// Adds the scene's fingerprint to a checkpoint state.
void add_fingerprint(FieldSet& state, const Scene& scene);

// Throws InputError naming the file and the first item that differs or is out of range:
// the scene tables whose fingerprint differs, a missing or mis-sized field, a particle kind other
// than free (0) or vertex (1), a vertex id out of [0, n_vertices) or repeated or missing, a free
// particle with a vertex id, a vertex particle away from its vertex, a non-finite position,
// velocity, pressure or volume, a free particle's volume not positive, a free particle outside
// the boundaries' box, a time that is not finite, negative or past time.end, a negative step,
// an opening without its ledger entries.
void check_restart_state_2d(const FieldSet& state, const Scene& scene, const BoundaryMesh2D& mesh,
                            const std::string& file);

}  // namespace sluice
