#pragma once
// Checkpoint/restart and snapshots in HDF5 (layout in docs/hdf5-layout.md). A checkpoint holds
// every piece of dynamic state (particles, clumps, walls, neighbour list with contact history,
// clock), so a restarted run continues bit-identically. The same file carries a /contacts
// group (pair, point, normal, overlap, contact radius, forces) for the coupling layer.
#include <filesystem>

#include "dem/integrate/simulation.h"

namespace dem::io {

/// Writes the full state of `sim` (atomically) to `path`.
void save_checkpoint(const Simulation& sim, const std::filesystem::path& path);

/// Restores the state saved by save_checkpoint into `sim`, which must have been built from the
/// same scene description (same materials, same walls in the same order, same settings).
void load_checkpoint(Simulation& sim, const std::filesystem::path& path);

}  // namespace dem::io
