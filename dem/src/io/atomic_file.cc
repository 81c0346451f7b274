#include "dem/io/atomic_file.h"

#include <unistd.h>

#include <cstdio>

#include "dem/core/error.h"

namespace dem::io {

std::filesystem::path temporary_name(const std::filesystem::path& path) {
  return path.string() + ".tmp." + std::to_string(::getpid());
}

void commit_file(const std::filesystem::path& from, const std::filesystem::path& to) {
  std::error_code ec;
  std::filesystem::rename(from, to, ec);
  if (ec) throw InputError(cat("cannot rename ", from, " to ", to, ": ", ec.message()));
}

void write_atomically(const std::filesystem::path& path,
                      const std::function<void(std::ostream&)>& write, bool binary) {
  const auto tmp = temporary_name(path);
  {
    std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
    if (!out) throw InputError(cat("cannot open ", tmp, " for writing"));
    try {
      write(out);
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw InputError(cat("write to ", tmp, " failed (disk full?)"));
    }
  }
  commit_file(tmp, path);
}

}  // namespace dem::io
