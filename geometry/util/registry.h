// One registry for every pluggable kind (matchers, masks, depth estimators, minimal solvers,
// baselines, datasets, commands). An entry is a small struct with at least `name` and `help`;
// it registers itself from its own file with a static TWOVIEW_REGISTER line, so adding a
// matcher, mask, ... is one new file. `--help` texts and "known: ..." error lists come from
// the registry, so they cannot go out of date.
//
// Static libraries drop object files nothing refers to, and with them their registrations:
// the libraries holding registered entries are linked whole-archive (CMake:
// twoview_link_whole_archive), see docs/design.md.
#pragma once

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/util/nearest_name.h"

namespace twoview {

template <class Entry>
class Registry {
 public:
  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

  // Adds an entry; a second entry of the same name is a programming error.
  bool Add(Entry entry) {
    if (Find(entry.name)) throw std::logic_error(kind_ + " '" + entry.name + "' registered twice");
    const auto at =
        std::lower_bound(entries_.begin(), entries_.end(), entry.name,
                         [](const Entry& e, const std::string& n) { return e.name < n; });
    entries_.insert(at, std::move(entry));
    return true;
  }

  const Entry* Find(const std::string& name) const {
    for (const Entry& e : entries_)
      if (e.name == name) return &e;
    return nullptr;
  }

  // The entry of `name`; throws std::invalid_argument "<what>: " + Unknown(name) otherwise.
  const Entry& Get(const std::string& name, const std::string& what) const {
    if (const Entry* e = Find(name)) return *e;
    throw std::invalid_argument(what + ": " + Unknown(name));
  }

  // "unknown <kind> '<name>' (did you mean 'x'?; known: a, b, ...)", with `also` (other
  // accepted words, e.g. "none") among the known names.
  std::string Unknown(const std::string& name, const std::vector<std::string>& also = {}) const {
    std::vector<std::string> names = Names();
    names.insert(names.end(), also.begin(), also.end());
    const std::optional<std::string> near = NearestName(name, names);
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    return "unknown " + kind_ + " '" + name + "' (" +
           (near ? "did you mean '" + *near + "'?; " : "") + "known: " + known + ")";
  }

  // Sorted by name, so listings do not depend on link order.
  const std::vector<Entry>& entries() const { return entries_; }
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const Entry& e : entries_) names.push_back(e.name);
    return names;
  }
  std::string Known(const std::string& separator = ", ") const {
    std::string s;
    for (const Entry& e : entries_) s += (s.empty() ? "" : separator) + e.name;
    return s;
  }
  // "name  help" lines for --help texts.
  std::string HelpText(const std::string& indent = "  ") const {
    size_t width = 0;
    for (const Entry& e : entries_) width = std::max(width, e.name.size());
    std::string s;
    for (const Entry& e : entries_)
      s += indent + e.name + std::string(width + 2 - e.name.size(), ' ') + e.help + "\n";
    return s;
  }
  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
  std::vector<Entry> entries_;
};

}  // namespace twoview

#define TWOVIEW_REGISTRY_CONCAT_(a, b) a##b
#define TWOVIEW_REGISTRY_CONCAT(a, b) TWOVIEW_REGISTRY_CONCAT_(a, b)
// TWOVIEW_REGISTER(MaskRegistry(), MakeEntry()) at namespace scope in the entry's own file.
#define TWOVIEW_REGISTER(registry, entry)                                                \
  namespace {                                                                            \
  [[maybe_unused]] const bool TWOVIEW_REGISTRY_CONCAT(twoview_registered_,               \
                                                      __LINE__) = (registry).Add(entry); \
  }
