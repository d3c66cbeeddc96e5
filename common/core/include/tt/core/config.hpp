// Typed, validated access to YAML configuration files.
//
// A Reader is a view of one YAML mapping that knows the file it came from and
// its key path, so every error names file, key and value. Every key read is
// recorded; Reader::finish() on the root then rejects any key nobody read, so
// a typo in a config file fails loudly instead of silently using a default.
//
//   auto root = tt::config::Reader::loadFile("config/link.yaml");
//   auto link = root.child("link");
//   settings.port = link.get<int>("port", 1, 65535);
//   settings.timeout_s = link.getOr<double>("heartbeat_timeout_s", 0.5);
//   root.finish();
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tt::config {

/// Thrown for any configuration problem; what() names file, key and value.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Reader {
 public:
  /// Parses a file; throws ConfigError if it is missing or not valid YAML.
  static Reader loadFile(const std::string& path);
  /// Parses YAML text; `source` names it in errors (e.g. "--set flag").
  static Reader fromString(std::string_view yaml, std::string source);

  /// Required scalar; throws if missing or of the wrong type.
  template <typename T>
  T get(std::string_view key) const;
  /// Required number within [lo, hi].
  template <typename T>
  T get(std::string_view key, T lo, T hi) const;
  /// Optional scalar with a default.
  template <typename T>
  T getOr(std::string_view key, T fallback) const;
  /// Optional number with a default, within [lo, hi] when present.
  template <typename T>
  T getOr(std::string_view key, T fallback, T lo, T hi) const;
  /// Required sequence of scalars; `expected_size` 0 means any length.
  template <typename T>
  std::vector<T> getVector(std::string_view key, std::size_t expected_size = 0) const;
  /// Required string that must be one of `allowed`.
  std::string getEnum(std::string_view key, const std::vector<std::string>& allowed) const;
  std::string getEnumOr(std::string_view key, const std::vector<std::string>& allowed,
                        const std::string& fallback) const;

  [[nodiscard]] bool has(std::string_view key) const;
  /// Required nested mapping.
  [[nodiscard]] Reader child(std::string_view key) const;
  /// Nested mapping if present.
  [[nodiscard]] std::optional<Reader> optionalChild(std::string_view key) const;
  /// Required sequence of mappings.
  [[nodiscard]] std::vector<Reader> list(std::string_view key) const;
  /// The keys of this mapping, in file order (for maps keyed by name).
  [[nodiscard]] std::vector<std::string> keys() const;

  /// Throws ConfigError naming `key` and its value with `message`, for checks
  /// the typed getters cannot express (e.g. "min must be below max").
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;

  /// Rejects every key of the whole document that no getter read. Call once on
  /// the root after loading everything.
  void finish() const;

  [[nodiscard]] const std::string& source() const { return state_->source; }
  /// Full key path of `key` below this mapping, e.g. "joints[2].limit".
  [[nodiscard]] std::string pathOf(std::string_view key) const;

 private:
  struct State {
    std::string source;
    YAML::Node root;
    std::set<std::string> consumed;   // leaf or whole-value paths
    std::set<std::string> descended;  // mapping paths opened with child()/list()
  };
  Reader(std::shared_ptr<State> state, const YAML::Node& node, std::string path);

  [[nodiscard]] YAML::Node lookup(std::string_view key) const;  // required
  [[noreturn]] void failValue(std::string_view key, const YAML::Node& value,
                              std::string_view message) const;
  template <typename T>
  T convert(std::string_view key, const YAML::Node& value) const;
  template <typename T>
  void checkRange(std::string_view key, const YAML::Node& value, T v, T lo, T hi) const;
  void markConsumed(std::string_view key) const;
  void finishNode(const YAML::Node& node, const std::string& path) const;

  std::shared_ptr<State> state_;
  YAML::Node node_;
  std::string path_;
};

}  // namespace tt::config
