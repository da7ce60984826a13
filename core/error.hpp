#pragma once
/// \file
/// The exceptions bodytwin throws for bad input. Every message is one line that
/// names the file (or option), the item and what to do; the CLI prints it as
/// `bodytwin: error: <message>` and exits non-zero.

#include <stdexcept>
#include <string>

namespace bodytwin {

/// Base of every error bodytwin reports to a user.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A file, option or value given by the user cannot be used as it is.
class InputError : public Error {
 public:
  using Error::Error;
};

/// A file could not be read or parsed; `where` is "path" or "path: section/offset".
class ParseError : public InputError {
 public:
  ParseError(const std::string& where, const std::string& what) : InputError(where + ": " + what) {}
};

/// A model is inconsistent (unknown name, bad parent, non-physical inertia).
class ModelError : public Error {
 public:
  using Error::Error;
};

/// A numerical method could not produce a usable answer (singular motion,
/// solver failure). The message says what was tried and the solver status.
class NumericalError : public Error {
 public:
  using Error::Error;
};

}  // namespace bodytwin
