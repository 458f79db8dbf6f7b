// A program of another DDS vendor, Cyclone DDS, as a ROS 2 user's node
// would be: types compiled by Cyclone's idlc from the IDL in ROS 2's shape
// (build/idl/ros2), topics named rt/..., Cyclone's default QoS except where
// ROS 2 itself departs from it (scans are read best effort, as ROS 2's
// sensor-data profile does). It reads the simulator's lidar on rt/scan,
// then drives the base on rt/cmd/wheels with Cyclone's default writer QoS
// (reliable, volatile, an infinite liveliness lease), as `ros2 topic pub`
// would, and says what it got. The integration test checks, through Fast
// DDS, that the robot moved. With --xcdr2 it reads its scans and writes
// its wheel commands in XCDR2 only, which Fast DDS 2.9 can neither write
// nor read: endpoints tiago_topic must name rather than wait on in silence.
#include "sensor_msgs.h"
#include "tiago_robot.h"

#include <CLI/CLI.hpp>
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace {

using Clock = std::chrono::steady_clock;

/// Fails the program with a message naming what failed.
dds_entity_t checked(dds_entity_t e, const char* what) {
  if (e < 0) {
    std::fprintf(stderr, "cyclone_peer: cannot create the %s: %s\n", what, dds_strretcode(e));
    std::exit(1);
  }
  return e;
}

/// Scans taken within `limit`: stops at `wanted`. `beams` gets the last
/// scan's number of ranges.
int take_scans(dds_entity_t reader, int wanted, std::chrono::seconds limit, std::uint32_t& beams) {
  int got = 0;
  const auto end = Clock::now() + limit;
  while (got < wanted && Clock::now() < end) {
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    const auto n = dds_take(reader, samples, info, 1, 1);  // loaned from the reader
    if (n > 0) {
      if (info[0].valid_data) {
        ++got;
        beams = static_cast<const sensor_msgs_msg_dds__LaserScan_*>(samples[0])->ranges._length;
      }
      dds_return_loan(reader, samples, n);
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  return got;
}

bool wait_for_reader(dds_entity_t writer, std::chrono::seconds limit) {
  const auto end = Clock::now() + limit;
  while (Clock::now() < end) {
    dds_publication_matched_status_t s;
    if (dds_get_publication_matched_status(writer, &s) == DDS_RETCODE_OK && s.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

void send_wheels(dds_entity_t writer, double left, double right) {
  tiago_msgs_msg_dds__WheelSpeeds_ w{};
  w.header.frame_id = const_cast<char*>("base_link");
  w.left = left;
  w.right = right;
  dds_write(writer, &w);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cyclone_peer: a Cyclone DDS program reads rt/scan and drives rt/cmd/wheels of the simulator, to check that\n"
      "another vendor (and ROS 2) can use the stack over the udp profile. Exit 0 when it read the scans and a\n"
      "reader of its wheel commands matched."};
  int domain = 0;
  int scans = 5;
  double drive = 2.0;
  double speed = 4.0;
  bool xcdr2 = false;
  app.add_option("--domain", domain, "DDS domain")->required()->check(CLI::Range(0, 232));
  app.add_option("--scans", scans, "scans to read before driving (0: none)")->check(CLI::Range(0, 1000));
  app.add_option("--drive", drive, "s of wall time to drive forward, commands at 20 Hz")->check(CLI::Range(0.0, 60.0));
  app.add_option("--speed", speed, "rad/s of both wheels")->check(CLI::Range(-10.0, 10.0));
  app.add_flag("--xcdr2", xcdr2,
               "read the scans and write the wheel commands in XCDR2 only, without waiting for a reader of them "
               "(none of Fast DDS 2.9 matches)");
  CLI11_PARSE(app, argc, argv);

  const auto participant = checked(dds_create_participant(domain, nullptr, nullptr), "participant");
  const auto scan_topic =
      checked(dds_create_topic(participant, &sensor_msgs_msg_dds__LaserScan__desc, "rt/scan", nullptr, nullptr),
              "topic rt/scan");
  const auto wheels_topic = checked(
      dds_create_topic(participant, &tiago_msgs_msg_dds__WheelSpeeds__desc, "rt/cmd/wheels", nullptr, nullptr),
      "topic rt/cmd/wheels");
  const dds_data_representation_id_t only_xcdr2[] = {DDS_DATA_REPRESENTATION_XCDR2};
  dds_qos_t* sensor = dds_create_qos();
  dds_qset_reliability(sensor, DDS_RELIABILITY_BEST_EFFORT, 0);
  if (xcdr2) dds_qset_data_representation(sensor, 1, only_xcdr2);
  const auto scan_reader = checked(dds_create_reader(participant, scan_topic, sensor, nullptr), "reader of rt/scan");
  dds_delete_qos(sensor);
  dds_qos_t* wheels_qos = dds_create_qos();  // Cyclone's defaults, but for XCDR2 if asked
  if (xcdr2) dds_qset_data_representation(wheels_qos, 1, only_xcdr2);
  const auto wheels_writer =
      checked(dds_create_writer(participant, wheels_topic, wheels_qos, nullptr), "writer of rt/cmd/wheels");
  dds_delete_qos(wheels_qos);

  std::uint32_t beams = 0;
  const int got = scans > 0 ? take_scans(scan_reader, scans, std::chrono::seconds(20), beams) : 0;
  if (scans > 0) std::printf("cyclone_peer: %d scans of %u beams on rt/scan\n", got, beams);
  if (got < scans) {
    std::fprintf(stderr, "cyclone_peer: %d of %d scans within 20 s: does the simulator run on domain %d, udp profile?\n",
                 got, scans, domain);
    dds_delete(participant);
    return 1;
  }
  if (!xcdr2 && !wait_for_reader(wheels_writer, std::chrono::seconds(10))) {
    std::fprintf(stderr, "cyclone_peer: no reader of rt/cmd/wheels matched within 10 s (QoS or type mismatch?)\n");
    dds_delete(participant);
    return 1;
  }
  const auto end = Clock::now() + std::chrono::duration<double>(drive);
  int sent = 0;
  while (Clock::now() < end) {
    send_wheels(wheels_writer, speed, speed);
    ++sent;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  send_wheels(wheels_writer, 0, 0);
  std::printf("cyclone_peer: %d wheel commands of %.1f rad/s on rt/cmd/wheels (%s), then a stop\n", sent, speed,
              xcdr2 ? "XCDR2" : "XCDR1");
  std::fflush(stdout);
  // Let the reliable writer deliver the stop before the participant goes.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  dds_delete(participant);
  return 0;
}
