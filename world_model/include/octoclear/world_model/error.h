#pragma once
/// The one exception type of octoclear: bad input or misuse, with a message a user can act on
/// (which file, line or field, what value, what was expected). Expected outcomes such as "no
/// plan" or "no IK solution" are never exceptions; they are status values.
#include <stdexcept>
#include <string>

namespace octoclear {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace octoclear
