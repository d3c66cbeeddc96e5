// JSON string literal for --stats-json (off the hot path): quotes, escapes
// '"', '\' and control bytes; peer names are bytes a peer sent, so anything
// goes in.
#pragma once

#include <string>
#include <string_view>

namespace tt::motion_app {

[[nodiscard]] std::string jsonString(std::string_view text);

}  // namespace tt::motion_app
