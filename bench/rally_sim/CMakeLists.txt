# The pipeline's planning cost per re-plan (issue 7: "a few ms at most"): the
# return plan plus the joint-space stroke (planJointStroke) for the serves of
# config/world.yaml, against session 1's Cartesian planStroke in the same run.
if(TARGET tt_rally)
  tt_benchmark(tt_stroke_planning_bench SOURCES stroke_planning_bench.cpp DEPS tt_rally tt_core)
endif()
