<?xml version="1.0" encoding="UTF-8"?>
<!-- UDPv4 only, for a stack spread over several machines. Socket buffers of
     4 MiB let a 1 MB sample through without drops (the kernel may cap them:
     raise net.core.rmem_max / wmem_max to 4194304 for full speed).
     Data sharing is off so that UDP is what carries the data even between
     processes of one machine. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>tiago_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="tiago_udp">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>tiago_udp</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <!-- A peer that dies is dropped after 1.5 s. Announced every
                 0.15 s: a live one is dropped only if 10 announcements in a
                 row are lost (at 0.5 s, 3 in a row, which 10 % packet loss
                 made happen within a minute through the discovery server). -->
            <leaseDuration><sec>1</sec><nanosec>500000000</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>150000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="tiago_udp_writer" is_default_profile="true">
      <qos><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_writer>
    <data_reader profile_name="tiago_udp_reader" is_default_profile="true">
      <qos><data_sharing><kind>OFF</kind></data_sharing></qos>
    </data_reader>
  </profiles>
</dds>
