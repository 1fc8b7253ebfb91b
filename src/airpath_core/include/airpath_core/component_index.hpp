// Copyright 2026 airpath developers. Apache-2.0.
#ifndef AIRPATH_CORE__COMPONENT_INDEX_HPP_
#define AIRPATH_CORE__COMPONENT_INDEX_HPP_

#include <map>
#include <string>
#include <vector>

#include "airpath_core/component.hpp"

namespace airpath::core {

/// One line of an installed index file: a component type and the library that holds it.
struct IndexEntry {
  std::string type;
  std::string library;     ///< absolute path
  std::string index_file;  ///< where the line came from
};

/// The installed component index, like the ament resource index: every package that registers
/// components installs `share/airpath/components/<package>` with lines `type;lib/libX.so`
/// (relative to its prefix). Prefixes come from AIRPATH_PREFIX_PATH, CMAKE_PREFIX_PATH and
/// AMENT_PREFIX_PATH (colon-separated), then the install prefix of airpath_core itself.
class ComponentIndex {
 public:
  /// Scans the prefixes of the environment.
  ComponentIndex();
  /// Scans exactly 'prefixes' (for tests).
  explicit ComponentIndex(const std::vector<std::string>& prefixes);

  const std::map<std::string, IndexEntry>& entries() const noexcept { return entries_; }
  /// Names of all indexed types, sorted.
  std::vector<std::string> types() const;

  /// Loads the library of 'type' (once) and returns its factory.
  ///
  /// Throws ConfigError: unknown type (listing the known ones), missing library, dlopen failure,
  /// ABI mismatch, or a library that does not register the type.
  const ComponentFactory& load(const std::string& type) const;

 private:
  void scan(const std::string& prefix);
  std::map<std::string, IndexEntry> entries_;
};

}  // namespace airpath::core

#endif  // AIRPATH_CORE__COMPONENT_INDEX_HPP_
