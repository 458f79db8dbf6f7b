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

namespace detail {
struct Layouts;  ///< a struct type's layout and those of the types it uses
}  // namespace detail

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
  std::unique_ptr<const detail::Layouts> layouts_;
};

/// Serializes samples of one type from YAML, as `ros2 topic pub` takes
/// them: a mapping of member names, nested mappings for structs, lists for
/// sequences and arrays, enumerators by name or by value. A member left out
/// is its zero (0, false, "", an empty sequence). The bytes are those Fast
/// DDS 2.9 writes: the CDR_LE encapsulation header, then classic CDR.
class SampleWriter {
 public:
  /// @throws TopicError if `type` is not a struct.
  explicit SampleWriter(const ftypes::DynamicType_ptr& type);
  ~SampleWriter();
  SampleWriter(SampleWriter&&) noexcept;
  SampleWriter& operator=(SampleWriter&&) noexcept;

  /// @throws TopicError naming the member ("goal.x: expected a number, got
  /// 'far'") for text that is not YAML, a member the type lacks, a value of
  /// the wrong kind or out of its type's range, an array of another length.
  std::vector<std::uint8_t> serialize(const std::string& yaml) const;

 private:
  std::unique_ptr<const detail::Layouts> layouts_;
};

/// SampleFormatter(type).format(cdr) for a one-off; "<not a struct>\n" if
/// `type` is not a struct.
/// @throws TopicError as SampleFormatter::format.
std::string format_sample(const std::vector<std::uint8_t>& cdr, const ftypes::DynamicType_ptr& type,
                          std::size_t max_items);

}  // namespace tiago::topic
