#pragma once
// Errors are values the user can act on: what was wrong, where, and what is allowed.
#include <stdexcept>
#include <string>

namespace raydar {

// Bad data in a file or stream (a malformed TUM line, no time overlap...). CLI exit code 1.
struct DataError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Bad usage or configuration (unknown option or key, value out of range). CLI exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace raydar
