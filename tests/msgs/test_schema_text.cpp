// The ROS 2 .msg texts (bag schemas) agree with the IDL (wire layout), and ros2msg_schema
// concatenates dependencies exactly as ros2 bag does.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "evrace/msgs/schemas.hpp"
#include "msg_definition.hpp"

namespace evrace::msgs::test {
namespace {

const std::string kSeparator(80, '=');

struct PkgName {
  std::string package;
  std::string name;
};

PkgName split(const std::string& ros_type)  // "pkg/msg/T" or "pkg/T"
{
  const auto a = ros_type.find('/');
  const auto b = ros_type.rfind('/');
  return {ros_type.substr(0, a), ros_type.substr(b + 1)};
}

std::string read_file(const std::string& path)
{
  std::ifstream in(path);
  if (!in) {
    throw std::runtime_error("cannot open " + path);
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool same_default(const std::string& a, const std::string& b)
{
  if (a.empty() || b.empty()) {
    return a == b;
  }
  return std::strtod(a.c_str(), nullptr) == std::strtod(b.c_str(), nullptr);
}

TEST(SchemaText, GivenEveryType_WhenMsgAndIdlAreParsed_ThenFieldsAndConstantsAgree)
{
  for (const auto& type : ros2_type_names()) {
    SCOPED_TRACE(type);
    const auto [pkg, name] = split(type);
    const TypeDef msg = parse_msg(*ros2msg_text(type), pkg);
    const TypeDef idl = parse_idl(read_file(std::string(EVRACE_IDL_DIR) + "/" + pkg + "/msg/" + name + ".idl"), name);
    ASSERT_EQ(msg.fields.size(), idl.fields.size());
    for (std::size_t i = 0; i < msg.fields.size(); ++i) {
      const auto& m = msg.fields[i];
      const auto& d = idl.fields[i];
      EXPECT_EQ(m.name, d.name) << "field " << i;
      EXPECT_EQ(m.type, d.type) << m.name;
      EXPECT_EQ(m.is_array, d.is_array) << m.name;
      EXPECT_EQ(m.array_size, d.array_size) << m.name;
      EXPECT_TRUE(same_default(m.default_value, d.default_value))
          << m.name << ": .msg default \"" << m.default_value << "\", IDL \"" << d.default_value << "\"";
    }
    ASSERT_EQ(msg.constants.size(), idl.constants.size());
    for (std::size_t i = 0; i < msg.constants.size(); ++i) {
      EXPECT_EQ(msg.constants[i].name, idl.constants[i].name);
      EXPECT_EQ(msg.constants[i].type, idl.constants[i].type) << msg.constants[i].name;
      EXPECT_EQ(msg.constants[i].value, idl.constants[i].value) << msg.constants[i].name;
    }
  }
}

TEST(SchemaText, GivenMsgParser_WhenGivenKnownShapes_ThenItReadsThem)
{
  const TypeDef def = parse_msg("# comment\nbyte OK=0\nfloat64[36] covariance\nPose pose # trailing\n"
                                "uint8[] data\nfloat64 w 1\n",
                                "geometry_msgs");
  ASSERT_EQ(def.constants.size(), 1U);
  EXPECT_EQ(def.constants[0].type, "byte");
  EXPECT_EQ(def.constants[0].value, "0");
  ASSERT_EQ(def.fields.size(), 4U);
  EXPECT_EQ(def.fields[0].array_size, 36U);
  EXPECT_EQ(def.fields[1].type, "geometry_msgs/Pose");
  EXPECT_TRUE(def.fields[2].is_array);
  EXPECT_FALSE(def.fields[2].array_size.has_value());
  EXPECT_EQ(def.fields[3].default_value, "1");
  EXPECT_THROW(parse_msg("float64\n", "p"), std::runtime_error);
}

TEST(SchemaText, GivenEventPacket_WhenSchemaBuilt_ThenItIsTheRosbag2ConcatenationExactly)
{
  const std::string expected =
      "std_msgs/Header header\nuint32 height\nuint32 width\nuint64 seq\nuint64 time_base\n"
      "string encoding\nbool is_bigendian\nuint8[] events\n"
      "\n" + kSeparator + "\nMSG: std_msgs/Header\n"
      "builtin_interfaces/Time stamp\nstring frame_id\n"
      "\n" + kSeparator + "\nMSG: builtin_interfaces/Time\n"
      "int32 sec\nuint32 nanosec\n";
  EXPECT_EQ(ros2msg_schema("event_camera_msgs/msg/EventPacket"), expected);
}

std::vector<std::string> msg_headers(const std::string& schema)
{
  std::vector<std::string> names;
  const std::string marker = kSeparator + "\nMSG: ";
  for (auto pos = schema.find(marker); pos != std::string::npos; pos = schema.find(marker, pos + 1)) {
    const auto start = pos + marker.size();
    names.push_back(schema.substr(start, schema.find('\n', start) - start));
  }
  return names;
}

TEST(SchemaText, GivenOdometry_WhenSchemaBuilt_ThenDependenciesAreDepthFirstSortedAndOnce)
{
  const std::vector<std::string> expected{
      "geometry_msgs/PoseWithCovariance", "geometry_msgs/Pose", "geometry_msgs/Point",
      "geometry_msgs/Quaternion", "geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist",
      "geometry_msgs/Vector3", "std_msgs/Header", "builtin_interfaces/Time"};
  EXPECT_EQ(msg_headers(ros2msg_schema("nav_msgs/msg/Odometry")), expected);
}

TEST(SchemaText, GivenEveryType_WhenSchemaBuilt_ThenItHoldsEachDependencyTextOnce)
{
  for (const auto& type : ros2_type_names()) {
    SCOPED_TRACE(type);
    // Transitive closure from the parsed .msg fields (independent of ros2msg_dependencies).
    std::set<std::string> closure;
    std::function<void(const std::string&)> visit = [&](const std::string& t) {
      const std::string pkg = split(t).package;  // t is "pkg/msg/T" or "pkg/T"
      for (const auto& f : parse_msg(*ros2msg_text(t), pkg).fields) {
        if (f.type.find('/') != std::string::npos && closure.insert(f.type).second) {
          visit(f.type);
        }
      }
    };
    visit(type);

    const std::string schema = ros2msg_schema(type);
    const auto headers = msg_headers(schema);
    EXPECT_EQ(std::set<std::string>(headers.begin(), headers.end()), closure);
    EXPECT_EQ(headers.size(), closure.size()) << "a dependency appears twice";

    // Splitting on the separators gives back each type's own text verbatim.
    const std::string own = std::string(*ros2msg_text(type));
    EXPECT_EQ(schema.substr(0, own.size()), own);
    for (const auto& dep : headers) {
      const std::string block = "\n" + kSeparator + "\nMSG: " + dep + "\n" + std::string(*ros2msg_text(dep));
      EXPECT_NE(schema.find(block), std::string::npos) << dep;
    }
  }
}

TEST(SchemaText, GivenUnknownType_WhenSchemaRequested_ThenInvalidArgumentNamesIt)
{
  EXPECT_FALSE(ros2msg_text("nope_msgs/msg/Nope").has_value());
  EXPECT_FALSE(ros2msg_text("not a type").has_value());
  try {
    (void)ros2msg_schema("nope_msgs/msg/Nope");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nope_msgs/msg/Nope"), std::string::npos) << e.what();
  }
}

TEST(SchemaText, GivenShortFormAndOldEventArrayName_WhenLookedUp_ThenSameTextAsEventPacket)
{
  const auto packet = ros2msg_text("event_camera_msgs/msg/EventPacket");
  ASSERT_TRUE(packet.has_value());
  EXPECT_EQ(ros2msg_text("event_camera_msgs/EventPacket"), packet);
  EXPECT_EQ(ros2msg_text("event_array_msgs/msg/EventArray"), packet);
  EXPECT_EQ(ros2msg_schema("event_array_msgs/msg/EventArray"), ros2msg_schema("event_camera_msgs/msg/EventPacket"));
}

TEST(SchemaText, GivenMsgText_WhenDependenciesScanned_ThenPrimitivesAndConstantsAreSkipped)
{
  const auto deps = ros2msg_dependencies(
      "# Header header\nbyte OK=0\nuint8[] data\nPose pose\nstd_msgs/Header header\nPose[3] more\n"
      "string<=8 short_name\nKeyValue[] values\n",
      "geometry_msgs");
  const std::vector<std::string> expected{"geometry_msgs/KeyValue", "geometry_msgs/Pose", "std_msgs/Header"};
  EXPECT_EQ(deps, expected);
}

}  // namespace
}  // namespace evrace::msgs::test
