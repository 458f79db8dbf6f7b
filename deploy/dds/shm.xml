<?xml version="1.0" encoding="UTF-8"?>
<!-- Shared memory only: the default for a stack on one machine.
     No UDP socket is opened. The segment and message sizes carry a
     640x480 RGB image (0.9 MB) or a 1 MB sample without fragmentation;
     the default 512 KiB segment made 1 MB round trips 30x slower
     (../../docs/dds.md). -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>tiago_shm</transport_id>
        <type>SHM</type>
        <segment_size>33554432</segment_size>
        <maxMessageSize>2097152</maxMessageSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="tiago_shm">
      <rtps>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>tiago_shm</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <!-- A peer that dies is dropped after 1.5 s; late joiners are
                 announced every 0.5 s instead of every 3 s. -->
            <leaseDuration><sec>1</sec><nanosec>500000000</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
