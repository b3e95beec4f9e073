// SPDX-License-Identifier: MIT
#pragma once
// The error type of invalid input, shared by both models and every job: one line naming the
// parameter, the value and the allowed range. Jobs turn it into exit code 2.

#include <stdexcept>
#include <string>

namespace ratchet {

class ParameterError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Bytes of the printable character that starts at `at`: 1 for printable ASCII, 2-4 for a
/// well-formed UTF-8 sequence of a printable code point; 0 for a control byte (line breaks
/// too), a C1 control, a surrogate, an overlong form or a byte that is not UTF-8.
std::size_t printable_length(const std::string& text, std::size_t at);

/// `message` as one printable line for a terminal: control bytes, line breaks and bytes that
/// are not UTF-8 become \xNN, and it is cut to `max_length` bytes.
std::string printable_line(const std::string& message, std::size_t max_length = 600);

/// A number as written in parameter files and their error messages (12 significant digits).
std::string format_number(double v);

} // namespace ratchet
