// Bounds-checked cursor over a whole mesh file held in memory: whitespace-separated
// tokens with line numbers for text formats, raw little-endian values with byte
// offsets for binary sections. Every failure is an Error naming file and place.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace spinflex {

class TextCursor {
  public:
    TextCursor(std::string text, std::string file);

    bool at_end();                   // only whitespace left
    std::string_view token();        // next token; error at end of file
    std::string_view peek_token();   // next token without consuming it ("" at end)
    std::string_view rest_of_line(); // rest of the current line, without the newline
    long long integer(const char* what);
    double real(const char* what);
    void expect(std::string_view keyword);
    void skip_line();

    long line() const { return line_; }
    long next_line(); // line of the next token (skips white space)
    const std::string& file() const { return file_; }
    [[noreturn]] void fail(const std::string& message) const;

    // Binary access (Gmsh binary sections): reads raw bytes at the cursor.
    template <class T> T binary(const char* what);
    void skip_one_newline();
    long long offset() const { return static_cast<long long>(position_); }
    std::size_t remaining() const { return text_.size() - position_; }
    [[noreturn]] void fail_binary(const std::string& message) const;

  private:
    void skip_space();
    std::string text_;
    std::string file_;
    std::size_t position_ = 0;
    long line_ = 1;
};

} // namespace spinflex
