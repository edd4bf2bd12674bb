// The parameter tables are the contract: the shipped params/<node>.yaml and each component
// README's parameter table are exactly what the tables generate, the generated files load back to
// the struct defaults through the real loaders, and the loaders validate from the tables.
#include <gtest/gtest.h>

#include <any>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "evrace/controller/controller_params.hpp"
#include "evrace/core/param_table.hpp"
#include "evrace/core/params.hpp"
#include "evrace/detector/detector_config.hpp"
#include "evrace/driver/driver_params.hpp"
#include "evrace/flightsim/flightsim_params.hpp"
#include "evrace/planner/planner_params.hpp"
#include "evrace/recorder/bag_source.hpp"
#include "evrace/recorder/player.hpp"
#include "evrace/recorder/recorder_params.hpp"
#include "evrace/sim/sim_params.hpp"
#include "evrace/sim/sim_source.hpp"

namespace evrace {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The generated file read back through the node's own loader (finish() and cross-key checks
// included); returns, per key of the table, the loaded value and the default as YAML text.
template <typename Config>
std::vector<std::pair<std::string, std::string>> round_trip(
    const core::ParamTable<Config>& table, const std::function<Config(core::ParamFile&)>& load) {
  core::ParamFile file = core::ParamFile::from_string(table.yaml(), table.node(), "generated");
  const Config loaded = load(file);
  const Config defaults{};
  std::vector<std::pair<std::string, std::string>> out;
  for (const core::ParamDoc& d : table.docs()) {
    out.emplace_back(d.key + " = " + table.value_text(d.key, loaded),
                     d.key + " = " + table.value_text(d.key, defaults));
  }
  return out;
}

struct Node {
  std::string name;
  std::string readme;  // components/<readme>/README.md
  std::function<std::string()> yaml;
  std::function<std::string()> markdown;
  std::function<std::vector<std::pair<std::string, std::string>>()> round_trip;
};

template <typename Config>
Node node(const std::string& readme, const core::ParamTable<Config>& table,
          std::function<Config(core::ParamFile&)> load) {
  return {table.node(), readme, [&table] { return table.yaml(); },
          [&table] { return table.markdown(); },
          [&table, load] { return round_trip(table, load); }};
}

// A registered source's section of the loaded driver params against its table's defaults.
template <typename Section>
void append_section(std::vector<std::pair<std::string, std::string>>& out,
                    const core::ParamTable<Section>& table, const driver::DriverParams& loaded,
                    const std::string& source) {
  const auto it = loaded.source_sections.find(source);
  if (it == loaded.source_sections.end()) {
    out.emplace_back("section " + source, "(missing)");
    return;
  }
  const Section& section = std::any_cast<const Section&>(it->second);
  for (const core::ParamDoc& d : table.docs()) {
    out.emplace_back(d.key + " = " + table.value_text(d.key, section), d.key + " = " + d.default_text);
  }
}

// The driver's file holds its own table and the sections of the sources `evrace drive` (and
// `evrace params driver`) registers.
Node driver_node() {
  recorder::register_bag_source();
  sim::register_sim_source();
  return {"driver", "driver", [] { return driver::driver_params_yaml(); },
          [] { return driver::driver_params_markdown(); },
          [] {
            const auto& table = driver::driver_param_table();
            core::ParamFile file =
                core::ParamFile::from_string(driver::driver_params_yaml(), "driver", "generated");
            const driver::DriverParams loaded = driver::load_driver_params(file);
            const driver::DriverParams defaults{};
            std::vector<std::pair<std::string, std::string>> out;
            for (const core::ParamDoc& d : table.docs()) {
              out.emplace_back(d.key + " = " + table.value_text(d.key, loaded),
                               d.key + " = " + table.value_text(d.key, defaults));
            }
            append_section(out, recorder::bag_source_param_table(), loaded, "bag");
            append_section(out, sim::sim_source_param_table(), loaded, "sim");
            return out;
          }};
}

std::vector<Node> nodes() {
  return {
      node<controller::ControllerNodeParams>(
          "controller", controller::controller_param_table(),
          [](core::ParamFile& f) { return controller::load_controller_node_params(f); }),
      node<flightsim::FlightsimParams>(
          "flightsim", flightsim::flightsim_param_table(),
          [](core::ParamFile& f) { return flightsim::load_flightsim_params(f); }),
      node<planner::PlannerNodeParams>(
          "planner", planner::planner_param_table(),
          [](core::ParamFile& f) { return planner::load_planner_params(f); }),
      node<detector::DetectorConfig>(
          "detector", detector::detector_param_table(),
          [](core::ParamFile& f) { return detector::load_detector_config(f); }),
      driver_node(),
      node<recorder::RecorderParams>(
          "recorder", recorder::recorder_param_table(),
          [](core::ParamFile& f) { return recorder::load_recorder_params(f); }),
      node<recorder::PlayerOptions>(
          "recorder", recorder::player_param_table(),
          [](core::ParamFile& f) { return recorder::load_player_options(f); }),
      node<sim::SimConfig>("sim", sim::sim_param_table(),
                           [](core::ParamFile& f) {
                             sim::SimConfig c;
                             sim::read_sim_params(f, c);
                             f.finish();
                             sim::validate(c);
                             return c;
                           }),
  };
}

class ParamTables : public testing::TestWithParam<std::string> {
 protected:
  Node current() const {
    for (Node& n : nodes()) {
      if (n.name == GetParam()) return n;
    }
    throw std::runtime_error("no node " + GetParam());
  }
};

TEST_P(ParamTables, GivenTheShippedParamsFile_ThenItIsExactlyTheGeneratedOne) {
  const Node n = current();
  const std::string path = std::string(EVRACE_SOURCE_DIR) + "/params/" + n.name + ".yaml";
  EXPECT_EQ(read_text(path), n.yaml())
      << path << " differs from the parameter table: run `evrace params " << n.name << " > params/"
      << n.name << ".yaml` (and review the diff)";
}

TEST_P(ParamTables, GivenTheComponentReadme_ThenItsParameterTableIsTheGeneratedOne) {
  const Node n = current();
  const std::string path =
      std::string(EVRACE_SOURCE_DIR) + "/components/" + n.readme + "/README.md";
  const std::string text = read_text(path);
  const std::string begin = "<!-- params:begin " + n.name + " -->\n";
  const std::string end = "<!-- params:end " + n.name + " -->";
  const std::size_t b = text.find(begin);
  const std::size_t e = text.find(end);
  ASSERT_NE(b, std::string::npos) << path << " has no " << begin;
  ASSERT_NE(e, std::string::npos) << path << " has no " << end;
  ASSERT_LT(b, e) << path;
  EXPECT_EQ(text.substr(b + begin.size(), e - b - begin.size()), n.markdown())
      << path << ": replace the lines between the params markers with the output of `evrace params "
      << n.name << " --markdown`";
}

TEST_P(ParamTables, GivenTheGeneratedFile_WhenLoadedByTheNode_ThenEveryFieldIsTheDefault) {
  for (const auto& [loaded, expected] : current().round_trip()) EXPECT_EQ(loaded, expected);
}

INSTANTIATE_TEST_SUITE_P(Nodes, ParamTables,
                         testing::Values("controller", "detector", "driver", "recorder", "player", "sim",
                                         "planner", "flightsim"));

std::string detector_error(const std::vector<std::string>& overrides) {
  try {
    detector::load_detector_config("", overrides);
  } catch (const core::ParamError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ParamTables,
     GivenOutOfRangeOrWrongChoice_WhenLoaded_ThenTheTablesRangeRejectsItByKeyAndValue) {
  EXPECT_EQ(detector_error({"window_events:=0"}),
            "-p override: detector.window_events = 0 is out of range [1, 1000000]");
  EXPECT_EQ(detector_error({"max_gap_ms:=0"}),
            "-p override: detector.max_gap_ms = 0 is out of range [0.001, 3600000]");
  EXPECT_EQ(detector_error({"plane_mode:=stretch"}),
            "-p override: detector.plane_mode = stretch is not one of: pad, resize");
  try {
    const std::string sim_file = std::string(EVRACE_SOURCE_DIR) + "/params/sim.yaml";
    sim::load_sim_config(sim_file, {"trajectory.kind:=circle"});
    FAIL() << "no error";
  } catch (const core::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.trajectory.kind = circle is not one of: random, "
                                         "spin, race_line"),
              std::string::npos)
        << e.what();
  }
}

TEST(ParamTables, GivenTheShippedDetectorFile_ThenTheModelSuppliedKeysAreCommentsOnly) {
  const std::string path = std::string(EVRACE_SOURCE_DIR) + "/params/detector.yaml";
  const detector::DetectorConfig c = detector::load_detector_config(path, {});
  EXPECT_EQ(c.explicit_keys, (std::set<std::string>{"model"}));
  const std::string text = read_text(path);
  for (const char* key : {"window_events", "plane_mode", "confidence_threshold",
                          "offline_confidence_threshold", "nms_iou"}) {
    EXPECT_EQ(text.find(std::string("\n    ") + key + ":"), std::string::npos) << key;
    EXPECT_NE(text.find(std::string("\n    # ") + key + ":"), std::string::npos) << key;
  }
}

TEST(ParamTables, GivenAModelSuppliedKeyWrittenByTheUser_WhenLoaded_ThenItIsExplicit) {
  core::ParamFile f = core::ParamFile::from_string(
      "detector:\n  ros__parameters:\n    window_events: 5000\n    nms_iou: 0.3\n    threads: 2\n",
      "detector", "user.yaml");
  const detector::DetectorConfig c = detector::load_detector_config(f);
  EXPECT_EQ(c.window_events, 5000u);
  EXPECT_EQ(c.nms_iou, 0.3);
  EXPECT_EQ(c.explicit_keys, (std::set<std::string>{"window_events", "nms_iou"}));
  EXPECT_TRUE(c.is_explicit("window_events"));
  EXPECT_FALSE(c.is_explicit("plane_mode"));
}

}  // namespace
}  // namespace evrace
