// Configuration: INI files with sections (Boost.Program_options parser), every key
// overridable from the command line (--set section.key=value).
//
// Components read their keys while they are built: get_*() records the key with its default,
// range and description and checks type and range at once. After elaboration,
// check_all_used() rejects any key of the file or of --set that no component read, so a typo
// never goes unnoticed. Every error is a ConfigError naming the origin (file or --set), the
// key, the value and what is accepted; scenario binaries turn it into exit code 2.
#pragma once
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "platform/sim/output_file.h"

namespace zvp {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Limits of a configuration file: a text file (UTF-8, no control characters but tab and line
// ends) of at most this many bytes.
constexpr uint64_t kMaxConfigFileBytes = 1u << 20;

// "" when `s` is valid UTF-8 without control characters (tab allowed), else what is wrong.
std::string text_problem(const std::string& s);

class Config {
 public:
  // Loads an INI file; later files and overrides win over earlier ones.
  void load_file(const std::string& path);
  // "section.key=value".
  void add_override(const std::string& assignment);
  void set_default_origin(const std::string& o) { origin_default_ = o; }
  // Loads an INI file as a layer of defaults (e.g. a system's default block design): its keys
  // apply only where no file or --set gives the key, and keys of it that nothing reads are not
  // errors (a design may be cut down by the user's own keys).
  void load_defaults(const std::string& path);
  // One default of that kind, set by the system (e.g. an accelerator's frame size that follows
  // the input image): applies unless a file, --set or an earlier default gives the key.
  void add_default(const std::string& key, const std::string& value, const std::string& origin);

  int64_t get_int(const std::string& key, int64_t def, int64_t min, int64_t max,
                  const std::string& desc);
  double get_double(const std::string& key, double def, double min, double max,
                    const std::string& desc);
  bool get_bool(const std::string& key, bool def, const std::string& desc);
  std::string get_string(const std::string& key, const std::string& def,
                         const std::vector<std::string>& accepted, const std::string& desc);
  std::string get_path(const std::string& key, const std::string& def, const std::string& desc);
  // An address or size: decimal or 0x-prefixed hexadecimal (every other integer is decimal).
  int64_t get_addr(const std::string& key, int64_t def, int64_t min, int64_t max,
                   const std::string& desc);
  // A file the run reads: empty (none) or an existing, readable, non-empty regular file.
  std::string get_input_file(const std::string& key, const std::string& def,
                             const std::string& desc);
  // A file the run writes: empty (none) or a path that can be created now (checked before the
  // run, so a bad path is refused before anything is simulated). With `prefix`, the value is
  // the start of several file names (e.g. "out/frame_") and its folder is checked.
  std::string get_output_file(const std::string& key, const std::string& def,
                              const std::string& desc, bool prefix = false);

  bool has(const std::string& key) const { return raw_.count(key) != 0; }
  // Given in a file, with --set or by a layer of defaults (load_defaults).
  bool has_value(const std::string& key) const { return raw(key) != nullptr; }
  // Every key given in a file or with --set.
  std::vector<std::string> keys_given() const {
    std::vector<std::string> v;
    for (const auto& kv : raw_) v.push_back(kv.first);
    return v;
  }

  // A key read earlier whose effective value another key decides (e.g. an HP port clock that
  // follows its accelerator's FCLK): the dump and the report show `v`, and why.
  void set_effective(const std::string& key, double v, const std::string& why);

  // Throws ConfigError for keys given but never read.
  void check_all_used() const;
  // A consistency check between keys: throws ConfigError naming both.
  [[noreturn]] void fail(const std::string& key, const std::string& why) const;

  // Effective configuration: every key read, with its value (given or default).
  void dump_ini(std::ostream& os) const;
  nlohmann::json to_json() const;
  const std::vector<std::string>& files() const { return files_; }

 private:
  struct Raw {
    std::string value;
    std::string origin;  // file path or "--set"
  };
  struct Used {
    std::string value;
    std::string desc;
    std::string accepted;
    bool given;
  };
  void load_file(const std::string& path, int depth, const std::string& included_from);
  void check_key_name(const std::string& key, const std::string& origin) const;
  const Raw* raw(const std::string& key) const;
  int64_t get_integer(const std::string& key, int64_t def, int64_t min, int64_t max,
                      const std::string& desc, const std::string& accepted, bool addr);
  [[noreturn]] void bad(const std::string& key, const Raw& r, const std::string& accepted) const;
  void record(const std::string& key, const std::string& value, const std::string& accepted,
              const std::string& desc, bool given);

  std::map<std::string, Raw> raw_;
  std::map<std::string, Raw> defaults_;  // load_defaults() layers
  std::map<std::string, Used> used_;
  std::vector<std::string> order_;
  std::vector<std::string> files_;
  std::string origin_default_ = "default";
};

}  // namespace zvp
