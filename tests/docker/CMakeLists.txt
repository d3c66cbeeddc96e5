# Deployment checks: Dockerfiles, compose file, the two-host scripts.
tt_test(tt_docker_tests SOURCES dockerfile_test.cpp compose_test.cpp DEPS yaml-cpp LABELS unit TIMEOUT 120)
# Needs root for network namespaces (skips otherwise); not for the sanitizer run.
tt_test(tt_two_hosts_tests SOURCES two_hosts_test.cpp LABELS integration TIMEOUT 120)
# GCC 12 under the sanitizers warns falsely inside std::regex (-Wmaybe-uninitialized).
if((TT_SANITIZE OR TT_TSAN) AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(tt_docker_tests PRIVATE -Wno-maybe-uninitialized)
endif()
