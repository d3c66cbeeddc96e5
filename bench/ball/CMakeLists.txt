# Ball pipeline timing: estimator update + re-prediction, naive reference, return plan.
tt_benchmark(tt_ball_bench SOURCES ball_bench.cpp DEPS tt_estimation tt_strike tt_ball)
