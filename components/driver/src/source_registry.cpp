#include "evrace/driver/source_registry.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>

namespace evrace::driver {

namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, SourceFactory> factories;  // ordered: sorted names for messages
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

}  // namespace

const std::vector<std::string>& builtin_sources() {
  static const std::vector<std::string> names{"file", "synthetic"};
  return names;
}

void register_source(const std::string& name, SourceFactory factory) {
  if (name.empty()) throw std::invalid_argument("register_source: empty source name");
  if (is_builtin(name)) {
    throw std::invalid_argument("register_source: '" + name + "' is a built-in source");
  }
  if (!factory) throw std::invalid_argument("register_source: empty factory for '" + name + "'");
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  r.factories[name] = std::move(factory);
}

void unregister_source(const std::string& name) {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  r.factories.erase(name);
}

bool source_available(const std::string& name) {
  return is_builtin(name) || static_cast<bool>(find_source_factory(name));
}

std::vector<std::string> registered_sources() {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  std::vector<std::string> names;
  names.reserve(r.factories.size());
  for (const auto& [name, factory] : r.factories) names.push_back(name);
  return names;
}

SourceFactory find_source_factory(const std::string& name) {
  Registry& r = registry();
  const std::lock_guard lock(r.mutex);
  const auto it = r.factories.find(name);
  return it == r.factories.end() ? SourceFactory{} : it->second;
}

}  // namespace evrace::driver
