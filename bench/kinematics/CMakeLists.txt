# Kinematics benchmarks: our CLIK step against Orocos KDL 1.5 side by side
# (KDL is allowed in benchmarks only), and whole-stroke planning.
find_package(orocos_kdl QUIET)
tt_benchmark(tt_kinematics_bench SOURCES kinematics_bench.cpp DEPS tt_kinematics tt_core)
if(orocos_kdl_FOUND)
  target_compile_definitions(tt_kinematics_bench PRIVATE TT_HAVE_KDL=1)
  target_include_directories(tt_kinematics_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(tt_kinematics_bench PRIVATE ${orocos_kdl_LIBRARIES})
else()
  message(STATUS "Orocos KDL not found: tt_kinematics_bench runs without the KDL comparison")
endif()
