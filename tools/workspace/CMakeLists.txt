# tt_workspace: samples the arm's joint space, plots workspace sections (PNG via
# gnuplot, like the paper's Figure 4) and reports the reachable part of the stroke plane.
tt_library(tt_workspace_analysis SOURCES src/workspace.cpp DEPS tt_kinematics tt_geometry)
tt_executable(tt_workspace SOURCES src/main.cpp DEPS tt_workspace_analysis tt_kinematics tt_core CLI11::CLI11)
target_compile_definitions(tt_workspace PRIVATE TT_CONFIG_DIR="${TT_CONFIG_DIR}")
