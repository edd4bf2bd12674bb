#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "evrace/core/params.hpp"

using evrace::core::ParamError;
using evrace::core::ParamFile;
using evrace::core::Range;

namespace {

// A component's struct: the defaults live here only.
struct DetectorConfig {
  int window_events = 10'000;
  double nms_iou = 0.1;
  bool use_gru = true;
  std::string mode = "sparse";
  std::vector<double> gains{1.0, 2.0};
  unsigned long queue = 4;
};

const char* kValid = R"(
/**:
  ros__parameters:
    use_sim_time: false
detector:
  ros__parameters:
    window_events: 20000   # [events] 1..1e6
    nms: {iou: 0.25}
    use_gru: false
    mode: dense
    gains: [0.5, 1.5, 2]
)";

void read_all(ParamFile& f, DetectorConfig& c) {
  f.get("window_events", c.window_events, Range{1, 1'000'000});
  f.get("nms.iou", c.nms_iou, Range{0, 1});
  f.get("use_gru", c.use_gru);
  f.get("mode", c.mode, {"sparse", "dense"});
  f.get("gains", c.gains);
  f.get("queue", c.queue, Range{1, 64});
}

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ParamError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Params, GivenValidFile_WhenRead_ThenFieldsFilledAndMissingKeysKeepDefaults) {
  ParamFile f = ParamFile::from_string(kValid, "detector", "params/detector.yaml");
  DetectorConfig c;
  read_all(f, c);
  EXPECT_NO_THROW(f.finish());
  EXPECT_EQ(c.window_events, 20000);
  EXPECT_DOUBLE_EQ(c.nms_iou, 0.25);
  EXPECT_FALSE(c.use_gru);
  EXPECT_EQ(c.mode, "dense");
  EXPECT_EQ(c.gains, (std::vector<double>{0.5, 1.5, 2.0}));
  EXPECT_EQ(c.queue, 4u);  // absent: default kept
}

TEST(Params, GivenFileOnDisk_WhenLoaded_ThenSourceIsThePath) {
  const std::string path = testing::TempDir() + "evrace_params_disk.yaml";
  std::ofstream(path) << kValid;
  ParamFile f = ParamFile::load(path, "detector");
  EXPECT_EQ(f.source(), path);
  int w = 0;
  EXPECT_TRUE(f.get("window_events", w));
  EXPECT_EQ(w, 20000);
}

TEST(Params, GivenMissingFile_WhenLoaded_ThenErrorNamesFile) {
  EXPECT_NE(error_of([] {
              ParamFile::load("/nonexistent/x.yaml", "detector");
            }).find("/nonexistent/x.yaml: cannot open"),
            std::string::npos);
}

TEST(Params, GivenUnknownKey_WhenFinished_ThenErrorNamesKeyFileAndNode) {
  ParamFile f = ParamFile::from_string("detector:\n  ros__parameters:\n    windw_events: 3\n",
                                       "detector", "params/x.yaml");
  DetectorConfig c;
  read_all(f, c);
  EXPECT_EQ(error_of([&] { f.finish(); }),
            "unknown parameter 'windw_events' in params/x.yaml (node detector)");
}

TEST(Params, GivenWildcardOnlyKey_WhenNotRead_ThenFinishAccepts) {
  ParamFile f = ParamFile::from_string(kValid, "detector", "p.yaml");
  DetectorConfig c;
  read_all(f, c);  // use_sim_time (from /**) is never read
  EXPECT_NO_THROW(f.finish());
}

TEST(Params, GivenOutOfRangeValue_WhenRead_ThenErrorNamesFileKeyValueAndRange) {
  ParamFile f = ParamFile::from_string("detector:\n  ros__parameters:\n    window_events: -3\n",
                                       "detector", "params/detector.yaml");
  int w = 0;
  EXPECT_EQ(error_of([&] {
              f.get("window_events", w, Range{1, 1'000'000});
            }),
            "params/detector.yaml: detector.window_events = -3 is out of range [1, 1000000]");
}

TEST(Params, GivenWrongTypes_WhenRead_ThenErrorsNameTheExpectedType) {
  ParamFile f = ParamFile::from_string(
      "detector:\n  ros__parameters:\n    a: abc\n    b: 1.5\n    c: 3\n    d: [1, x]\n"
      "    e: maybe\n    f: {x: 1}\n    g: 99999999999\n    h: -1\n",
      "detector", "d.yaml");
  int i = 0;
  double d = 0;
  std::string s;
  std::vector<double> v;
  bool b = false;
  unsigned u = 0;
  EXPECT_EQ(error_of([&] { f.get("a", i); }),
            "d.yaml: detector.a = abc has the wrong type (expected an integer)");
  EXPECT_EQ(error_of([&] { f.get("b", i); }),
            "d.yaml: detector.b = 1.5 has the wrong type (expected an integer)");
  EXPECT_NE(error_of([&] { f.get("c", s); }).find("expected a string"), std::string::npos);
  EXPECT_EQ(error_of([&] { f.get("d", v); }),
            "d.yaml: detector.d = [1, x] has the wrong type (expected a number)");
  EXPECT_NE(error_of([&] { f.get("e", b); }).find("detector.e = maybe has the wrong type"),
            std::string::npos);
  // A nested map is flattened: "f" itself does not exist, "f.x" does.
  EXPECT_FALSE(f.get("f", d));
  EXPECT_TRUE(f.get("f.x", d));
  EXPECT_NE(error_of([&] { f.get("g", i); }).find("does not fit"), std::string::npos);
  EXPECT_NE(error_of([&] { f.get("h", u); }).find("detector.h = -1 does not fit"),
            std::string::npos);
}

TEST(Params, GivenQuotedNumber_WhenReadAsString_ThenAccepted) {
  ParamFile f = ParamFile::from_string("n:\n  ros__parameters:\n    id: '42'\n", "n", "q.yaml");
  std::string s;
  EXPECT_TRUE(f.get("id", s));
  EXPECT_EQ(s, "42");
  int i = 0;
  EXPECT_THROW(f.get("id", i), ParamError);  // quoted: text, not a number
}

TEST(Params, GivenStringNotInAllowedSet_WhenRead_ThenErrorListsChoices) {
  ParamFile f = ParamFile::from_string("n:\n  ros__parameters:\n    mode: fast\n", "n", "m.yaml");
  std::string s;
  EXPECT_EQ(error_of([&] {
              f.get("mode", s, {"sparse", "dense"});
            }),
            "m.yaml: n.mode = fast is not one of: sparse, dense");
}

TEST(Params, GivenYamlSyntaxError_WhenLoaded_ThenErrorHasLineAndColumn) {
  const std::string err = error_of([] {
    ParamFile::from_string("detector:\n  ros__parameters:\n    a: [1, 2\n    b: 3\n", "detector",
                           "params/bad.yaml");
  });
  EXPECT_NE(err.find("params/bad.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("YAML syntax error"), std::string::npos) << err;
  // line:column after the file name, 1-based
  EXPECT_TRUE(err.rfind("params/bad.yaml:4:", 0) == 0 || err.rfind("params/bad.yaml:3:", 0) == 0)
      << err;
}

TEST(Params, GivenFileWithoutTheNode_WhenLoaded_ThenErrorListsNodesFound) {
  EXPECT_EQ(error_of([] {
              ParamFile::from_string("planner:\n  ros__parameters: {a: 1}\n", "detector", "p.yaml");
            }),
            "p.yaml: no parameters for node 'detector' (the file has: planner)");
}

TEST(Params, GivenNodeWithoutRosParameters_WhenLoaded_ThenLayoutError) {
  EXPECT_NE(error_of([] {
              ParamFile::from_string("detector:\n  a: 1\n", "detector", "p.yaml");
            }).find("must hold exactly one key, 'ros__parameters'"),
            std::string::npos);
}

TEST(Params, GivenSlashedAndNamespacedNodeNames_WhenLoaded_ThenTheyMatch) {
  for (const char* key : {"/detector", "/drone1/detector", "/**/detector"}) {
    ParamFile f = ParamFile::from_string(std::string(key) + ":\n  ros__parameters: {a: 7}\n",
                                         "detector", "p.yaml");
    int a = 0;
    EXPECT_TRUE(f.get("a", a)) << key;
    EXPECT_EQ(a, 7) << key;
  }
}

TEST(Params, GivenOverrides_WhenApplied_ThenTheyWinOverFileAndTyposAreCaught) {
  ParamFile f = ParamFile::from_string(kValid, "detector", "params/detector.yaml");
  f.apply_overrides({"window_events:=500", "gains:=[3, 4]", "nms:={iou: 0.5}"});
  DetectorConfig c;
  read_all(f, c);
  EXPECT_EQ(c.window_events, 500);
  EXPECT_EQ(c.gains, (std::vector<double>{3.0, 4.0}));
  EXPECT_DOUBLE_EQ(c.nms_iou, 0.5);
  EXPECT_NO_THROW(f.finish());
  f.apply_overrides({"nms.iou:=0.75", "mode:='dense'"});
  read_all(f, c);
  EXPECT_DOUBLE_EQ(c.nms_iou, 0.75);

  ParamFile g = ParamFile::empty("detector");
  g.apply_overrides({"window_event:=5"});
  read_all(g, c);
  EXPECT_EQ(error_of([&] { g.finish(); }),
            "unknown parameter 'window_event' in -p override (node detector)");
  EXPECT_NE(error_of([&] { g.apply_overrides({"novalue"}); }).find("expected key:=value"),
            std::string::npos);
}

TEST(Params, GivenOverrideOutOfRange_WhenRead_ThenErrorNamesOverride) {
  ParamFile f = ParamFile::empty("detector");
  f.apply_overrides({"window_events:=0"});
  int w = 0;
  EXPECT_EQ(error_of([&] {
              f.get("window_events", w, Range{1, 10});
            }),
            "-p override: detector.window_events = 0 is out of range [1, 10]");
}
