#pragma once
/// @file
/// The project's topic types (generated from idl/ into the build tree) and
/// their TypeSupport mapping for tiago::dds::Node.

#include "common/dds/node.hpp"

#include "builtin_interfacesPubSubTypes.h"
#include "geometry_msgsPubSubTypes.h"
#include "nav_msgsPubSubTypes.h"
#include "rosgraph_msgsPubSubTypes.h"
#include "sensor_msgsPubSubTypes.h"
#include "std_msgsPubSubTypes.h"
#include "tiago_actionsPubSubTypes.h"
#include "tiago_missionPubSubTypes.h"
#include "tiago_robotPubSubTypes.h"

#define TIAGO_DDS_TYPE(ns, Name) \
  template <> struct TypeSupport<ns::Name> { using type = ns::Name##PubSubType; }

namespace tiago::dds {
TIAGO_DDS_TYPE(builtin_interfaces::msg, Time);
TIAGO_DDS_TYPE(std_msgs::msg, Header);
TIAGO_DDS_TYPE(geometry_msgs::msg, PointStamped);
TIAGO_DDS_TYPE(geometry_msgs::msg, PoseStamped);
TIAGO_DDS_TYPE(geometry_msgs::msg, Pose2D);
TIAGO_DDS_TYPE(geometry_msgs::msg, Twist);
TIAGO_DDS_TYPE(sensor_msgs::msg, LaserScan);
TIAGO_DDS_TYPE(sensor_msgs::msg, Image);
TIAGO_DDS_TYPE(sensor_msgs::msg, CameraInfo);
TIAGO_DDS_TYPE(sensor_msgs::msg, JointState);
TIAGO_DDS_TYPE(nav_msgs::msg, OccupancyGrid);
TIAGO_DDS_TYPE(nav_msgs::msg, Path);
TIAGO_DDS_TYPE(nav_msgs::msg, Odometry);
TIAGO_DDS_TYPE(rosgraph_msgs::msg, Clock);
TIAGO_DDS_TYPE(tiago_msgs::msg, WheelSpeeds);
TIAGO_DDS_TYPE(tiago_msgs::msg, JointCommand);
TIAGO_DDS_TYPE(tiago_msgs::msg, GripperCommand);
TIAGO_DDS_TYPE(tiago_msgs::msg, GripperState);
TIAGO_DDS_TYPE(tiago_msgs::msg, Compass);
TIAGO_DDS_TYPE(tiago_msgs::msg, ClockAck);
TIAGO_DDS_TYPE(tiago_msgs::msg, GroundTruth);
TIAGO_DDS_TYPE(tiago_msgs::msg, Contacts);
TIAGO_DDS_TYPE(tiago_msgs::msg, Blob);
TIAGO_DDS_TYPE(tiago_msgs::msg, GoalCancel);
TIAGO_DDS_TYPE(tiago_msgs::msg, GoalStatus);
TIAGO_DDS_TYPE(tiago_msgs::msg, PlanGoal);
TIAGO_DDS_TYPE(tiago_msgs::msg, PlanFeedback);
TIAGO_DDS_TYPE(tiago_msgs::msg, PlanResult);
TIAGO_DDS_TYPE(tiago_msgs::msg, NavigateGoal);
TIAGO_DDS_TYPE(tiago_msgs::msg, NavigateFeedback);
TIAGO_DDS_TYPE(tiago_msgs::msg, NavigateResult);
TIAGO_DDS_TYPE(tiago_msgs::msg, ManipulateGoal);
TIAGO_DDS_TYPE(tiago_msgs::msg, ManipulateFeedback);
TIAGO_DDS_TYPE(tiago_msgs::msg, ManipulateResult);
TIAGO_DDS_TYPE(tiago_msgs::msg, Detections);
TIAGO_DDS_TYPE(tiago_msgs::msg, TreeStatus);
}  // namespace tiago::dds

#undef TIAGO_DDS_TYPE
