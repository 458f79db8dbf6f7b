#pragma once
/// @file
/// Samples of the project's types as their bytes on the wire: the
/// DynamicTypes built from the generated type objects (idl/, compiled with
/// -typeobject, because type discovery at run time is broken for nested
/// types in Fast DDS 2.9), each type's layout, and SampleFormatter, which
/// reads classic CDR along it. No DDS entity: tiago_topic's commands use
/// it, and its tests run on samples the generated code serialized.

#include <fastrtps/types/DynamicTypePtr.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace tiago::topic {

namespace ftypes = eprosima::fastrtps::types;

/// A failure to report to the user as it is (unknown topic, foreign type).
class TopicError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The name the generated type objects are registered under for a DDS type
/// name: "sensor_msgs::msg::dds_::LaserScan_" -> "sensor_msgs::msg::LaserScan".
/// Names not in the ROS 2 form are returned unchanged.
std::string type_object_name(const std::string& dds_type);

/// The DynamicType of a project type given its DDS type name, built from
/// the compiled complete type objects; null if it is not a project type.
ftypes::DynamicType_ptr project_type(const std::string& dds_type);

/// Renders serialized samples of one type as YAML-like text: one
/// `key: value` line per member, nested structs indented by two spaces,
/// sequences and arrays of more than `max_items` elements summarised as
/// `[N items] v0, v1, ..., ...`, enums by name, strings quoted where YAML
/// would read them as something else.
///
/// The bytes are decoded directly, guided by the type's layout (compiled
/// once, at construction): only the values shown are read, and the rest of
/// a sequence of primitives is stepped over by arithmetic, so a camera image
/// costs no more than a small message. The encoding is that of Fast DDS 2.9:
/// the 4-byte encapsulation header, then classic CDR (XCDR1).
class SampleFormatter {
 public:
  /// @throws TopicError if `type` is not a struct.
  explicit SampleFormatter(const ftypes::DynamicType_ptr& type);
  ~SampleFormatter();
  SampleFormatter(SampleFormatter&&) noexcept;
  SampleFormatter& operator=(SampleFormatter&&) noexcept;

  /// The text of the sample serialized in `cdr[0, size)`, encapsulation
  /// header included (a SerializedPayload_t's data and length).
  /// @throws TopicError if the bytes end before the type does or are not
  /// plain CDR.
  std::string format(const std::uint8_t* cdr, std::size_t size, std::size_t max_items) const;

 private:
  struct Layouts;
  std::unique_ptr<const Layouts> layouts_;
};

/// SampleFormatter(type).format(cdr) for a one-off; "<not a struct>\n" if
/// `type` is not a struct.
/// @throws TopicError as SampleFormatter::format.
std::string format_sample(const std::vector<std::uint8_t>& cdr, const ftypes::DynamicType_ptr& type,
                          std::size_t max_items);

}  // namespace tiago::topic
