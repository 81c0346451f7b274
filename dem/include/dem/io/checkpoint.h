#pragma once
// Checkpoint/restart and snapshots in HDF5 (layout in docs/hdf5-layout.md). A checkpoint holds
// every piece of dynamic state (particles, clumps, walls, neighbour list with contact history,
// clock), so a restarted run continues bit-identically. The same file carries a /contacts
// group (pair, point, normal, overlap, contact radius, forces) for the coupling layer.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "dem/integrate/simulation.h"

namespace dem::io {

/// Datasets (name -> values) a caller stores beside the state, e.g. the geometry of the scene the
/// state belongs to, which the walls' displacements do not give; load_checkpoint ignores them.
/// Names must not fall in the checkpoint's own groups (spheres, clumps, walls, neighbors, contacts).
using CheckpointExtras = std::vector<std::pair<std::string, std::vector<double>>>;

/// Writes the full state of `sim` (atomically) to `path`, with the caller's `extras`.
void save_checkpoint(const Simulation& sim, const std::filesystem::path& path,
                     const CheckpointExtras& extras = {});

/// Restores the state saved by save_checkpoint into `sim`, which must have been built from the
/// same scene description (same materials, same walls in the same order, same settings).
void load_checkpoint(Simulation& sim, const std::filesystem::path& path);

}  // namespace dem::io
