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

/// A simulation that can no longer continue: which check failed (`non_finite`, `cfl`,
/// `domain`, `solver`), on which particle (its stable id; -1 when none), at what time. The
/// simulation keeps the last good state.
class SimulationError : public std::runtime_error {
 public:
  explicit SimulationError(const std::string& message, std::string check = {},
                           long long particle_id = -1, double time = 0.0)
      : std::runtime_error(message),
        check_(std::move(check)),
        particle_id_(particle_id),
        time_(time) {}
  const std::string& check() const noexcept { return check_; }
  long long particle_id() const noexcept { return particle_id_; }
  double time() const noexcept { return time_; }

 private:
  std::string check_;
  long long particle_id_;
  double time_;
};

}  // namespace mps
