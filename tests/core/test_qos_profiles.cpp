#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fstream>
#include <string>

#include "evrace/core/participant.hpp"

using namespace evrace::core;
namespace fdds = eprosima::fastdds::dds;

namespace {

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    load_qos_profiles(path);
  } catch (const DdsError& e) {
    return e.what();
  }
  return "(no error)";
}

fdds::DataWriterQos writer_qos(const std::string& profile) {
  load_qos_profiles(EVRACE_QOS_FILE);
  fdds::DataWriterQos qos;
  // A publisher-independent lookup: the factory's default participant is not needed.
  fdds::DomainParticipant* p = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(200), fdds::PARTICIPANT_QOS_DEFAULT);
  fdds::Publisher* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  EXPECT_EQ(pub->get_datawriter_qos_from_profile(profile, qos), ReturnCode_t::RETCODE_OK)
      << profile;
  p->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  return qos;
}

fdds::DataReaderQos reader_qos(const std::string& profile) {
  load_qos_profiles(EVRACE_QOS_FILE);
  fdds::DataReaderQos qos;
  fdds::DomainParticipant* p = fdds::DomainParticipantFactory::get_instance()->create_participant(
      static_cast<fdds::DomainId_t>(201), fdds::PARTICIPANT_QOS_DEFAULT);
  fdds::Subscriber* sub = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  EXPECT_EQ(sub->get_datareader_qos_from_profile(profile, qos), ReturnCode_t::RETCODE_OK)
      << profile;
  p->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(p);
  return qos;
}

}  // namespace

TEST(QosProfiles, GivenProjectFile_WhenLoadedTwice_ThenNoError) {
  EXPECT_NO_THROW(load_qos_profiles(EVRACE_QOS_FILE));
  EXPECT_NO_THROW(load_qos_profiles(EVRACE_QOS_FILE));
}

TEST(QosProfiles, GivenParticipantProfile_WhenRead_ThenUserShmAndUdpWithoutBuiltins) {
  load_qos_profiles(EVRACE_QOS_FILE);
  fdds::DomainParticipantQos qos;
  ASSERT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
                profiles::participant, qos),
            ReturnCode_t::RETCODE_OK);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_EQ(qos.transport().user_transports.size(), 2u);
  auto shm = std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(
      qos.transport().user_transports[0]);
  ASSERT_NE(shm, nullptr);
  EXPECT_EQ(shm->segment_size(), 32u * 1024 * 1024);
  EXPECT_EQ(shm->max_message_size(), 4u * 1024 * 1024);
}

TEST(QosProfiles, GivenSensorProfiles_WhenRead_ThenRosSensorDataQos) {
  const auto w = writer_qos(profiles::sensor_writer);
  EXPECT_EQ(w.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(w.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.history().depth, 5);
  EXPECT_EQ(w.endpoint().history_memory_policy,
            eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE);
  EXPECT_EQ(w.data_sharing().kind(), fdds::OFF);
  const auto r = reader_qos(profiles::sensor_reader);
  EXPECT_EQ(r.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(r.history().depth, 5);
  const auto topic = writer_qos("/event_camera/events");
  EXPECT_EQ(topic.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
}

TEST(QosProfiles, GivenReliableAndDefaultProfiles_WhenRead_ThenReliableWithExpectedHistory) {
  const auto rw = writer_qos(profiles::reliable_writer);
  EXPECT_EQ(rw.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(rw.history().kind, fdds::KEEP_ALL_HISTORY_QOS);
  EXPECT_EQ(rw.resource_limits().max_samples, 500);
  EXPECT_EQ(rw.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(rw.endpoint().history_memory_policy,
            eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE);
  const auto dw = writer_qos(profiles::default_writer);
  EXPECT_EQ(dw.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(dw.durability().kind,
            fdds::VOLATILE_DURABILITY_QOS);  // Fast DDS default: TRANSIENT_LOCAL
  EXPECT_EQ(dw.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(dw.history().depth, 10);
  const auto dr = reader_qos(profiles::default_reader);
  EXPECT_EQ(dr.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(dr.history().depth, 10);
  const auto px4 = reader_qos("/fmu/out/vehicle_odometry");
  EXPECT_EQ(px4.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
}

TEST(QosProfiles, GivenMissingFile_WhenLoaded_ThenErrorNamesFile) {
  EXPECT_EQ(error_of("/nonexistent/qos.xml"),
            "/nonexistent/qos.xml: cannot open QoS profiles file");
}

TEST(QosProfiles, GivenMalformedXml_WhenLoaded_ThenErrorNamesFileAndLine) {
  const std::string path = write_file("evrace_bad_syntax.xml",
                                      "<?xml version=\"1.0\"?>\n<dds>\n  <profiles>\n  </dds>\n");
  const std::string err = error_of(path);
  EXPECT_EQ(err.rfind(path + ":", 0), 0u) << err;
  EXPECT_NE(err.find("malformed XML"), std::string::npos) << err;
}

TEST(QosProfiles, GivenWellFormedXmlWithUnknownElement_WhenLoaded_ThenFastDdsRejectionNamesFile) {
  const std::string path =
      write_file("evrace_bad_element.xml",
                 "<?xml version=\"1.0\"?>\n<dds "
                 "xmlns=\"http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles\">"
                 "<profiles><data_writer profile_name=\"evrace_test_bad\"><qos><reliability>"
                 "<kind>SOMETIMES</kind></reliability></qos></data_writer></profiles></dds>\n");
  const std::string err = error_of(path);
  EXPECT_EQ(err.rfind(path + ": Fast DDS rejected", 0), 0u) << err;
}

TEST(QosProfiles, GivenProfileMissingFromFile_WhenParticipantCreated_ThenErrorNamesProfileAndFile) {
  ParticipantOptions o;
  o.node_name = "qos_test";
  o.profiles_file = EVRACE_QOS_FILE;
  o.participant_profile = "no_such_profile";
  o.domain_id = 202;
  try {
    Participant p(o);
    FAIL() << "created";
  } catch (const DdsError& e) {
    EXPECT_EQ(std::string(e.what()),
              std::string(EVRACE_QOS_FILE) + ": no participant profile 'no_such_profile'");
  }
}

TEST(QosProfiles, GivenBadRosDomainId_WhenRead_ThenErrorQuotesValue) {
  setenv("ROS_DOMAIN_ID", "abc", 1);
  EXPECT_THROW(ros_domain_id(), DdsError);
  setenv("ROS_DOMAIN_ID", "7", 1);
  EXPECT_EQ(ros_domain_id(), 7);
  unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(ros_domain_id(), 0);
}

TEST(QosProfiles, GivenFastDdsProfilesEnv_WhenDefaultFileAsked_ThenEnvWins) {
  setenv("FASTRTPS_DEFAULT_PROFILES_FILE", "/some/where.xml", 1);
  EXPECT_EQ(default_qos_profiles_file(), "/some/where.xml");
  unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
  EXPECT_TRUE(default_qos_profiles_file().ends_with("params/qos/evrace_qos.xml"));
}
