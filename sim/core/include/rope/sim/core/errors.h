#pragma once
/// @file
/// The error thrown for bad input: it names the file, the field and the offending value.

#include <stdexcept>
#include <string>

namespace rope::sim {

/// Bad input from a file or a command line. what() reads
/// "<file>: <field>: <problem> (got '<value>')"; empty parts are left out.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string field, std::string value, const std::string& problem);

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& field() const { return field_; }
  [[nodiscard]] const std::string& value() const { return value_; }
  /// What is wrong, without the file, field and value.
  [[nodiscard]] const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string field_;
  std::string value_;
  std::string problem_;
};

}  // namespace rope::sim
