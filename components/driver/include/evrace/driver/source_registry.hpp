#pragma once
// Event sources beyond the built-in "file" and "synthetic", registered by name at run time.
// Libraries above the driver (the recorder's BagSource, the simulator) cannot be linked into it
// without a cycle, so the executables that link both register them (tools/cmd_drive.cpp registers
// "bag" and "sim"); make_source() and the params loader consult this registry.
//
// A registration may carry the source's own params section: the keys "<name>.<key>" of the
// driver's params file (bag.topic, sim.seed). The source declares, loads and documents them, so
// the driver knows no key of a source it does not own.
//
//   static const core::ParamTable<SimSourceParams> table = ...;  // keys "sim.duration_s", ...
//   driver::register_source("sim", factory, driver::params_section(table, "the simulator"));
//   // factory(params, section): std::any_cast<const SimSourceParams&>(section)

#include <any>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "evrace/core/param_table.hpp"
#include "evrace/driver/event_source.hpp"

namespace evrace::driver {

struct DriverParams;

// `section`: what the source's params section loaded (SourceParamsSection::load), empty when the
// source registered no section.
using SourceFactory =
    std::function<std::unique_ptr<EventSource>(const DriverParams&, const std::any& section)>;

// A source's own keys in the driver's params file, all "<source name>.<key>".
struct SourceParamsSection {
  // The comment beside the section's map key in params/driver.yaml ("the simulator (source: sim)").
  std::string description;
  // Reads the section's keys (absent ones keep their defaults), range-checked; throws
  // core::ParamError naming the key and value. Leaves finish() to the driver's loader.
  std::function<std::any(core::ParamFile&)> load;
  // The keys with unit, range, description and default_text, for the generated params file.
  std::function<std::vector<core::ParamDoc>()> docs;
};

// The section of a source whose keys are a ParamTable (keys already "<name>.<key>"); the loaded
// value is a Section. `check`: the section's cross-key or format rules, run after loading; a
// std::invalid_argument from it becomes a core::ParamError naming the file. The table is copied,
// so a temporary will do.
template <typename Section>
SourceParamsSection params_section(const core::ParamTable<Section>& table, std::string description,
                                   std::function<void(const Section&)> check = {}) {
  auto shared = std::make_shared<const core::ParamTable<Section>>(table);
  auto load = [shared, check = std::move(check)](core::ParamFile& file) {
    Section section = shared->load(file);
    if (check) {
      try {
        check(section);
      } catch (const std::invalid_argument& e) {
        throw core::ParamError(file.source() + ": " + e.what());
      }
    }
    return std::any(std::move(section));
  };
  return {std::move(description), std::move(load), [shared] { return shared->docs(); }};
}

// The names make_source() knows without registration.
const std::vector<std::string>& builtin_sources();

// Registers (or replaces) the factory, and the params section if any, for name; thread-safe.
// Throws std::invalid_argument for an empty name, a built-in name, an empty factory, a section
// without load or docs, or a section key outside "<name>.".
void register_source(const std::string& name, SourceFactory factory,
                     std::optional<SourceParamsSection> section = std::nullopt);
// Removes a registration and its section (tests); unknown names are ignored.
void unregister_source(const std::string& name);
// Built-in or registered.
bool source_available(const std::string& name);
// Registered names, sorted (for error messages).
std::vector<std::string> registered_sources();
// The registered factory for name, or an empty function.
SourceFactory find_source_factory(const std::string& name);
// The registered section of name, or nullopt (not registered, or registered without one).
std::optional<SourceParamsSection> find_source_section(const std::string& name);
// The sections of all registered sources, sorted by source name (a copy: callers run the loaders
// outside the registry's lock).
std::vector<std::pair<std::string, SourceParamsSection>> registered_source_sections();

}  // namespace evrace::driver
