#include "mesh/text_cursor.hpp"

#include "core/error.hpp"

#include <charconv>
#include <cstring>

namespace spinflex {

TextCursor::TextCursor(std::string text, std::string file)
    : text_(std::move(text)), file_(std::move(file)) {}

void TextCursor::skip_space() {
    while (position_ < text_.size()) {
        const char c = text_[position_];
        if (c == '\n') {
            ++line_;
        } else if (c != ' ' && c != '\t' && c != '\r' && c != '\f' && c != '\v') {
            break;
        }
        ++position_;
    }
}

long TextCursor::next_line() {
    skip_space();
    return line_;
}

bool TextCursor::at_end() {
    skip_space();
    return position_ >= text_.size();
}

std::string_view TextCursor::token() {
    skip_space();
    if (position_ >= text_.size()) fail("unexpected end of file");
    const std::size_t begin = position_;
    while (position_ < text_.size() && !std::strchr(" \t\r\n\f\v", text_[position_]) &&
           text_[position_] != '\0')
        ++position_;
    if (position_ == begin) fail("unexpected character");
    return std::string_view(text_).substr(begin, position_ - begin);
}

std::string_view TextCursor::peek_token() {
    const std::size_t saved_position = position_;
    const long saved_line = line_;
    skip_space();
    std::string_view result;
    if (position_ < text_.size()) result = token();
    position_ = saved_position;
    line_ = saved_line;
    return result;
}

std::string_view TextCursor::rest_of_line() {
    const std::size_t begin = position_;
    while (position_ < text_.size() && text_[position_] != '\n')
        ++position_;
    std::string_view line = std::string_view(text_).substr(begin, position_ - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    return line;
}

void TextCursor::skip_line() {
    rest_of_line();
    if (position_ < text_.size()) {
        ++position_;
        ++line_;
    }
}

long long TextCursor::integer(const char* what) {
    const std::string_view text = token();
    long long value = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size())
        fail(std::string("expected an integer (") + what + "), found '" + std::string(text) + "'");
    return value;
}

double TextCursor::real(const char* what) {
    const std::string_view text = token();
    double value = 0.0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size())
        fail(std::string("expected a number (") + what + "), found '" + std::string(text) + "'");
    return value;
}

void TextCursor::expect(std::string_view keyword) {
    const std::string_view found = token();
    if (found != keyword)
        fail("expected '" + std::string(keyword) + "', found '" + std::string(found) + "'");
}

void TextCursor::fail(const std::string& message) const {
    throw input_error(file_, line_, message);
}

void TextCursor::fail_binary(const std::string& message) const {
    throw binary_input_error(file_, offset(), message);
}

template <class T> T TextCursor::binary(const char* what) {
    if (remaining() < sizeof(T))
        fail_binary(std::string("unexpected end of file while reading ") + what);
    T value;
    std::memcpy(&value, text_.data() + position_, sizeof(T));
    position_ += sizeof(T);
    return value;
}

void TextCursor::skip_one_newline() {
    if (position_ < text_.size() && text_[position_] == '\r') ++position_;
    if (position_ < text_.size() && text_[position_] == '\n') {
        ++position_;
        ++line_;
    }
}

template std::int32_t TextCursor::binary<std::int32_t>(const char*);
template std::uint64_t TextCursor::binary<std::uint64_t>(const char*);
template double TextCursor::binary<double>(const char*);

} // namespace spinflex
