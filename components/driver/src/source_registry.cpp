#include "evrace/driver/source_registry.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>

namespace evrace::driver {

namespace {

struct Registration {
  SourceFactory factory;
  std::optional<SourceParamsSection> section;
};

struct Registry {
  std::mutex mutex;
  std::map<std::string, Registration> sources;  // ordered: sorted names for messages
};

// Function-local static: registration may happen during static initialisation elsewhere.
Registry& registry() {
  static Registry r;
  return r;
}

bool is_builtin(const std::string& name) {
  const auto& b = builtin_sources();
  return std::find(b.begin(), b.end(), name) != b.end();
}

// A section's keys must sit under "<name>.": they can then collide neither with the driver's
// keys nor with another source's.
void check_section(const std::string& name, const SourceParamsSection& section) {
  if (!section.load || !section.docs) {
    throw std::invalid_argument("register_source: the params section of '" + name +
                                "' needs load and docs");
  }
  const std::string prefix = name + ".";
  for (const core::ParamDoc& doc : section.docs()) {
    if (doc.key.rfind(prefix, 0) != 0 || doc.key.size() == prefix.size()) {
      throw std::invalid_argument("register_source: key '" + doc.key + "' of source '" + name +
                                  "' is not under '" + prefix + "'");
    }
  }
}

}  // namespace

const std::vector<std::string>& builtin_sources() {
  static const std::vector<std::string> names{"file", "synthetic"};
  return names;
}

void register_source(const std::string& name, SourceFactory factory,
                     std::optional<SourceParamsSection> section) {
  if (name.empty()) throw std::invalid_argument("register_source: empty source name");
  if (is_builtin(name)) {
    throw std::invalid_argument("register_source: '" + name + "' is a built-in source");
  }
  if (!factory) throw std::invalid_argument("register_source: empty factory for '" + name + "'");
  if (section) check_section(name, *section);
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  r.sources[name] = Registration{std::move(factory), std::move(section)};
}

void unregister_source(const std::string& name) {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  r.sources.erase(name);
}

bool source_available(const std::string& name) {
  return is_builtin(name) || static_cast<bool>(find_source_factory(name));
}

std::vector<std::string> registered_sources() {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  std::vector<std::string> names;
  names.reserve(r.sources.size());
  for (const auto& [name, registration] : r.sources) names.push_back(name);
  return names;
}

SourceFactory find_source_factory(const std::string& name) {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  const auto it = r.sources.find(name);
  return it == r.sources.end() ? SourceFactory{} : it->second.factory;
}

std::optional<SourceParamsSection> find_source_section(const std::string& name) {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  const auto it = r.sources.find(name);
  return it == r.sources.end() ? std::nullopt : it->second.section;
}

std::vector<std::pair<std::string, SourceParamsSection>> registered_source_sections() {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  std::vector<std::pair<std::string, SourceParamsSection>> sections;
  for (const auto& [name, registration] : r.sources) {
    if (registration.section) sections.emplace_back(name, *registration.section);
  }
  return sections;
}

}  // namespace evrace::driver
