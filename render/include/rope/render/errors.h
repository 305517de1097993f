#pragma once
/// @file
/// Errors thrown by rope::render. render depends on no other rope module, so it has its own
/// InputError with the same message shape as rope::sim::InputError.

#include <stdexcept>
#include <string>

namespace rope::render {

/// Bad input: a bad path, an invalid scene field, a zero or negative size. what() reads
/// "<file>: <field>: <problem> (got '<value>')"; empty parts are left out.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string value, const std::string& problem);

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& field() const { return field_; }
  [[nodiscard]] const std::string& value() const { return value_; }

 private:
  std::string file_;
  std::string field_;
  std::string value_;
};

/// A failure of the rendering machinery itself (OSMesa context, cairo surface), not of the input.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rope::render
