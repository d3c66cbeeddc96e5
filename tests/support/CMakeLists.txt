# Test support: link tt_alloc_counter into a test binary to count every heap
# allocation made through operator new (used to prove hot paths allocate nothing).
tt_library(tt_alloc_counter SOURCES alloc_counter.cpp)
