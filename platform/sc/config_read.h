// What the readers of an IP's configuration section share: its unsigned keys, and the IP's own
// consistency check reported as a ConfigError that names the section.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include "platform/sim/config.h"

namespace zvp {

// u("key", default, min, max, "meaning") reads "<section>.key" as an unsigned integer.
class UnsignedKeys {
 public:
  UnsignedKeys(Config& c, std::string section) : c_(c), section_(std::move(section)) {}
  unsigned operator()(const char* key, unsigned def, int64_t lo, int64_t hi,
                      const char* desc) const {
    return static_cast<unsigned>(c_.get_int(section_ + "." + key, def, lo, hi, desc));
  }

 private:
  Config& c_;
  std::string section_;
};

// x once x.validate() has accepted it; a std::invalid_argument from validate() becomes the
// ConfigError "config error: [<section>]: <what><detail>".
template <class T>
T validated(T x, const std::string& section, const std::string& detail = "") {
  try {
    x.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("config error: [") + section + "]: " + e.what() + detail);
  }
  return x;
}

}  // namespace zvp
