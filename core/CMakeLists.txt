# The learning engine: C++20, Eigen and nlohmann-json only (no Qt).
configure_file(Version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/hbac/Version.hpp @ONLY)

add_library(hbac_core STATIC
  src/AgentFile.cpp
  src/Bac.cpp
  src/CartPole.cpp
  src/Config.cpp
  src/ParameterTable.cpp
  src/DirectBac.cpp
  src/Files.cpp
  src/Pretraining.cpp
  src/GaussianNet.cpp
  src/GridSweep.cpp
  src/SweepMerge.cpp
  src/HierarchicalBac.cpp
  src/HierarchicalBacState.cpp
  src/IndirectBac.cpp
  src/Inspect.cpp
  src/LearningCurve.cpp
  src/Numbers.cpp
  src/ResponseInduction.cpp
  src/ResultTable.cpp
  src/Roles.cpp
  src/Run.cpp
  src/RunSpec.cpp
  src/StateJson.cpp
  src/Statistics.cpp
  src/Study.cpp
  src/Parallel.cpp
  src/Records.cpp
  src/SweepReport.cpp
  src/Trainer.cpp
)
target_include_directories(hbac_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(hbac_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE hbac_warnings)
target_compile_definitions(hbac_core PUBLIC EIGEN_MPL2_ONLY)
set_target_properties(hbac_core PROPERTIES AUTOMOC OFF) # no Qt here

# The network loops call a branch-free exponential; with trapping math off (which changes no
# result, it only lets the compiler assume no floating-point traps are enabled) the clamp in it
# becomes a vector max and the loop over hidden units vectorises.
set_source_files_properties(src/GaussianNet.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
