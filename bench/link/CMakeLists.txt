# tt_link_bench: latency (loopback, veth), throughput and clock-offset figures;
# results in docs/benchmarks/link.md.
tt_executable(tt_link_bench SOURCES link_bench.cpp DEPS tt_link tt_core CLI11::CLI11 fmt::fmt)
