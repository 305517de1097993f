#include "rope/sim/core/errors.h"

namespace rope::sim {
namespace {

std::string format(const std::string& file, const std::string& field, const std::string& value,
                   const std::string& problem) {
  std::string msg;
  if (!file.empty()) msg += file + ": ";
  if (!field.empty()) msg += field + ": ";
  msg += problem;
  if (!value.empty()) msg += " (got '" + value + "')";
  return msg;
}

}  // namespace

InputError::InputError(std::string file, std::string field, std::string value,
                       const std::string& problem)
    : std::runtime_error(format(file, field, value, problem)),
      file_(std::move(file)),
      field_(std::move(field)),
      value_(std::move(value)),
      problem_(problem) {}

}  // namespace rope::sim
