#include "core/error.hpp"

namespace spinflex {

// Built with append() rather than operator+: GCC 12 gives a false -Wrestrict warning
// on chains of std::string additions (GCC bug 105329).
Error input_error(const std::string& file, long line, const std::string& message) {
    std::string text = file;
    if (line > 0) text.append(":").append(std::to_string(line));
    text.append(": ").append(message);
    return Error(text);
}

Error binary_input_error(const std::string& file, long long offset, const std::string& message) {
    std::string text = file;
    text.append(": byte offset ").append(std::to_string(offset)).append(": ").append(message);
    return Error(text);
}

} // namespace spinflex
