#include "rope/render/errors.h"

#include <utility>

namespace rope::render {
namespace {

std::string composeMessage(const std::string& file, const std::string& field,
                           const std::string& value, const std::string& problem) {
  std::string m;
  if (!file.empty()) m += file + ": ";
  if (!field.empty()) m += field + ": ";
  m += problem;
  if (!value.empty()) m += " (got '" + value + "')";
  return m;
}

}  // namespace

InputError::InputError(std::string file, std::string field, std::string value,
                       const std::string& problem)
    : std::runtime_error(composeMessage(file, field, value, problem)),
      file_(std::move(file)),
      field_(std::move(field)),
      value_(std::move(value)) {}

}  // namespace rope::render
