// Copyright 2026 airpath developers. Apache-2.0.
#include "airpath_core/component_index.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>

namespace airpath::core {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> split_path(const char* value) {
  std::vector<std::string> out;
  if (value == nullptr) {
    return out;
  }
  std::stringstream ss(value);
  std::string item;
  while (std::getline(ss, item, ':')) {
    if (!item.empty()) {
      out.push_back(item);
    }
  }
  return out;
}

std::string own_prefix() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&own_prefix), &info) == 0 || info.dli_fname == nullptr) {
    return {};
  }
  // <prefix>/lib/libairpath_core.so
  return fs::path(info.dli_fname).parent_path().parent_path().string();
}

std::vector<std::string> environment_prefixes() {
  std::vector<std::string> prefixes;
  for (const char* var : {"AIRPATH_PREFIX_PATH", "CMAKE_PREFIX_PATH", "AMENT_PREFIX_PATH"}) {
    for (auto& p : split_path(std::getenv(var))) {
      prefixes.push_back(std::move(p));
    }
  }
  if (auto p = own_prefix(); !p.empty()) {
    prefixes.push_back(std::move(p));
  }
  return prefixes;
}

}  // namespace

ComponentIndex::ComponentIndex() : ComponentIndex(environment_prefixes()) {}

ComponentIndex::ComponentIndex(const std::vector<std::string>& prefixes) {
  std::set<std::string> seen;
  for (const auto& prefix : prefixes) {
    std::error_code ec;
    const std::string canonical = fs::weakly_canonical(prefix, ec).string();
    if (seen.insert(ec ? prefix : canonical).second) {
      scan(ec ? prefix : canonical);
    }
  }
}

void ComponentIndex::scan(const std::string& prefix) {
  const fs::path dir = fs::path(prefix) / "share" / "airpath" / "components";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return;
  }
  for (const auto& file : fs::directory_iterator(dir, ec)) {
    std::ifstream in(file.path());
    std::string line;
    while (std::getline(in, line)) {
      const auto sep = line.find(';');
      if (line.empty() || line[0] == '#' || sep == std::string::npos) {
        continue;
      }
      const std::string type = line.substr(0, sep);
      fs::path lib = line.substr(sep + 1);
      if (lib.is_relative()) {
        lib = fs::path(prefix) / lib;
      }
      // The first prefix wins, as on PATH.
      entries_.try_emplace(type, IndexEntry{type, lib.string(), file.path().string()});
    }
  }
}

std::vector<std::string> ComponentIndex::types() const {
  std::vector<std::string> out;
  for (const auto& [type, e] : entries_) {
    out.push_back(type);
  }
  return out;
}

const ComponentFactory& ComponentIndex::load(const std::string& type) const {
  const auto it = entries_.find(type);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& [t, e] : entries_) {
      known += known.empty() ? t : ", " + t;
    }
    throw ConfigError("unknown component type '" + type + "' (known: " +
                      (known.empty() ? std::string("none; is the workspace sourced?") : known) + ")");
  }
  const IndexEntry& e = it->second;
  std::error_code ec;
  if (!fs::exists(e.library, ec)) {
    throw ConfigError("library '" + e.library + "' of component type '" + type + "' (listed in " +
                      e.index_file + ") does not exist: rebuild and install its package");
  }
  static std::mutex load_mutex;
  std::lock_guard lock(load_mutex);
  // Libraries stay loaded for the life of the process: unloading code whose objects or
  // threads may outlive it is what crashes rclcpp containers (ros2_dds.md §1.5).
  void* handle = dlopen(e.library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* err = dlerror();
    throw ConfigError("cannot load library '" + e.library + "' of component type '" + type +
                      "': " + (err != nullptr ? err : "unknown dlopen error"));
  }
  using AbiFn = int (*)();
  const auto abi = reinterpret_cast<AbiFn>(dlsym(handle, "airpath_component_abi"));
  if (abi == nullptr || abi() != AIRPATH_COMPONENT_ABI) {
    throw ConfigError("library '" + e.library + "' was built for component ABI " +
                      (abi == nullptr ? std::string("<none>") : std::to_string(abi())) +
                      ", this host has " + std::to_string(AIRPATH_COMPONENT_ABI) +
                      ": rebuild the package");
  }
  const ComponentFactory* f = ComponentRegistry::find(type);
  if (f == nullptr) {
    throw ConfigError("library '" + e.library + "' does not register component type '" + type +
                      "' (index " + e.index_file + " is stale: rebuild the package)");
  }
  return *f;
}

}  // namespace airpath::core
