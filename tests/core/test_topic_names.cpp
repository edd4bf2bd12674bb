#include <gtest/gtest.h>

#include "evrace/core/topic_names.hpp"

using evrace::core::TopicNameError;
using evrace::core::TopicNames;

TEST(TopicNames, GivenNamespace_WhenResolvingRelativeAbsoluteAndPrivate_ThenRosRulesApply) {
  TopicNames n("driver", "/drone1");
  EXPECT_EQ(n.resolve("events"), "/drone1/events");
  EXPECT_EQ(n.resolve("event_camera/events"), "/drone1/event_camera/events");
  EXPECT_EQ(n.resolve("/diagnostics"), "/diagnostics");
  EXPECT_EQ(n.resolve("~/stats"), "/drone1/driver/stats");
  EXPECT_EQ(n.resolve("~"), "/drone1/driver");
}

TEST(TopicNames, GivenRootNamespace_WhenResolving_ThenNoDoubleSlash) {
  TopicNames n("driver");
  EXPECT_EQ(n.resolve("events"), "/events");
  EXPECT_EQ(n.resolve("~/stats"), "/driver/stats");
  EXPECT_EQ(n.dds_topic("event_camera/events"), "rt/event_camera/events");
}

TEST(TopicNames, GivenRemaps_WhenResolving_ThenResolvedNamesAreRemapped) {
  TopicNames n("driver", "/drone1", {"events:=/cam0/events", "/diagnostics:=diag"});
  EXPECT_EQ(n.resolve("events"), "/cam0/events");
  EXPECT_EQ(n.resolve("/drone1/events"), "/cam0/events");  // same resolved name
  EXPECT_EQ(n.resolve("/diagnostics"), "/drone1/diag");    // `to` is resolved too
  EXPECT_EQ(n.resolve("other"), "/drone1/other");
  EXPECT_EQ(n.dds_topic("events"), "rt/cam0/events");
}

TEST(TopicNames, GivenBadNames_WhenValidated_ThenErrorQuotesTheName) {
  for (const char* bad : {"", "a//b", "a/", "9lives", "a/1b", "with space", "a-b", "~x", "/"}) {
    try {
      evrace::core::validate_topic_name(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const TopicNameError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_NO_THROW(evrace::core::validate_topic_name("a_1/b2"));
}

TEST(TopicNames, GivenBadNamespaceNodeOrRemap_WhenConstructed_ThenThrows) {
  EXPECT_THROW(TopicNames("driver", "drone1"), TopicNameError);
  EXPECT_THROW(TopicNames("driver", "/drone1/"), TopicNameError);
  EXPECT_THROW(TopicNames("1driver"), TopicNameError);
  EXPECT_THROW(TopicNames("dri-ver"), TopicNameError);
  EXPECT_THROW(TopicNames("driver", "/", {"events"}), TopicNameError);
  EXPECT_THROW(TopicNames("driver", "/", {"events:=bad name"}), TopicNameError);
}

TEST(TopicNames, GivenRelativeName_WhenConvertedToDdsDirectly_ThenRejected) {
  EXPECT_EQ(evrace::core::to_dds_topic("/a/b"), "rt/a/b");
  EXPECT_THROW(evrace::core::to_dds_topic("a/b"), TopicNameError);
}
