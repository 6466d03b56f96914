#include "flightid/core/inputs_read.h"

#include <filesystem>
#include <mutex>
#include <set>

namespace flightid {
namespace {

struct Registry {
  std::mutex mutex;
  std::vector<std::string> paths;
  std::set<std::string> seen;
};

Registry& TheRegistry() {
  static Registry* registry = new Registry;  // never destroyed: usable at exit
  return *registry;
}

}  // namespace

void NoteInputRead(const std::string& path) {
  if (path.empty()) return;
  std::error_code ec;
  std::string absolute =
      std::filesystem::absolute(path, ec).lexically_normal().string();
  if (ec) absolute = path;
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  if (r.seen.insert(absolute).second) r.paths.push_back(absolute);
}

void ForgetInputsRead() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.paths.clear();
  r.seen.clear();
}

std::vector<std::string> InputsRead() {
  Registry& r = TheRegistry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.paths;
}

}  // namespace flightid
