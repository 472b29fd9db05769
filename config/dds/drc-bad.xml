<?xml version="1.0" encoding="UTF-8" ?>
<!-- jig's Fast DDS settings for the drc-bad link, generated from link::SizeForLink
     (jig-link --dds-profiles DIR writes them; a test keeps this file identical). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>jig.drc-bad.udp</transport_id>
        <type>UDPv4</type>
        <maxMessageSize>1400</maxMessageSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="jig.drc-bad.robot.executor">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>14</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>3</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1402 bytes every 374 ms -->
    </participant>
    <participant profile_name="jig.drc-bad.robot.planner">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>14</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>3</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1401 bytes every 934 ms -->
    </participant>
    <participant profile_name="jig.drc-bad.robot.world">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>14</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>3</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1400 bytes every 1867 ms -->
    </participant>
    <participant profile_name="jig.drc-bad.robot.store">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>14</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>3</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1400 bytes every 3734 ms -->
    </participant>
    <participant profile_name="jig.drc-bad.robot.client">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>14</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>3</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1400 bytes every 1245 ms -->
    </participant>
    <participant profile_name="jig.drc-bad.robot.other">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>14</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>3</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1400 bytes every 1245 ms -->
    </participant>
    <participant profile_name="jig.drc-bad.robot.bridge">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>20</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>5</sec><nanosec>0</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1402 bytes every 187 ms -->
    </participant>
    <participant profile_name="jig.drc-bad.operator.executor">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>14</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>3</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1400 bytes every 1867 ms -->
    </participant>
    <participant profile_name="jig.drc-bad.operator.planner">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>14</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>3</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1400 bytes every 1867 ms -->
    </participant>
    <participant profile_name="jig.drc-bad.operator.world">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>14</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>3</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1400 bytes every 1867 ms -->
    </participant>
    <participant profile_name="jig.drc-bad.operator.store">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>14</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>3</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1400 bytes every 1245 ms -->
    </participant>
    <participant profile_name="jig.drc-bad.operator.client">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>14</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>3</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1400 bytes every 747 ms -->
    </participant>
    <participant profile_name="jig.drc-bad.operator.other">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>14</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>3</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1400 bytes every 1867 ms -->
    </participant>
    <participant profile_name="jig.drc-bad.operator.bridge">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports><transport_id>jig.drc-bad.udp</transport_id></userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>20</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>5</sec><nanosec>0</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
      <!-- flow controller jig.link: HIGH_PRIORITY, 1402 bytes every 187 ms -->
    </participant>
    <data_writer profile_name="jig.drc-bad.writer.jig/estop">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>-10</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/executor_commands">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>-10</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/link_stats">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>-9</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/fixtures">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>0</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/plan_requests">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>0</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/plan_results">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>0</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/robot_description">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>0</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/facts">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>0</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/teleprog_commands">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>-5</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/teleprog_control">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>-5</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/teleprog_acks">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>-5</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/teleprog_actual">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>9</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/activity">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>2</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/chat">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>3</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/world_map">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>5</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/executor_status">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>8</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/robot_state">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>9</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_writer profile_name="jig.drc-bad.writer.jig/truth">
      <qos>
        <publishMode>
          <kind>ASYNCHRONOUS</kind>
        </publishMode>
      </qos>
      <!-- through the flow controller jig.link -->
      <times>
        <heartbeatPeriod><sec>3</sec><nanosec>0</nanosec></heartbeatPeriod>
        <nackSupressionDuration><sec>2</sec><nanosec>0</nanosec></nackSupressionDuration>
      </times>
      <propertiesPolicy>
        <properties>
          <property>
            <name>fastdds.sfc.priority</name>
            <value>10</value>
          </property>
        </properties>
      </propertiesPolicy>
    </data_writer>
    <data_reader profile_name="jig.drc-bad.reader">
      <times>
        <initialAcknackDelay><sec>2</sec><nanosec>500000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>100000000</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>
  </profiles>
</dds>
