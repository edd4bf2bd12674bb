// The source registry: sources other than "file" and "synthetic" come from registered factories.
#include <gtest/gtest.h>

#include <algorithm>
#include <any>
#include <stdexcept>
#include <string>

#include "evrace/core/param_table.hpp"
#include "evrace/core/params.hpp"
#include "evrace/driver/driver_params.hpp"
#include "params_test_util.hpp"
#include "evrace/driver/source_registry.hpp"

namespace evrace::driver {
namespace {

using test::error_of;
using test::from_yaml;

// Emits `count` events one microsecond apart, with what it was made from in its name.
class FakeSource : public EventSource {
 public:
  FakeSource(std::string made_from, size_t count) : made_from_(std::move(made_from)), count_(count) {}
  events::Resolution resolution() const override { return {64, 48}; }
  bool read(std::vector<events::Event>& out, size_t max_events) override {
    out.clear();
    while (next_ < count_ && out.size() < max_events) {
      events::Event e;
      e.t_ns = static_cast<int64_t>(next_) * 1000;
      e.x = static_cast<uint16_t>(next_ % 64);
      out.push_back(e);
      ++next_;
    }
    return !out.empty();
  }
  void rewind() override { next_ = 0; }
  std::string name() const override { return "fake " + made_from_; }

 private:
  std::string made_from_;
  size_t count_;
  size_t next_ = 0;
};

// The fake source's own keys, "fake.gain" and "fake.label", as a source outside the driver
// declares them.
struct FakeSectionParams {
  long gain = 3;
  std::string label = "plain";
};

const core::ParamTable<FakeSectionParams>& fake_section_table() {
  static const core::ParamTable<FakeSectionParams> table = [] {
    core::ParamTable<FakeSectionParams> t("driver");
    t.add("fake.gain", &FakeSectionParams::gain, "x", core::Range{1, 10}, "how loud");
    t.add("fake.label", &FakeSectionParams::label, "", "printed in its name");
    return t;
  }();
  return table;
}

// Registers "fake" with its section; the factory names the source after file and section.
void register_fake_with_section(int* calls = nullptr) {
  register_source(
      "fake",
      [calls](const DriverParams& p, const std::any& section) -> std::unique_ptr<EventSource> {
        if (calls != nullptr) ++*calls;
        const auto& own = std::any_cast<const FakeSectionParams&>(section);
        return std::make_unique<FakeSource>(
            p.file + "#" + own.label + "x" + std::to_string(own.gain), 5);
      },
      params_section(fake_section_table(), "a fake source for the tests (source: fake)"));
}

// Registers sources for one test and removes them again, so tests stay independent.
class SourceRegistryTest : public ::testing::Test {
 protected:
  void TearDown() override {
    unregister_source("fake");
    unregister_source("other");
  }
};

TEST_F(SourceRegistryTest, GivenAnUnregisteredSource_WhenParamsLoaded_ThenParamErrorNamesKeyAndValue) {
  try {
    from_yaml("    source: fake\n    file: x.bag\n");
    FAIL() << "loaded an unregistered source";
  } catch (const core::ParamError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("test_driver.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("source"), std::string::npos) << what;
    EXPECT_NE(what.find("'fake'"), std::string::npos) << what;
    EXPECT_NE(what.find("file, synthetic"), std::string::npos) << what;
  }
}

TEST_F(SourceRegistryTest, GivenHandBuiltParamsWithAnUnregisteredSource_WhenMade_ThenParamErrorNamesIt) {
  DriverParams p;
  p.source = "nosuch";
  try {
    make_source(p);
    FAIL() << "made an unregistered source";
  } catch (const core::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("source = 'nosuch'"), std::string::npos) << e.what();
  }
}

TEST_F(SourceRegistryTest, GivenARegisteredFakeFactory_WhenMadeFromParams_ThenItsSourceIsUsedWithTheParams) {
  int calls = 0;
  register_fake_with_section(&calls);
  EXPECT_TRUE(source_available("fake"));
  EXPECT_EQ(registered_sources(), std::vector<std::string>{"fake"});
  const DriverParams p =
      from_yaml("    source: fake\n    file: a.mcap\n    fake: {gain: 7, label: loud}\n");
  const std::unique_ptr<EventSource> source = make_source(p);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(source->name(), "fake a.mcap#loudx7");
  EXPECT_EQ(source->resolution(), (events::Resolution{64, 48}));
  std::vector<events::Event> out;
  ASSERT_TRUE(source->read(out, 100));
  EXPECT_EQ(out.size(), 5U);
  EXPECT_FALSE(source->read(out, 100));
}

TEST_F(SourceRegistryTest, GivenTheBuiltInSources_WhenMade_ThenTheRegistryIsNotConsulted) {
  DriverParams p;  // synthetic by default
  EXPECT_NE(make_source(p)->name().find("synthetic"), std::string::npos) << make_source(p)->name();
  EXPECT_TRUE(source_available("file"));
  EXPECT_TRUE(source_available("synthetic"));
  EXPECT_FALSE(source_available("fake"));
}

TEST_F(SourceRegistryTest, GivenABuiltInNameOrEmptyFactory_WhenRegistered_ThenInvalidArgument) {
  const SourceFactory factory = [](const DriverParams&, const std::any&) {
    return std::unique_ptr<EventSource>();
  };
  EXPECT_THROW(register_source("file", factory), std::invalid_argument);
  EXPECT_THROW(register_source("synthetic", factory), std::invalid_argument);
  EXPECT_THROW(register_source("", factory), std::invalid_argument);
  EXPECT_THROW(register_source("fake", SourceFactory{}), std::invalid_argument);
}

TEST_F(SourceRegistryTest, GivenAFactoryReturningNull_WhenMade_ThenParamErrorInsteadOfACrash) {
  register_source("fake",
                  [](const DriverParams&, const std::any&) { return std::unique_ptr<EventSource>(); });
  DriverParams p;
  p.source = "fake";
  EXPECT_THROW(make_source(p), core::ParamError);
}

TEST_F(SourceRegistryTest, GivenASourceWithoutASection_WhenMade_ThenItsFactoryGetsAnEmptySection) {
  bool empty = false;
  register_source("fake", [&empty](const DriverParams&, const std::any& section) {
    empty = !section.has_value();
    return std::unique_ptr<EventSource>(std::make_unique<FakeSource>("plain", 1));
  });
  make_source(from_yaml("    source: fake\n"));
  EXPECT_TRUE(empty);
  EXPECT_TRUE(registered_source_sections().empty());
}

TEST_F(SourceRegistryTest, GivenAFakeSection_WhenKeyOutOfRange_ThenParamErrorNamesKeyAndValue) {
  register_fake_with_section();
  const std::string e = error_of("    source: fake\n    fake: {gain: 11}\n");
  EXPECT_NE(e.find("test_driver.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("fake.gain = 11"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
}

TEST_F(SourceRegistryTest, GivenAFakeSection_WhenAKeyIsNotInIt_ThenTheUnknownKeyIsAnError) {
  register_fake_with_section();
  const std::string e = error_of("    fake: {gian: 2}\n");
  EXPECT_NE(e.find("unknown parameter 'fake.gian'"), std::string::npos) << e;
}

TEST_F(SourceRegistryTest, GivenAFakeSection_WhenLoadedWithoutItsKeys_ThenTheFactoryGetsTheDefaults) {
  register_fake_with_section();
  const DriverParams p = from_yaml("    source: fake\n    file: d.bin\n");
  ASSERT_EQ(p.source_sections.count("fake"), 1U);
  EXPECT_EQ(std::any_cast<const FakeSectionParams&>(p.source_sections.at("fake")).gain, 3);
  EXPECT_EQ(make_source(p)->name(), "fake d.bin#plainx3");
}

TEST_F(SourceRegistryTest, GivenHandBuiltParams_WhenMade_ThenTheFactoryGetsTheSectionDefaults) {
  register_fake_with_section();
  DriverParams p;  // not loaded: source_sections is empty
  p.source = "fake";
  p.file = "h.bin";
  EXPECT_EQ(make_source(p)->name(), "fake h.bin#plainx3");
}

TEST_F(SourceRegistryTest, GivenTheSectionOfASourceNotSelected_WhenLoaded_ThenItIsAcceptedAndKept) {
  register_fake_with_section();
  const DriverParams p = from_yaml("    source: synthetic\n    fake: {gain: 9, label: idle}\n");
  EXPECT_EQ(p.source, "synthetic");
  ASSERT_EQ(p.source_sections.count("fake"), 1U);
  const auto& own = std::any_cast<const FakeSectionParams&>(p.source_sections.at("fake"));
  EXPECT_EQ(own.gain, 9);
  EXPECT_EQ(own.label, "idle");
  EXPECT_NE(make_source(p)->name().find("synthetic"), std::string::npos);
}

TEST_F(SourceRegistryTest, GivenAKeyOfAnUnregisteredSourcesSection_WhenLoaded_ThenTheErrorNamesKeyAndSource) {
  register_fake_with_section();
  const std::string e = error_of("    other: {rate: 2}\n");
  EXPECT_NE(e.find("test_driver.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("'other.rate'"), std::string::npos) << e;
  EXPECT_NE(e.find("'other' is not a registered event source"), std::string::npos) << e;
  EXPECT_NE(e.find("registered: fake"), std::string::npos) << e;
}

TEST_F(SourceRegistryTest, GivenAnUnregisteredSource_WhenItsSectionIsLoadedAgain_ThenItIsGone) {
  register_fake_with_section();
  EXPECT_EQ(from_yaml("    fake: {gain: 2}\n").source_sections.count("fake"), 1U);
  unregister_source("fake");
  EXPECT_TRUE(registered_source_sections().empty());
  EXPECT_FALSE(find_source_section("fake").has_value());
  const std::string e = error_of("    fake: {gain: 2}\n");
  EXPECT_NE(e.find("'fake' is not a registered event source"), std::string::npos) << e;
  EXPECT_TRUE(from_yaml("").source_sections.empty());
}

TEST_F(SourceRegistryTest, GivenASectionKeyOutsideItsSourcesName_WhenRegistered_ThenInvalidArgument) {
  const SourceFactory factory = [](const DriverParams&, const std::any&) {
    return std::unique_ptr<EventSource>();
  };
  // "fake.*" keys registered as source "other": they would not sit under other.
  EXPECT_THROW(register_source("other", factory,
                               params_section(fake_section_table(), "misnamed")),
               std::invalid_argument);
  EXPECT_THROW(register_source("other", factory, SourceParamsSection{"no loader", {}, {}}),
               std::invalid_argument);
  EXPECT_FALSE(source_available("other"));
}

TEST_F(SourceRegistryTest, GivenAFakeSection_WhenTheDriversDocsAreMade_ThenTheyListItsKeysAndComment) {
  register_fake_with_section();
  const DriverParamDocs d = driver_param_docs();
  const auto has_key = [&d](const std::string& key) {
    return std::any_of(d.docs.begin(), d.docs.end(),
                       [&key](const core::ParamDoc& doc) { return doc.key == key; });
  };
  EXPECT_TRUE(has_key("source"));
  EXPECT_TRUE(has_key("synthetic.seed"));
  EXPECT_TRUE(has_key("fake.gain"));
  EXPECT_TRUE(has_key("fake.label"));
  EXPECT_EQ(d.docs.back().default_text, "plain");
  EXPECT_EQ(d.sections.back(),
            (std::pair<std::string, std::string>{"fake", "a fake source for the tests (source: fake)"}));
  const std::string yaml = driver_params_yaml();
  EXPECT_NE(yaml.find("gain: 3"), std::string::npos) << yaml;
  EXPECT_NE(driver_params_markdown().find("| `fake.gain` | `3` | x | 1..10 | how loud |"),
            std::string::npos)
      << driver_params_markdown();
  // The generated file loads back through the loader.
  core::ParamFile generated = core::ParamFile::from_string(yaml, "driver", "generated.yaml");
  const DriverParams loaded = load_driver_params(generated);
  EXPECT_EQ(std::any_cast<const FakeSectionParams&>(loaded.source_sections.at("fake")).gain, 3);
}

}  // namespace
}  // namespace evrace::driver
