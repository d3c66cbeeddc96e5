#include "tt/core/config.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>

namespace tt::config {
namespace {

std::string describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) {
    return "<empty>";
  }
  if (node.IsScalar()) {
    return "'" + node.Scalar() + "'";
  }
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

template <typename T>
constexpr const char* typeName() {
  if constexpr (std::is_same_v<T, bool>) {
    return "a boolean";
  } else if constexpr (std::is_integral_v<T>) {
    return "an integer";
  } else if constexpr (std::is_floating_point_v<T>) {
    return "a number";
  } else {
    return "a string";
  }
}

}  // namespace

Reader::Reader(std::shared_ptr<State> state, const YAML::Node& node, std::string path)
    : state_(std::move(state)), node_(node), path_(std::move(path)) {}

Reader Reader::loadFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw ConfigError(path + ": cannot open config file");
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  return fromString(buffer.str(), path);
}

Reader Reader::fromString(std::string_view yaml, std::string source) {
  auto state = std::make_shared<State>();
  state->source = std::move(source);
  try {
    state->root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    throw ConfigError(state->source + ": invalid YAML at line " + std::to_string(e.mark.line + 1) +
                      ": " + e.msg);
  }
  if (state->root.IsNull()) {
    state->root = YAML::Node(YAML::NodeType::Map);
  }
  if (!state->root.IsMap()) {
    throw ConfigError(state->source + ": the top level must be a mapping of keys");
  }
  YAML::Node root = state->root;
  return Reader(std::move(state), root, "");
}

std::string Reader::pathOf(std::string_view key) const {
  if (path_.empty()) {
    return std::string(key);
  }
  return path_ + "." + std::string(key);
}

void Reader::fail(std::string_view key, std::string_view message) const {
  failValue(key, node_[std::string(key)], message);
}

void Reader::failValue(std::string_view key, const YAML::Node& value,
                       std::string_view message) const {
  throw ConfigError(state_->source + ": key '" + pathOf(key) + "' = " + describe(value) + ": " +
                    std::string(message));
}

YAML::Node Reader::lookup(std::string_view key) const {
  YAML::Node value = node_[std::string(key)];
  if (!value.IsDefined() || value.IsNull()) {
    throw ConfigError(state_->source + ": missing required key '" + pathOf(key) + "'");
  }
  return value;
}

void Reader::markConsumed(std::string_view key) const {
  state_->consumed.insert(pathOf(key));
}

bool Reader::has(std::string_view key) const {
  YAML::Node value = node_[std::string(key)];
  return value.IsDefined() && !value.IsNull();
}

template <typename T>
T Reader::convert(std::string_view key, const YAML::Node& value) const {
  if (!value.IsScalar()) {
    failValue(key, value, std::string("expected ") + typeName<T>());
  }
  T result{};
  if constexpr (std::is_same_v<T, std::string>) {
    result = value.Scalar();
  } else {
    try {
      result = value.as<T>();
    } catch (const YAML::Exception&) {
      failValue(key, value, std::string("expected ") + typeName<T>());
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(result)) {
        failValue(key, value, "expected a finite number");
      }
    }
  }
  return result;
}

template <typename T>
void Reader::checkRange(std::string_view key, const YAML::Node& value, T v, T lo, T hi) const {
  if (v < lo || v > hi) {
    std::ostringstream range;
    range << "out of range [" << lo << ", " << hi << "]";
    failValue(key, value, range.str());
  }
}

template <typename T>
T Reader::get(std::string_view key) const {
  YAML::Node value = lookup(key);
  markConsumed(key);
  return convert<T>(key, value);
}

template <typename T>
T Reader::get(std::string_view key, T lo, T hi) const {
  YAML::Node value = lookup(key);
  markConsumed(key);
  T v = convert<T>(key, value);
  checkRange(key, value, v, lo, hi);
  return v;
}

template <typename T>
T Reader::getOr(std::string_view key, T fallback) const {
  if (!has(key)) {
    markConsumed(key);
    return fallback;
  }
  return get<T>(key);
}

template <typename T>
T Reader::getOr(std::string_view key, T fallback, T lo, T hi) const {
  if (!has(key)) {
    markConsumed(key);
    return fallback;
  }
  return get<T>(key, lo, hi);
}

template <typename T>
std::vector<T> Reader::getVector(std::string_view key, std::size_t expected_size) const {
  YAML::Node value = lookup(key);
  markConsumed(key);
  if (!value.IsSequence()) {
    failValue(key, value, std::string("expected a list of ") + typeName<T>() + "s");
  }
  if (expected_size != 0 && value.size() != expected_size) {
    failValue(key, value,
              "expected " + std::to_string(expected_size) + " values, got " +
                  std::to_string(value.size()));
  }
  std::vector<T> result;
  result.reserve(value.size());
  for (std::size_t i = 0; i < value.size(); ++i) {
    result.push_back(convert<T>(std::string(key) + "[" + std::to_string(i) + "]", value[i]));
  }
  return result;
}

std::string Reader::getEnum(std::string_view key, const std::vector<std::string>& allowed) const {
  auto value = get<std::string>(key);
  for (const auto& a : allowed) {
    if (a == value) {
      return value;
    }
  }
  std::string list;
  for (const auto& a : allowed) {
    list += (list.empty() ? "" : ", ") + a;
  }
  fail(key, "expected one of: " + list);
}

std::string Reader::getEnumOr(std::string_view key, const std::vector<std::string>& allowed,
                              const std::string& fallback) const {
  if (!has(key)) {
    markConsumed(key);
    return fallback;
  }
  return getEnum(key, allowed);
}

Reader Reader::child(std::string_view key) const {
  YAML::Node value = lookup(key);
  if (!value.IsMap()) {
    failValue(key, value, "expected a mapping of keys");
  }
  markConsumed(key);
  state_->descended.insert(pathOf(key));
  return Reader(state_, value, pathOf(key));
}

std::optional<Reader> Reader::optionalChild(std::string_view key) const {
  if (!has(key)) {
    markConsumed(key);
    return std::nullopt;
  }
  return child(key);
}

std::vector<Reader> Reader::list(std::string_view key) const {
  YAML::Node value = lookup(key);
  if (!value.IsSequence()) {
    failValue(key, value, "expected a list");
  }
  markConsumed(key);
  state_->descended.insert(pathOf(key));
  std::vector<Reader> items;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string item_path = pathOf(key) + "[" + std::to_string(i) + "]";
    if (!value[i].IsMap()) {
      throw ConfigError(state_->source + ": key '" + item_path + "' = " + describe(value[i]) +
                        ": expected a mapping of keys");
    }
    state_->consumed.insert(item_path);
    state_->descended.insert(item_path);
    items.emplace_back(Reader(state_, value[i], item_path));
  }
  return items;
}

std::vector<std::string> Reader::keys() const {
  std::vector<std::string> result;
  for (const auto& kv : node_) {
    result.push_back(kv.first.as<std::string>());
  }
  return result;
}

void Reader::finishNode(const YAML::Node& node, const std::string& path) const {
  auto join = [&](const std::string& key) { return path.empty() ? key : path + "." + key; };
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key_path = join(kv.first.as<std::string>());
      if (state_->consumed.count(key_path) == 0) {
        throw ConfigError(state_->source + ": unknown key '" + key_path +
                          "' (misspelt, or not used by this program)");
      }
      if (state_->descended.count(key_path) != 0) {
        finishNode(kv.second, key_path);
      }
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string item_path = path + "[" + std::to_string(i) + "]";
      if (state_->descended.count(item_path) != 0) {
        finishNode(node[i], item_path);
      }
    }
  }
}

void Reader::finish() const {
  finishNode(node_, path_);
}

#define TT_CONFIG_INSTANTIATE(T)                          \
  template T Reader::get<T>(std::string_view) const;      \
  template T Reader::getOr<T>(std::string_view, T) const; \
  template std::vector<T> Reader::getVector<T>(std::string_view, std::size_t) const;
#define TT_CONFIG_INSTANTIATE_NUMBER(T)                    \
  TT_CONFIG_INSTANTIATE(T)                                 \
  template T Reader::get<T>(std::string_view, T, T) const; \
  template T Reader::getOr<T>(std::string_view, T, T, T) const;

TT_CONFIG_INSTANTIATE(bool)
TT_CONFIG_INSTANTIATE(std::string)
TT_CONFIG_INSTANTIATE_NUMBER(int)
TT_CONFIG_INSTANTIATE_NUMBER(unsigned)
TT_CONFIG_INSTANTIATE_NUMBER(std::int64_t)
TT_CONFIG_INSTANTIATE_NUMBER(std::uint64_t)
TT_CONFIG_INSTANTIATE_NUMBER(double)

#undef TT_CONFIG_INSTANTIATE
#undef TT_CONFIG_INSTANTIATE_NUMBER

}  // namespace tt::config
