#include "flightid/core/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "flightid/core/error.h"

namespace flightid {

void WriteFilesAtomically(
    const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> temporaries;
  auto cleanup = [&] {
    for (const auto& t : temporaries) std::remove(t.c_str());
  };
  // Renaming onto a folder would fail after earlier files were replaced: refuse
  // up front.
  for (const auto& [path, contents] : files) {
    if (std::filesystem::is_directory(path)) {
      throw InputError(path, 0, 0,
                       "cannot write the output: a folder of that name exists");
    }
  }
  for (const auto& [path, contents] : files) {
    const std::filesystem::path parent =
        std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (ec) {
      cleanup();
      throw InputError(parent.string(), 0, 0,
                       "cannot create the output folder: " + ec.message());
    }
    const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) {
      cleanup();
      throw InputError(path, 0, 0,
                       std::string("cannot write: ") + std::strerror(errno));
    }
    temporaries.push_back(tmp);
    const bool ok = std::fwrite(contents.data(), 1, contents.size(), f) ==
                        contents.size() &&
                    std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
    if (std::fclose(f) != 0 || !ok) {
      cleanup();
      throw InputError(path, 0, 0,
                       std::string("cannot write: ") + std::strerror(errno));
    }
  }
  for (size_t i = 0; i < files.size(); ++i) {
    if (std::rename(temporaries[i].c_str(), files[i].first.c_str()) != 0) {
      cleanup();
      throw InputError(files[i].first, 0, 0,
                       std::string("cannot replace: ") + std::strerror(errno));
    }
  }
}

}  // namespace flightid
