// Error types of dembreak (DESIGN "Errors and bad input").
//
// Every exception the library throws derives from dembreak::error, and also from the standard
// exception a caller would expect: invalid parameters are std::invalid_argument, solver and
// sampler failures std::runtime_error. Catching either spelling works.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dembreak {

/// Common base of every dembreak exception (a mixin: the std:: base carries what()).
class error {
public:
  virtual ~error() = default;
  [[nodiscard]] virtual const char* what() const noexcept = 0;
};

/// A parameter outside its valid range; thrown at construction, names the parameter.
class invalid_parameter : public std::invalid_argument, public error {
public:
  using std::invalid_argument::invalid_argument;
  [[nodiscard]] const char* what() const noexcept override { return std::invalid_argument::what(); }
};

/// An iterative method (root finder, rejection sampler) that did not converge.
class convergence_error : public std::runtime_error, public error {
public:
  using std::runtime_error::runtime_error;
  [[nodiscard]] const char* what() const noexcept override { return std::runtime_error::what(); }
};

/// A malformed input file: the message names the file and the key.
class parse_error : public std::runtime_error, public error {
public:
  using std::runtime_error::runtime_error;
  [[nodiscard]] const char* what() const noexcept override { return std::runtime_error::what(); }
};

/// Throws invalid_parameter "<name> = <value> is invalid: must be <range>" unless `ok`.
/// Values print with 17 significant digits so the message shows exactly what was passed.
inline void require(bool ok, std::string_view name, double value, std::string_view range) {
  if (ok)
    return;
  std::ostringstream message;
  message.precision(17);
  message << name << " = " << value << " is invalid: must be " << range;
  throw invalid_parameter(message.str());
}

} // namespace dembreak
