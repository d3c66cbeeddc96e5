// The simulated rally (tools/rally_sim, deterministic: manual clock, seeded
// balls and noise) at the figures docs/benchmarks/rally_sim.md documents for
// this configuration: `tt_rally_sim --serves 30 --same-physics`, the first 30
// usable real rally balls of config/world.yaml's seed flying with ball.yaml's
// model (the 500-ball figures there predate the world's own physics), 1 mm
// noise (seed 1), 10 ms latency. The real-time main job stays a printed
// figure (tests/main_job).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tt/rally/rally.hpp"
#include "tt/world/ball_states.hpp"
#include "tt/world/rally_summary.hpp"

namespace tt::rally {
namespace {

// docs/benchmarks/rally_sim.md, "The test's configuration" (measured with
// `tt_rally_sim --serves 30 --same-physics`).
constexpr int kDocumentedReachable = 28;
constexpr int kDocumentedReturned = 18;
constexpr double kDocumentedLandingMedianM = 0.1033;
constexpr double kDocumentedInterceptMedianM = 0.0124;
constexpr int kDocumentedCollisions = 0;

// The balls' file of config/world.yaml (../shared/data, absent on some machines).
bool haveRallyBalls(const world::WorldConfig& w) {
  return std::filesystem::exists(w.balls_file);
}

TEST(RallySimTest, ThirtyRealBallsMeetTheDocumentedFigures) {
  RallySettings settings;
  settings.config_dir = TT_CONFIG_DIR;  // noise seed 1, 1 mm, 10 ms: the tool's defaults
  settings.same_physics = true;
  const RallySim sim(settings);
  if (!haveRallyBalls(sim.world())) {
    GTEST_SKIP() << "real rally balls not found at " << sim.world().balls_file;
  }
  world::IncomingOptions options;
  options.fallback_when_missing = false;
  constexpr int kBalls = 30;
  const world::IncomingPlan plan = world::planIncoming(sim.world(), kBalls, options);
  ASSERT_EQ(plan.serves.size(), static_cast<std::size_t>(kBalls));
  std::vector<world::ServeOutcome> outcomes;
  // As tt_rally_sim plays them: the estimator carries what it learns online.
  estimation::LearnedBallModel learned;
  for (const world::PlannedServe& serve : plan.serves) {
    const ServeRun run = sim.play(serve, learned);
    learned = run.learned;
    outcomes.push_back(run.outcome);
  }
  const world::RallySummary s = world::summarize(outcomes);
  std::printf("%s", world::formatSummary(s).c_str());
  // docs/benchmarks/rally_sim.md, "The test's configuration". The run is
  // deterministic, so the documented counts are asserted as they are (a
  // better pipeline may exceed them); the medians get 1 mm for floating-point
  // differences between compilers.
  EXPECT_GE(s.reachable, kDocumentedReachable);
  EXPECT_GE(s.returned_reachable, kDocumentedReturned);
  EXPECT_LE(s.landing_error_median, kDocumentedLandingMedianM + 1e-3);
  EXPECT_LE(s.intercept_error_median, kDocumentedInterceptMedianM + 1e-3);
  // The goal the docs say is met: landing <= 150 mm median (issue 11). The
  // returned share's 90 % is not met (the docs say so) and is not asserted.
  EXPECT_LE(s.landing_error_median, 0.150);
  EXPECT_EQ(s.collisions, kDocumentedCollisions);
}

}  // namespace
}  // namespace tt::rally
