#pragma once

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <string_view>

namespace seactl::apps {

/// A flat JSON object writer for --json output (numbers, strings, nested objects).
class JsonWriter {
 public:
  JsonWriter& begin() { return open('{'); }
  JsonWriter& end() { return close('}'); }
  JsonWriter& key(std::string_view k) {
    comma();
    string(k);
    os_ << ':';
    fresh_ = true;
    return *this;
  }
  JsonWriter& value(double v) {
    comma();
    if (std::isfinite(v)) {
      os_.precision(10);
      os_ << v;
    } else {
      os_ << "null";
    }
    return *this;
  }
  JsonWriter& value(long long v) {
    comma();
    os_ << v;
    return *this;
  }
  /// A C string is text, not a bool (without this overload "x" would convert to true).
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(bool v) {
    comma();
    os_ << (v ? "true" : "false");
    return *this;
  }
  JsonWriter& value(std::string_view s) {
    comma();
    string(s);
    return *this;
  }
  JsonWriter& object() { return open('{'); }
  JsonWriter& array() { return open('['); }
  JsonWriter& end_array() { return close(']'); }
  JsonWriter& end_object() { return close('}'); }
  std::string str() const { return os_.str(); }

 private:
  JsonWriter& open(char c) {
    comma();
    os_ << c;
    fresh_ = true;
    return *this;
  }
  JsonWriter& close(char c) {
    os_ << c;
    fresh_ = false;
    return *this;
  }
  void comma() {
    if (!fresh_) os_ << ',';
    fresh_ = false;
  }
  /// A JSON string: quotes, backslashes and control characters escaped, and any byte that is
  /// not part of valid UTF-8 (a file name or a YAML value can hold anything) written as U+FFFD,
  /// so that the output is always valid JSON.
  void string(std::string_view s) {
    os_ << '"';
    for (std::size_t i = 0; i < s.size();) {
      const auto c = static_cast<unsigned char>(s[i]);
      if (c == '"' || c == '\\') {
        os_ << '\\' << static_cast<char>(c);
        ++i;
      } else if (c < 0x20 || c == 0x7f) {
        char esc[8];
        std::snprintf(esc, sizeof esc, "\\u%04x", c);
        os_ << esc;
        ++i;
      } else if (c < 0x80) {
        os_ << static_cast<char>(c);
        ++i;
      } else {
        const std::size_t n = utf8_length(s, i);
        if (n == 0) {
          os_ << "\\ufffd";
          ++i;
        } else {
          os_ << s.substr(i, n);
          i += n;
        }
      }
    }
    os_ << '"';
  }
  /// Length of the valid UTF-8 sequence at s[i] (2-4 bytes; no overlongs, no surrogates), or 0.
  static std::size_t utf8_length(std::string_view s, std::size_t i) {
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
    const auto cont = [&](std::size_t k) { return i + k < s.size() && (b(k) & 0xC0) == 0x80; };
    const unsigned char c = b(0);
    if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
    if (c >= 0xE0 && c <= 0xEF) {
      if (!cont(1) || !cont(2)) return 0;
      if (c == 0xE0 && b(1) < 0xA0) return 0;   // overlong
      if (c == 0xED && b(1) >= 0xA0) return 0;  // surrogate
      return 3;
    }
    if (c >= 0xF0 && c <= 0xF4) {
      if (!cont(1) || !cont(2) || !cont(3)) return 0;
      if (c == 0xF0 && b(1) < 0x90) return 0;   // overlong
      if (c == 0xF4 && b(1) >= 0x90) return 0;  // beyond U+10FFFF
      return 4;
    }
    return 0;
  }
  std::ostringstream os_;
  bool fresh_ = true;
};

}  // namespace seactl::apps
