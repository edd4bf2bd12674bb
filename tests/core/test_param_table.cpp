// ParamTable: loading validates from the table, present keys are recorded, the generated YAML
// reads back to the defaults, values are quoted where YAML would misread them, model-supplied
// keys are comments, and the Markdown table lists every key.
#include <gtest/gtest.h>

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "evrace/core/param_table.hpp"

namespace evrace::core {
namespace {

enum class Shape { Round, Square };

struct Inner {
  double gain = 0.1;  // not exact in binary: the text must still read back to the same double
  unsigned long count = 4;
};

struct Toy {
  int window = 10'000;
  double rate = 1.0;
  float scale = 0.3f;
  bool loop = false;
  std::string mode = "pad";
  std::string path;          // empty: must be quoted
  std::string word = "yes";  // a YAML bool word: must be quoted
  std::vector<std::string> topics{"/a", "/b c"};
  std::vector<double> gains{0.5, 2.0};
  long seed = -1;
  Shape shape = Shape::Square;
  Inner inner;
  double big = 1.5e19;
};

const ParamTable<Toy>& toy_table() {
  static const ParamTable<Toy> table = [] {
    ParamTable<Toy> t("toy", "Toy node.\nSecond line.");
    t.add("window", &Toy::window, "events", Range{1, 1'000'000}, "events per window").from_model();
    t.add("rate", &Toy::rate, "x", Range{0.001, 1000}, "speed factor");
    t.add("scale", &Toy::scale, "", Range{0, 1}, "a float");
    t.add("loop", &Toy::loop, "", "restart at the end");
    t.add("mode", &Toy::mode, "", Choices{"pad", "resize"}, "plane mapping");
    t.add("path", &Toy::path, "", "a file; \"\" = none");
    t.add("word", &Toy::word, "", "free text | with a pipe");
    t.add("topics", &Toy::topics, "", "ROS names");
    t.add("gains", &Toy::gains, "", Range{0, 10}, "per channel");
    t.add("seed", &Toy::seed, "", Range{-1, 9.2e18}, "-1 = random");
    t.add_enum("shape", &Toy::shape,
               std::vector<std::pair<Shape, std::string>>{{Shape::Round, "round"},
                                                          {Shape::Square, "square"}},
               "gate shape");
    t.section("inner", "a nested map");
    t.add("inner.gain", member_path(&Toy::inner, &Inner::gain), "", Range{0, 1}, "nested");
    t.add(
        "inner.count", [](Toy & c) -> auto& { return c.inner.count; }, "", Range{1, 64},
        "nested by lambda, with a description long enough to be wrapped onto a second comment "
        "line in the generated file");
    t.add("big", &Toy::big, "", Range{0, 1e20}, "exponent notation");
    return t;
  }();
  return table;
}

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ParamError& e) {
    return e.what();
  }
  return "(no error)";
}

Toy load_text(const std::string& yaml, std::set<std::string>* present = nullptr) {
  ParamFile f = ParamFile::from_string(yaml, "toy", "toy.yaml");
  Toy c = toy_table().load(f, present);
  f.finish();
  return c;
}

TEST(ParamTable, GivenGeneratedYaml_WhenLoaded_ThenEveryFieldEqualsTheDefault) {
  std::set<std::string> present;
  const Toy c = load_text(toy_table().yaml(), &present);
  const Toy d;
  EXPECT_EQ(c.window, d.window);
  EXPECT_EQ(c.rate, d.rate);
  EXPECT_EQ(c.scale, d.scale);
  EXPECT_EQ(c.loop, d.loop);
  EXPECT_EQ(c.mode, d.mode);
  EXPECT_EQ(c.path, d.path);
  EXPECT_EQ(c.word, d.word);
  EXPECT_EQ(c.topics, d.topics);
  EXPECT_EQ(c.gains, d.gains);
  EXPECT_EQ(c.seed, d.seed);
  EXPECT_EQ(c.shape, d.shape);
  EXPECT_EQ(c.inner.gain, d.inner.gain);
  EXPECT_EQ(c.inner.count, d.inner.count);
  EXPECT_EQ(c.big, d.big);
  // Every key but the model-supplied one is written as a value.
  EXPECT_EQ(present.size(), toy_table().docs().size() - 1);
  EXPECT_EQ(present.count("window"), 0u);
}

TEST(ParamTable, GivenTheTable_WhenYamlGenerated_ThenLayoutCommentsAndQuotingAreStable) {
  const std::string y = toy_table().yaml();
  EXPECT_EQ(y, toy_table().yaml());  // deterministic
  EXPECT_EQ(y.rfind("# Toy node.\n# Second line.\ntoy:\n  ros__parameters:\n", 0), 0u) << y;
  EXPECT_NE(y.find("    # window: 10000             # [events] events per window; range 1..1e6 "
                   "(default: the model\n                                # file's)\n"),
            std::string::npos)
      << y;
  EXPECT_NE(y.find("    rate: 1.0                   # [x] speed factor; range 0.001..1000\n"),
            std::string::npos)
      << y;
  EXPECT_NE(y.find("    mode: pad                   # plane mapping; pad | resize\n"),
            std::string::npos)
      << y;
  EXPECT_NE(y.find("    path: \"\""), std::string::npos) << y;
  EXPECT_NE(y.find("    word: \"yes\""), std::string::npos) << y;
  EXPECT_NE(y.find("    topics: [/a, \"/b c\"]"), std::string::npos) << y;
  EXPECT_NE(y.find("    scale: 0.3 "), std::string::npos) << y;
  EXPECT_NE(y.find("    shape: square               # gate shape; round | square\n"),
            std::string::npos)
      << y;
  EXPECT_NE(y.find("    inner:                      # a nested map\n      gain: 0.1"),
            std::string::npos)
      << y;
  EXPECT_NE(y.find("range 1..64\n"), std::string::npos) << y;  // wrapped, not cut
  EXPECT_NE(y.find("range 0..1e20"), std::string::npos) << y;
  for (std::size_t start = 0, end; start < y.size(); start = end + 1) {
    end = y.find('\n', start);
    EXPECT_LE(end - start, 100u) << y.substr(start, end - start);
  }
}

TEST(ParamTable, GivenTheTable_WhenMarkdownGenerated_ThenOneRowPerKey) {
  const std::string md = toy_table().markdown();
  EXPECT_EQ(md.rfind("| key | default | unit | range | description |\n|---|---|---|---|---|\n", 0),
            0u)
      << md;
  EXPECT_NE(md.find("| `window` | `10000` | events | 1..1e6 | events per window (default: the "
                    "model file's) |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| `mode` | `pad` |  | `pad`, `resize` | plane mapping |\n"), std::string::npos)
      << md;
  EXPECT_NE(md.find("free text \\| with a pipe"), std::string::npos) << md;
  EXPECT_NE(md.find("| `inner.count` | `4` |"), std::string::npos) << md;
}

TEST(ParamTable, GivenOutOfRangeValue_WhenLoaded_ThenErrorNamesKeyAndValue) {
  EXPECT_EQ(error_of([] { load_text("toy:\n  ros__parameters:\n    rate: 5000\n"); }),
            "toy.yaml: toy.rate = 5000 is out of range [0.001, 1000]");
  EXPECT_EQ(error_of([] { load_text("toy:\n  ros__parameters:\n    inner: {count: 0}\n"); }),
            "toy.yaml: toy.inner.count = 0 is out of range [1, 64]");
  EXPECT_EQ(error_of([] { load_text("toy:\n  ros__parameters:\n    gains: [1, 11]\n"); }),
            "toy.yaml: toy.gains = [1, 11] is out of range [0, 10]");
}

TEST(ParamTable, GivenWrongChoice_WhenLoaded_ThenErrorNamesKeyAndValue) {
  EXPECT_EQ(error_of([] { load_text("toy:\n  ros__parameters:\n    mode: stretch\n"); }),
            "toy.yaml: toy.mode = stretch is not one of: pad, resize");
  EXPECT_EQ(error_of([] { load_text("toy:\n  ros__parameters:\n    shape: oval\n"); }),
            "toy.yaml: toy.shape = oval is not one of: round, square");
}

TEST(ParamTable, GivenModelSuppliedKeyWritten_WhenLoaded_ThenAcceptedAndRecordedAsPresent) {
  std::set<std::string> present;
  const Toy c =
      load_text("toy:\n  ros__parameters:\n    window: 5000\n    shape: round\n", &present);
  EXPECT_EQ(c.window, 5000);
  EXPECT_EQ(c.shape, Shape::Round);
  EXPECT_EQ(present, (std::set<std::string>{"window", "shape"}));
}

TEST(ParamTable, GivenUnknownKey_WhenFinished_ThenStillAnError) {
  EXPECT_NE(error_of([] {
              load_text("toy:\n  ros__parameters:\n    windw: 5\n");
            }).find("unknown parameter 'windw'"),
            std::string::npos);
}

TEST(ParamTable, GivenBadDeclarations_ThenLogicErrors) {
  ParamTable<Toy> twice("toy");
  twice.add("rate", &Toy::rate, "", Range{0, 1}, "a");
  EXPECT_THROW(twice.add("rate", &Toy::rate, "", Range{0, 1}, "b"), std::logic_error);

  ParamTable<Toy> split("toy");  // inner.* keys not together: the YAML would repeat "inner:"
  split.add("inner.gain", member_path(&Toy::inner, &Inner::gain), "", Range{0, 1}, "a");
  split.add("rate", &Toy::rate, "", Range{0, 1}, "b");
  split.add("inner.count", member_path(&Toy::inner, &Inner::count), "", Range{1, 64}, "c");
  EXPECT_THROW(split.yaml(), std::logic_error);
}

}  // namespace
}  // namespace evrace::core
