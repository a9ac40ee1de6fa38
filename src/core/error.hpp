// The one exception type of spinflex. Input errors carry where they were found
// (file and line or byte offset) so that a user can fix the file without a debugger.
#pragma once

#include <stdexcept>
#include <string>

namespace spinflex {

class Error : public std::runtime_error {
  public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// "file:line: message" (line 0 = unknown line, the message then names the file only).
Error input_error(const std::string& file, long line, const std::string& message);
// "file: byte offset N: message" for binary files.
Error binary_input_error(const std::string& file, long long offset, const std::string& message);

} // namespace spinflex
