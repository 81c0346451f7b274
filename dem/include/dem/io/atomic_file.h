#pragma once
// Results are written to "<name>.tmp.<pid>" and renamed into place only once complete, so a crash
// never leaves a half-written file that looks like a finished result.
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

namespace dem::io {

/// Writes `path` atomically: `write` fills the stream, then the file is flushed and renamed.
/// Throws InputError if the directory is not writable or the stream fails.
void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write, bool binary = false);

/// Temporary sibling name used while writing `path` (also used by the HDF5 writer).
std::filesystem::path temporary_name(const std::filesystem::path& path);

/// Renames `from` onto `to` (atomic on POSIX within one file system).
void commit_file(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace dem::io
