// The source registry: sources other than "file" and "synthetic" come from registered factories.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "evrace/core/params.hpp"
#include "evrace/driver/driver_params.hpp"
#include "evrace/driver/source_registry.hpp"

namespace evrace::driver {
namespace {

DriverParams from_yaml(const std::string& body) {
  core::ParamFile f = core::ParamFile::from_string("driver:\n  ros__parameters:\n" + body, "driver",
                                                   "registry_test.yaml");
  return load_driver_params(f);
}

// Emits `count` events one microsecond apart, with the file name and bag topic it was made from.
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

// Registers "fake" for one test and removes it again, so tests stay independent.
class SourceRegistryTest : public ::testing::Test {
 protected:
  void TearDown() override { unregister_source("fake"); }
};

TEST_F(SourceRegistryTest, GivenAnUnregisteredSource_WhenParamsLoaded_ThenParamErrorNamesKeyAndValue) {
  try {
    from_yaml("    source: fake\n    file: x.bag\n");
    FAIL() << "loaded an unregistered source";
  } catch (const core::ParamError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("registry_test.yaml"), std::string::npos) << what;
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
  register_source("fake", [&calls](const DriverParams& p) -> std::unique_ptr<EventSource> {
    ++calls;
    return std::make_unique<FakeSource>(p.file + "#" + p.bag_topic, 5);
  });
  EXPECT_TRUE(source_available("fake"));
  EXPECT_EQ(registered_sources(), std::vector<std::string>{"fake"});
  const DriverParams p = from_yaml("    source: fake\n    file: a.mcap\n    bag_topic: /cam/events\n");
  const std::unique_ptr<EventSource> source = make_source(p);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(source->name(), "fake a.mcap#/cam/events");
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
  const SourceFactory factory = [](const DriverParams&) { return std::unique_ptr<EventSource>(); };
  EXPECT_THROW(register_source("file", factory), std::invalid_argument);
  EXPECT_THROW(register_source("synthetic", factory), std::invalid_argument);
  EXPECT_THROW(register_source("", factory), std::invalid_argument);
  EXPECT_THROW(register_source("fake", SourceFactory{}), std::invalid_argument);
}

TEST_F(SourceRegistryTest, GivenAFactoryReturningNull_WhenMade_ThenParamErrorInsteadOfACrash) {
  register_source("fake", [](const DriverParams&) { return std::unique_ptr<EventSource>(); });
  DriverParams p;
  p.source = "fake";
  EXPECT_THROW(make_source(p), core::ParamError);
}

TEST_F(SourceRegistryTest, GivenABagTopicWithoutLeadingSlash_WhenLoaded_ThenParamErrorNamesIt) {
  try {
    from_yaml("    bag_topic: event_camera/events\n");
    FAIL();
  } catch (const core::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("bag_topic = 'event_camera/events'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace evrace::driver
