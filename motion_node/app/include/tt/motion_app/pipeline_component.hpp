// The ball pipeline (motion_node/pipeline) as a motion_node component: each
// observation goes to the pipeline on the run-loop thread; its plans reach
// the servo through referenceSource() (give it to the servo component).
#pragma once

#include <memory>
#include <string>

#include "tt/motion_app/component.hpp"
#include "tt/servo/reference_source.hpp"

namespace tt::motion_app {

class PipelineComponentApi : public Component {
 public:
  [[nodiscard]] virtual servo::ReferenceSource& referenceSource() noexcept = 0;
};

/// Loads <config_dir>/{pipeline,ball,strokes,robot}.yaml; throws
/// tt::config::ConfigError for bad configuration.
std::unique_ptr<PipelineComponentApi> makePipelineComponent(const std::string& config_dir,
                                                            const Clock& clock);

}  // namespace tt::motion_app
