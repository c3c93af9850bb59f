#include "platform/design/xparameters.h"

#include <cctype>
#include <cstdio>

#include "platform/sim/config.h"

namespace zvp {

std::string XParams::upper(const std::string& s) {
  std::string u = s;
  for (char& c : u) c = c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return u;
}

uint64_t XParams::at(const std::string& name) const {
  auto it = v_.find(name);
  if (it != v_.end()) return it->second;
  auto ab = absent_.find(name);
  if (ab != absent_.end())
    throw ConfigError("config error: key '" + ab->second + "' leaves the interrupt unconnected, and the firmware "
                      "needs it (" + name + "); accepted an IRQ_F2P line 0..15");
  std::string near;
  for (const auto& kv : v_)
    if (kv.first.compare(0, 5, "XPAR_") == 0 && kv.first.find("_BASEADDR") != std::string::npos)
      near += (near.empty() ? "" : ", ") + kv.first;
  throw ConfigError("config error: the firmware needs " + name +
                    ", which the block design does not define (the design [bd] lacks that "
                    "instance or connection; its slaves: " + (near.empty() ? "none" : near) + ")");
}

void XParams::write_header(std::ostream& os) const {
  os << "/* Generated from the block design. */\n#pragma once\n";
  for (const auto& kv : v_) {
    char b[32];
    std::snprintf(b, sizeof b, "0x%08llX", static_cast<unsigned long long>(kv.second));
    os << "#define " << kv.first << " " << (kv.first.find("_INTR") != std::string::npos ||
                                             kv.first.find("_DEVICE_ID") != std::string::npos
                                                 ? std::to_string(kv.second)
                                                 : std::string(b))
       << "\n";
  }
}

}  // namespace zvp
