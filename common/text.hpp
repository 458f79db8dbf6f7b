#pragma once
/// @file
/// Text helpers shared by the services and the tools that read their logs.

#include <string>
#include <string_view>

namespace tiago::text {

/// The text with every number (a sign right before it, its digits, point
/// and exponent) written '#': "arm_4_link would touch east_counter at
/// (1.45, -0.25, 0.91)" becomes "arm_#_link would touch east_counter at
/// (#, #, #)", so that one cause met at several places counts once.
std::string numbers_as_hash(std::string_view s);

}  // namespace tiago::text
