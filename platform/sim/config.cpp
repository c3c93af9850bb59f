#include "config.h"

#include <algorithm>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <boost/program_options.hpp>

namespace zvp {

namespace po = boost::program_options;

void Config::load_file(const std::string& path) { load_file(path, 0, ""); }

namespace {

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r\n"), e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::string sys_error() { return std::strerror(errno); }

// The file's text, at most kMaxConfigFileBytes, or a ConfigError naming `who`.
std::string read_config_text(const std::string& path, const std::string& who) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) throw ConfigError(who + ": cannot be opened (" + sys_error() + ")");
  if (S_ISDIR(st.st_mode)) throw ConfigError(who + ": is a directory; accepted an INI text file");
  if (!S_ISREG(st.st_mode))
    throw ConfigError(who + ": is not a regular file; accepted an INI text file");
  const std::string limit = "accepted an INI text file of at most " +
                            std::to_string(kMaxConfigFileBytes) + " bytes";
  if (static_cast<uint64_t>(st.st_size) > kMaxConfigFileBytes)
    throw ConfigError(who + ": is " + std::to_string(st.st_size) + " bytes; " + limit);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(who + ": cannot be opened (" + sys_error() + ")");
  // One byte more than stat() said: a file that grew past the limit is still caught.
  std::string text(static_cast<size_t>(st.st_size) + 1, '\0');
  in.read(&text[0], static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.size() > static_cast<size_t>(st.st_size) && text.size() > kMaxConfigFileBytes)
    throw ConfigError(who + ": is larger than allowed; " + limit);
  return text;
}

bool key_part_ok(const std::string& p) {
  if (p.empty()) return false;
  for (char ch : p)
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' && ch != '-') return false;
  return true;
}

}  // namespace

std::string text_problem(const std::string& s) {
  size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c == 0) return "contains a NUL byte";
    if ((c < 0x20 && c != '\t') || c == 0x7F) {
      char b[8];
      std::snprintf(b, sizeof b, "0x%02X", c);
      return std::string("contains the control character ") + b;
    }
    if (c < 0x80) {
      ++i;
      continue;
    }
    // UTF-8: lead byte, continuation bytes, no overlong form, no surrogate, at most U+10FFFF.
    unsigned n = 0;
    uint32_t cp = 0;
    if (c >= 0xC2 && c <= 0xDF) n = 1, cp = c & 0x1F;
    else if (c >= 0xE0 && c <= 0xEF) n = 2, cp = c & 0x0F;
    else if (c >= 0xF0 && c <= 0xF4) n = 3, cp = c & 0x07;
    else return "is not valid UTF-8 (byte " + std::to_string(i + 1) + ")";
    if (i + n >= s.size()) return "is not valid UTF-8 (byte " + std::to_string(i + 1) + ")";
    for (unsigned k = 1; k <= n; ++k) {
      const unsigned char cc = static_cast<unsigned char>(s[i + k]);
      if ((cc & 0xC0) != 0x80) return "is not valid UTF-8 (byte " + std::to_string(i + 1) + ")";
      cp = (cp << 6) | (cc & 0x3F);
    }
    if ((n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000) || cp > 0x10FFFF ||
        (cp >= 0xD800 && cp <= 0xDFFF))
      return "is not valid UTF-8 (byte " + std::to_string(i + 1) + ")";
    i += n + 1;
  }
  return "";
}

void Config::check_key_name(const std::string& key, const std::string& origin) const {
  size_t pos = 0;
  bool ok = key.find('.') != std::string::npos;
  while (ok) {
    const size_t dot = key.find('.', pos);
    ok = key_part_ok(key.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos));
    if (dot == std::string::npos) break;
    pos = dot + 1;
  }
  if (!ok)
    throw ConfigError("config error: " + origin + ": key '" + key +
                      "': accepted section.key, each part letters, digits, '_' or '-'");
}

void Config::load_file(const std::string& path, int depth, const std::string& from) {
  const std::string who =
      from.empty() ? "config file '" + path + "'" : from + ": include = '" + path + "'";
  if (depth > 8) throw ConfigError(who + ": includes nested too deeply (at most 8 levels)");
  std::string text = read_config_text(path, who);
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);  // a UTF-8 byte order mark
  // Text only: every line UTF-8 without control characters.
  {
    std::istringstream lines(text);
    std::string line;
    for (int n = 1; std::getline(lines, line); ++n) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const std::string why = text_problem(line);
      const std::string where = "config file '" + path + "' line " + std::to_string(n);
      if (!why.empty()) throw ConfigError(where + ": " + why + "; accepted UTF-8 text");
      // Each line a [section], a key = value, a comment or blank.
      const std::string t = trim(line);
      if (t.empty() || t[0] == '#' || t[0] == ';') continue;
      if (t[0] == '[' ? t.back() != ']' || t.size() < 3 : t.find('=') == std::string::npos)
        throw ConfigError(where + ": '" + t + "' is neither a [section] nor a key = value line; accepted " +
                          "[section], key = value, # comment or a blank line");
    }
  }
  // "include = other.ini" lines before the first section load another file first (its path
  // relative to this one); this file's keys then win.
  {
    std::istringstream lines(text);
    std::string line;
    std::vector<std::pair<std::string, std::string>> includes;  // path, where
    for (int n = 1; std::getline(lines, line); ++n) {
      auto b = line.find_first_not_of(" \t\r");
      if (b == std::string::npos || line[b] == '#' || line[b] == ';') continue;
      if (line[b] == '[') break;
      auto eq = line.find('=');
      std::string k = line.substr(b, eq == std::string::npos ? std::string::npos : eq - b);
      k.erase(k.find_last_not_of(" \t\r") + 1);
      const std::string where = "config file '" + path + "' line " + std::to_string(n);
      if (k != "include" || eq == std::string::npos)
        throw ConfigError(where + ": '" + trim(line) +
                          "' is outside any [section] (only include = FILE is allowed there)");
      std::string f = trim(line.substr(eq + 1));
      if (f.empty()) throw ConfigError(where + ": include = '': accepted the path of an INI file");
      if (f[0] != '/') {
        auto slash = path.rfind('/');
        if (slash != std::string::npos) f = path.substr(0, slash + 1) + f;
      }
      includes.emplace_back(f, where);
    }
    for (const auto& f : includes) load_file(f.first, depth + 1, f.second);
  }
  std::istringstream in(text);
  po::options_description none;
  po::parsed_options parsed(&none);
  try {
    parsed = po::parse_config_file(in, none, /*allow_unregistered=*/true);
  } catch (const po::error& e) {
    throw ConfigError("config file '" + path + "': " + e.what());
  }
  std::map<std::string, int> seen;
  for (const auto& opt : parsed.options) {
    if (opt.string_key == "include") continue;
    if (opt.string_key.find('.') == std::string::npos)
      throw ConfigError("config file '" + path + "': key '" + opt.string_key +
                        "' is outside any [section]");
    check_key_name(opt.string_key, "config file '" + path + "'");
    if (++seen[opt.string_key] > 1)
      throw ConfigError("config file '" + path + "': key '" + opt.string_key +
                        "' is given twice");
    raw_[opt.string_key] = Raw{opt.value.empty() ? std::string() : opt.value.front(), path};
  }
  files_.push_back(path);
}

void Config::add_default(const std::string& key, const std::string& value, const std::string& origin) {
  if (!raw_.count(key) && !defaults_.count(key)) defaults_[key] = Raw{value, origin};
}

void Config::add_override(const std::string& a) {
  auto eq = a.find('=');
  if (eq == std::string::npos || eq == 0 || a.substr(0, eq).find('.') == std::string::npos)
    throw ConfigError("--set '" + a + "': expected section.key=value");
  const std::string key = trim(a.substr(0, eq));
  check_key_name(key, "--set '" + a + "'");
  const std::string value = a.substr(eq + 1);
  const std::string why = text_problem(value);
  if (!why.empty())
    throw ConfigError("config error: --set: key '" + key + "': the value " + why +
                      "; accepted UTF-8 text");
  raw_[key] = Raw{value, "--set"};
}

const Config::Raw* Config::raw(const std::string& key) const {
  auto it = raw_.find(key);
  if (it != raw_.end()) return &it->second;
  auto d = defaults_.find(key);
  return d == defaults_.end() ? nullptr : &d->second;
}

void Config::load_defaults(const std::string& path) {
  Config layer;
  layer.load_file(path, 0, "");
  for (auto& kv : layer.raw_)
    if (!raw_.count(kv.first) && !defaults_.count(kv.first))
      defaults_[kv.first] = Raw{kv.second.value, "design file '" + path + "'"};
  files_.push_back(path);
}

void Config::bad(const std::string& key, const Raw& r, const std::string& accepted) const {
  throw ConfigError("config error: " + r.origin + ": key '" + key + "' = '" + r.value +
                    "': accepted " + accepted);
}

void Config::fail(const std::string& key, const std::string& why) const {
  const Raw* r = raw(key);
  std::string origin = r ? r->origin : std::string("default");
  std::string value;
  auto it = used_.find(key);
  if (it != used_.end()) value = it->second.value;
  throw ConfigError("config error: " + origin + ": key '" + key + "' = '" + value + "': " + why);
}

void Config::record(const std::string& key, const std::string& value, const std::string& accepted,
                    const std::string& desc, bool given) {
  if (!used_.count(key)) order_.push_back(key);
  used_[key] = Used{value, desc, accepted, given};
}

namespace {
std::string fmt_double(double v) {
  std::ostringstream os;
  os << std::setprecision(12) << v;
  return os.str();
}
}  // namespace

namespace {
// A decimal integer: optional sign, digits, no leading zero (010 is neither read as octal nor
// silently as ten).
bool parse_decimal(const std::string& s, long long& out) {
  size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  if (i >= s.size()) return false;
  for (size_t k = i; k < s.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(s[k]))) return false;
  if (s.size() - i > 1 && s[i] == '0') return false;
  errno = 0;
  out = std::strtoll(s.c_str(), nullptr, 10);
  return errno != ERANGE;
}
// Decimal, or hexadecimal with a 0x prefix.
bool parse_addr(const std::string& s, long long& out) {
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    for (size_t k = 2; k < s.size(); ++k)
      if (!std::isxdigit(static_cast<unsigned char>(s[k]))) return false;
    errno = 0;
    const unsigned long long v = std::strtoull(s.c_str() + 2, nullptr, 16);
    if (errno == ERANGE || v > static_cast<unsigned long long>(INT64_MAX)) return false;
    out = static_cast<long long>(v);
    return true;
  }
  return parse_decimal(s, out);
}
std::string hex(int64_t v) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%llX", static_cast<unsigned long long>(v));
  return b;
}
}  // namespace

int64_t Config::get_integer(const std::string& key, int64_t def, int64_t min, int64_t max,
                            const std::string& desc, const std::string& accepted, bool addr) {
  int64_t v = def;
  const Raw* r = raw(key);
  if (r) {
    long long x = 0;
    const std::string s = trim(r->value);
    if (!(addr ? parse_addr(s, x) : parse_decimal(s, x))) bad(key, *r, accepted);
    v = x;
    if (v < min || v > max) bad(key, *r, accepted);
  }
  // Addresses read back as they are written: 0x hexadecimal.
  record(key, addr ? hex(v) : std::to_string(v), accepted, desc, r != nullptr);
  return v;
}

int64_t Config::get_int(const std::string& key, int64_t def, int64_t min, int64_t max,
                        const std::string& desc) {
  return get_integer(key, def, min, max, desc,
                     "a decimal integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]",
                     false);
}

int64_t Config::get_addr(const std::string& key, int64_t def, int64_t min, int64_t max,
                         const std::string& desc) {
  return get_integer(key, def, min, max, desc,
                     "an address (decimal or 0x hexadecimal) in [" + hex(min) + ", " + hex(max) + "]",
                     true);
}

double Config::get_double(const std::string& key, double def, double min, double max,
                          const std::string& desc) {
  std::string accepted = "a number in [" + fmt_double(min) + ", " + fmt_double(max) + "]";
  double v = def;
  const Raw* r = raw(key);
  if (r) {
    std::string s = trim(r->value);
    char* end = nullptr;
    // Decimal only: strtod would also read hexadecimal ("0x96"), "inf" and "nan".
    const bool decimal = s.find_first_not_of("0123456789+-.eE") == std::string::npos;
    v = std::strtod(s.c_str(), &end);
    if (s.empty() || !decimal || *end != '\0' || !std::isfinite(v)) bad(key, *r, accepted);
    if (v < min || v > max) bad(key, *r, accepted);
  }
  record(key, fmt_double(v), accepted, desc, r != nullptr);
  return v;
}

void Config::set_effective(const std::string& key, double v, const std::string& why) {
  auto it = used_.find(key);
  if (it == used_.end()) throw std::logic_error("Config::set_effective: '" + key + "' was not read");
  it->second.value = fmt_double(v);
  if (it->second.desc.find(why) == std::string::npos) it->second.desc += " (" + why + ")";
}

bool Config::get_bool(const std::string& key, bool def, const std::string& desc) {
  const std::string accepted = "true, false, 1, 0, yes, no, on or off";
  bool v = def;
  const Raw* r = raw(key);
  if (r) {
    std::string s = trim(r->value);
    std::transform(s.begin(), s.end(), s.begin(), ::tolower);
    if (s == "true" || s == "1" || s == "yes" || s == "on") v = true;
    else if (s == "false" || s == "0" || s == "no" || s == "off") v = false;
    else bad(key, *r, accepted);
  }
  record(key, v ? "true" : "false", accepted, desc, r != nullptr);
  return v;
}

std::string Config::get_string(const std::string& key, const std::string& def,
                               const std::vector<std::string>& acc, const std::string& desc) {
  std::string accepted;
  for (size_t i = 0; i < acc.size(); ++i) accepted += (i ? ", " : "") + (acc[i].empty() ? std::string("'' (none)") : acc[i]);
  accepted = acc.empty() ? "any text" : "one of " + accepted;
  std::string v = def;
  const Raw* r = raw(key);
  if (r) {
    v = trim(r->value);
    if (!acc.empty() && std::find(acc.begin(), acc.end(), v) == acc.end()) bad(key, *r, accepted);
  }
  record(key, v, accepted, desc, r != nullptr);
  return v;
}

std::string Config::get_path(const std::string& key, const std::string& def,
                             const std::string& desc) {
  return get_string(key, def, {}, desc);
}

std::string Config::get_input_file(const std::string& key, const std::string& def,
                                   const std::string& desc) {
  const std::string v = get_string(key, def, {}, desc);
  if (!v.empty()) {
    const std::string why = input_file_problem(v);
    if (!why.empty()) fail(key, why + "; accepted the path of a readable, non-empty file");
  }
  used_[key].accepted = "a readable, non-empty file, or empty for none";
  return v;
}

std::string Config::get_output_file(const std::string& key, const std::string& def,
                                    const std::string& desc, bool prefix) {
  const std::string v = get_string(key, def, {}, desc);
  if (!v.empty()) {
    const std::string why = output_path_problem(prefix ? v + "zvp_probe" : v);
    if (!why.empty())
      fail(key, why + (prefix ? "; accepted the start of file names in a writable folder"
                              : "; accepted a file path in a writable folder"));
  }
  used_[key].accepted = prefix ? "the start of output file names, or empty for none"
                               : "an output file path, or empty for none";
  return v;
}

void Config::check_all_used() const {
  for (const auto& kv : raw_) {
    if (!used_.count(kv.first)) {
      // Suggest keys of the same section.
      std::string section = kv.first.substr(0, kv.first.rfind('.'));
      std::string known;
      for (const auto& k : order_)
        if (k.compare(0, section.size() + 1, section + ".") == 0)
          known += (known.empty() ? "" : ", ") + k.substr(section.size() + 1);
      throw ConfigError("config error: " + kv.second.origin + ": unknown key '" + kv.first + "'" +
                        (known.empty() ? std::string(" (no such section)")
                                       : " (keys of [" + section + "]: " + known + ")"));
    }
  }
}

void Config::dump_ini(std::ostream& os) const {
  std::map<std::string, std::vector<std::string>> by_section;
  std::vector<std::string> sections;
  for (const auto& k : order_) {
    std::string s = k.substr(0, k.rfind('.'));
    if (!by_section.count(s)) sections.push_back(s);
    by_section[s].push_back(k);
  }
  for (const auto& s : sections) {
    os << "[" << s << "]\n";
    for (const auto& k : by_section[s]) {
      const Used& u = used_.at(k);
      os << "# " << u.desc << " (" << u.accepted << ")" << (u.given ? "" : " [default]") << "\n";
      os << k.substr(s.size() + 1) << " = " << u.value << "\n";
    }
    os << "\n";
  }
}

nlohmann::json Config::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& k : order_) j[k] = used_.at(k).value;
  return j;
}

}  // namespace zvp
