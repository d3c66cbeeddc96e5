#include "tt/detection/detector_config.hpp"

#include <gtest/gtest.h>

#include "tt/core/config.hpp"
#include "tt/detection/detector.hpp"

namespace tt::detection {
namespace {

TEST(DetectorConfig, LoadsTheShippedDefaults) {
  const DetectorConfig c = loadDetectorConfig(std::string(TT_CONFIG_DIR) + "/vision.yaml");
  EXPECT_EQ(c.acquire_stride, 2);
  EXPECT_EQ(c.segmentation.hue_min, 5);
  EXPECT_EQ(c.segmentation.hue_max, 25);
  EXPECT_DOUBLE_EQ(c.segmentation.signal_weights_bgr[0], -1.0);
  EXPECT_EQ(c.edge.rays, 64);
  EXPECT_NO_THROW(Detector{c});
}

DetectorConfig fromYaml(const std::string& yaml) {
  const auto root = tt::config::Reader::fromString(yaml, "test.yaml");
  const auto d = root.child("detector");
  DetectorConfig c = readDetectorConfig(d);
  d.finish();
  return c;
}

void expectError(const std::string& yaml, const std::string& fragment) {
  try {
    fromYaml(yaml);
    FAIL() << "no error for " << yaml;
  } catch (const tt::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos) << e.what();
  }
}

TEST(DetectorConfig, BadValuesNameTheKey) {
  expectError("detector: {acquire_stride: 0}", "acquire_stride");
  expectError("detector: {segmentation: {hue_min: 200}}", "hue_min");
  expectError("detector: {segmentation: {sat_min: 200, sat_max: 100}}", "sat_min");
  expectError("detector: {segmentation: {gain_bgr: [1, 2]}}", "gain_bgr");
  expectError("detector: {segmentation: {gain_bgr: [1, 2, 50]}}", "gain_bgr");
  expectError("detector: {shape: {min_radius_px: 20, max_radius_px: 10}}", "min_radius_px");
  expectError("detector: {edge: {rays: 16, min_points: 20}}", "min_points");
  expectError("detector: {edge: {step_px: abc}}", "step_px");
  expectError("detector: {shape: {min_radus_px: 3}}", "min_radus_px");  // typo
}

TEST(DetectorConfig, PartialMappingKeepsDefaults) {
  const DetectorConfig c = fromYaml("detector: {segmentation: {hue_min: 170, hue_max: 10}}");
  EXPECT_EQ(c.segmentation.hue_min, 170);
  EXPECT_EQ(c.segmentation.hue_max, 10);
  EXPECT_EQ(c.edge.rays, DetectorConfig{}.edge.rays);
}

}  // namespace
}  // namespace tt::detection
