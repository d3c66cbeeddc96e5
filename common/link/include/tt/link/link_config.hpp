// config/link.yaml loaded into the typed settings of both link ends.
#pragma once

#include <string>

#include "tt/core/config.hpp"
#include "tt/link/consumer.hpp"
#include "tt/link/producer.hpp"

namespace tt::link {

struct LinkConfig {
  ConsumerConfig consumer;
  ProducerConfig producer;
};

/// Loads and validates a link.yaml; throws tt::config::ConfigError naming
/// file, key and value on any problem, including unknown keys.
LinkConfig loadLinkConfig(const std::string& path);
/// The same from an open reader (the document root); calls finish().
LinkConfig loadLinkConfig(const tt::config::Reader& root);

}  // namespace tt::link
