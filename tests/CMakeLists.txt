set(CMAKE_AUTOMOC ON)
# One QtTest executable per concept; each is one CTest test run on the offscreen platform.
function(hbac_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE hbac_core Qt6::Test hbac_warnings ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    HBAC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HBAC_CLI="$<TARGET_FILE:hbac-cli>"
    HBAC_GUI="$<TARGET_FILE:hbac>")
  add_test(NAME ${name} COMMAND ${name})
  # QtTest's own limit of one test function (300 s by default) is lifted to CTest's: under the
  # sanitizers the README's examples alone take longer than that.
  # A wide margin for a shared machine: the longest test takes about 210 s alone, about 600 s
  # beside two busy processes; CTest's default of 1500 s was once too little with three.
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen;QTEST_FUNCTION_TIMEOUT=1500000"
                                          TIMEOUT 3600)
endfunction()

hbac_add_test(tst_cartpole SOURCES core/tst_cartpole.cpp)
hbac_add_test(tst_gaussiannet SOURCES core/tst_gaussiannet.cpp)
hbac_add_test(tst_bac SOURCES core/tst_bac.cpp)
hbac_add_test(tst_config SOURCES core/tst_config.cpp)
hbac_add_test(tst_experiment SOURCES core/tst_experiment.cpp)
# The bench's hand-fused Direct BAC step (app/cli/commands/FusedDirectBac.hpp), checked against the engine.
target_include_directories(tst_experiment PRIVATE ${PROJECT_SOURCE_DIR}/app/cli/commands)
hbac_add_test(tst_noalloc SOURCES core/tst_noalloc.cpp)
hbac_add_test(tst_table1 SOURCES core/tst_table1.cpp)
hbac_add_test(tst_hierarchy SOURCES core/tst_hierarchy.cpp)
hbac_add_test(tst_table2 SOURCES core/tst_table2.cpp)
hbac_add_test(tst_induction SOURCES core/tst_induction.cpp)
hbac_add_test(tst_agentfile SOURCES core/tst_agentfile.cpp)
hbac_add_test(tst_resume SOURCES core/tst_resume.cpp)
hbac_add_test(tst_fields SOURCES core/tst_fields.cpp)
hbac_add_test(tst_files SOURCES core/tst_files.cpp)
hbac_add_test(tst_gridsweep SOURCES core/tst_gridsweep.cpp)
hbac_add_test(tst_roles SOURCES core/tst_roles.cpp)
hbac_add_test(tst_study SOURCES core/tst_study.cpp)
hbac_add_test(tst_resulttable SOURCES core/tst_resulttable.cpp)
hbac_add_test(tst_divergence SOURCES core/tst_divergence.cpp)
hbac_add_test(tst_inputs SOURCES core/tst_inputs.cpp)
hbac_add_test(tst_cli SOURCES cli/tst_cli.cpp LIBS Qt6::Gui)
hbac_add_test(tst_outputs SOURCES cli/tst_outputs.cpp)
hbac_add_test(tst_mainwindow SOURCES app/tst_mainwindow.cpp LIBS hbac_gui)
hbac_add_test(tst_inspector SOURCES app/tst_inspector.cpp LIBS hbac_gui)
hbac_add_test(tst_plots SOURCES app/tst_plots.cpp LIBS hbac_gui)
# The window on a small projector, a small laptop and a large screen: one run per screen size.
hbac_add_test(tst_layout SOURCES app/tst_layout.cpp LIBS hbac_gui)
set_tests_properties(tst_layout PROPERTIES ENVIRONMENT
  "QT_QPA_PLATFORM=offscreen:configfile=${CMAKE_CURRENT_SOURCE_DIR}/app/screens/1024x768.json;QTEST_FUNCTION_TIMEOUT=1500000")
foreach(screen 1280x720 1920x1080)
  add_test(NAME tst_layout_${screen} COMMAND tst_layout)
  set_tests_properties(tst_layout_${screen} PROPERTIES TIMEOUT 3600 ENVIRONMENT
    "QT_QPA_PLATFORM=offscreen:configfile=${CMAKE_CURRENT_SOURCE_DIR}/app/screens/${screen}.json;QTEST_FUNCTION_TIMEOUT=1500000")
endforeach()
add_dependencies(tst_cli hbac-cli hbac)
# Sharded sweeps on a private single-node Slurm cluster and with GNU parallel (needs root).
hbac_add_test(tst_cluster SOURCES cli/tst_cluster.cpp)
add_dependencies(tst_cluster hbac-cli)

# The fuzz target of the loaders, replayed with seeded mutations (the coverage-guided libFuzzer
# run is in .ci/run).
add_executable(fuzz_replay fuzz/replay_main.cpp fuzz/fuzz_loaders.cpp)
target_link_libraries(fuzz_replay PRIVATE hbac_core hbac_warnings)
add_test(NAME tst_fuzz_replay COMMAND fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus 20000)
set_tests_properties(tst_fuzz_replay PROPERTIES TIMEOUT 3600)
