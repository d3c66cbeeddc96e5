# tt_plot_stroke: plans a stroke (the paper's loop stroke by default) and plots
# racket and joint trajectories (PNG via gnuplot, like the paper's Figure 8).
tt_executable(tt_plot_stroke SOURCES main.cpp DEPS tt_kinematics tt_geometry tt_core CLI11::CLI11)
target_compile_definitions(tt_plot_stroke PRIVATE TT_CONFIG_DIR="${TT_CONFIG_DIR}")
