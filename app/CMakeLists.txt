# The command line reads its arguments with CLI11 (header-only).
find_package(CLI11 CONFIG REQUIRED)

add_executable(hbac-cli cli/main.cpp cli/Command.hpp cli/Support.hpp cli/ResultPlot.cpp cli/ResultPlot.h
  cli/commands/simulate.cpp cli/commands/train.cpp cli/commands/evaluate.cpp cli/commands/sweep.cpp
  cli/commands/merge.cpp cli/commands/reproduce.cpp cli/commands/bench.cpp cli/commands/keys.cpp
  cli/commands/roles.cpp cli/commands/figure5.cpp cli/commands/study.cpp cli/commands/table.cpp)
target_link_libraries(hbac-cli PRIVATE hbac_core hbac_widgets hbac_warnings CLI11::CLI11)
target_compile_definitions(hbac-cli PRIVATE HBAC_SOURCE_PRESETS="${PROJECT_SOURCE_DIR}/presets")
install(TARGETS hbac-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The desktop workbench: its window and worker are a library so that tests drive the real thing.
add_library(hbac_gui STATIC
  gui/ExperimentsPanel.cpp gui/ExperimentsPanelResults.cpp gui/ExperimentsPanel.h
  gui/GuiBench.cpp gui/GuiBench.h
  gui/RolesDialog.cpp gui/RolesDialog.h
  gui/ShellWord.h
  gui/SweepTableModel.cpp gui/SweepTableModel.h
  gui/LessonPanel.cpp gui/LessonPanel.h
  gui/Session.cpp gui/Session.h
  gui/MainWindow.cpp gui/MainWindow.h
  gui/MainWindowDocks.cpp gui/MainWindowFiles.cpp gui/MainWindowHelp.cpp gui/MainWindowLook.cpp gui/MainWindowRun.cpp
  gui/TrainingWorker.cpp gui/TrainingWorker.h
  gui/WorkerClient.cpp gui/WorkerClient.h
  gui/Appearance.cpp gui/Appearance.h
)
set_target_properties(hbac_gui PROPERTIES AUTOMOC ON)
target_include_directories(hbac_gui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/gui)
target_compile_definitions(hbac_gui PRIVATE HBAC_SOURCE_PRESETS="${PROJECT_SOURCE_DIR}/presets")
target_link_libraries(hbac_gui PUBLIC hbac_widgets hbac_core Qt6::Widgets Qt6::Concurrent PRIVATE hbac_warnings)

qt_add_executable(hbac gui/main.cpp)
# The application icon, for the window when the desktop's icon theme does not have it installed.
qt_add_resources(hbac "hbac_icon" PREFIX "/" BASE "${PROJECT_SOURCE_DIR}/resources"
                 FILES "${PROJECT_SOURCE_DIR}/resources/org.hbacworkbench.HbacWorkbench.svg")
target_link_libraries(hbac PRIVATE hbac_gui hbac_warnings)
install(TARGETS hbac RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
