#pragma once

#include <cmath>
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
  void string(std::string_view s) {
    os_ << '"';
    for (char c : s) {
      if (c == '"' || c == '\\') {
        os_ << '\\' << c;
      } else if (c == '\n') {
        os_ << "\\n";
      } else {
        os_ << c;
      }
    }
    os_ << '"';
  }
  std::ostringstream os_;
  bool fresh_ = true;
};

}  // namespace seactl::apps
