// config/dds/PROFILE.xml as Fast DDS reads it gives the sizing jig's participants use
// (but the flow controller, which Fast DDS 2.9's XML cannot describe: a comment says it).
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>
#include <jig/link/sizing.h>

#include <cstring>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

namespace jig::dds {
namespace {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::xmlparser::XMLP_ret;
using eprosima::fastrtps::xmlparser::XMLProfileManager;

TEST(LinkProfilesXmlTest, FastDdsReadsTheShippedProfilesAsTheTableSaysThem) {
  for (const std::string name : {"drc-bad", "acoustic"}) {
    const auto& profile = link::FindLinkProfile(name);
    const std::string path = std::string(JIG_SOURCE_DIR) + "/config/dds/" + name + ".xml";
    ASSERT_EQ(XMLProfileManager::loadXMLFile(path), XMLP_ret::XML_OK) << path;
    for (link::Side side : {link::Side::kRobot, link::Side::kOperator}) {
      for (link::Role role : link::AllRoles()) {
        const auto s = link::SizeForLink(profile, side, role);
        const std::string id =
            "jig." + name + "." + link::SideName(side) + "." + link::RoleName(role);
        DomainParticipantQos qos;
        ASSERT_EQ(
            DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(id, qos),
            ReturnCode_t::RETCODE_OK)
            << id;
        const auto& discovery = qos.wire_protocol().builtin.discovery_config;
        EXPECT_DOUBLE_EQ(discovery.leaseDuration.to_ns() * 1e-9, s.lease_s) << id;
        EXPECT_DOUBLE_EQ(discovery.leaseDuration_announcementperiod.to_ns() * 1e-9, s.announce_s)
            << id;
        EXPECT_FALSE(qos.transport().use_builtin_transports) << id;
      }
    }
    const auto s = link::SizeForLink(profile, link::Side::kRobot, link::Role::kExecutor);
    for (const auto& p : s.priorities) {
      eprosima::fastrtps::PublisherAttributes w;
      ASSERT_EQ(XMLProfileManager::fillPublisherAttributes("jig." + name + ".writer." + p.topic, w),
                XMLP_ret::XML_OK)
          << p.topic;
      EXPECT_DOUBLE_EQ(w.times.heartbeatPeriod.to_ns() * 1e-9, s.heartbeat_s);
      EXPECT_DOUBLE_EQ(w.times.nackSupressionDuration.to_ns() * 1e-9, s.nack_suppression_s);
      EXPECT_EQ(w.qos.m_publishMode.kind,
                eprosima::fastrtps::PublishModeQosPolicyKind::ASYNCHRONOUS_PUBLISH_MODE);
      const auto* priority = eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(
          w.properties, "fastdds.sfc.priority");
      ASSERT_NE(priority, nullptr) << p.topic;
      EXPECT_EQ(*priority, std::to_string(p.priority)) << p.topic;
    }
    eprosima::fastrtps::SubscriberAttributes r;
    ASSERT_EQ(XMLProfileManager::fillSubscriberAttributes("jig." + name + ".reader", r),
              XMLP_ret::XML_OK);
    EXPECT_DOUBLE_EQ(r.times.initialAcknackDelay.to_ns() * 1e-9, s.initial_acknack_s);
    EXPECT_DOUBLE_EQ(r.times.heartbeatResponseDelay.to_ns() * 1e-9, s.heartbeat_response_s);
  }
}

}  // namespace
}  // namespace jig::dds
