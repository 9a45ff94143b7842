/// @brief Typed errors thrown at the API boundary.
#pragma once

#include <stdexcept>
#include <string>

namespace mps {

/// Bad input: names the offending field and the value it had.
class InputError : public std::invalid_argument {
 public:
  InputError(std::string field, std::string value, const std::string& why)
      : std::invalid_argument(field + " = " + value + ": " + why),
        field_(std::move(field)),
        value_(std::move(value)) {}
  const std::string& field() const noexcept { return field_; }
  const std::string& value() const noexcept { return value_; }

 private:
  std::string field_;
  std::string value_;
};

/// A simulation that can no longer continue (non-finite state, failed solve, ...).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace mps
