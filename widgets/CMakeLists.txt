# Qt Widgets that draw and edit; no learning logic (the parameter panel reads the core's table of
# documented parameters for units, ranges and tooltips).
add_library(hbac_widgets STATIC
  CartPoleView.cpp CartPoleView.h
  NetworkDiagram.cpp NetworkInspector.cpp NetworkInspector.h
  ParameterPanel.cpp ParameterPanel.h
  PhaseStepper.cpp PhaseStepper.h
  PhaseWording.cpp PhaseWording.h
  PlotStyle.cpp PlotStyle.h
  StudyChart.cpp StudyChart.h
  SweepCharts.cpp SweepCharts.h
  TrainingPlots.cpp TrainingPlotsExport.cpp TrainingPlots.h
  PlotLayout.cpp PlotLayout.h
  RunStatus.cpp RunStatus.h
  EventLog.cpp EventLog.h
  Snapshot.h
)
set_target_properties(hbac_widgets PROPERTIES AUTOMOC ON)
target_include_directories(hbac_widgets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hbac_widgets
  PUBLIC Qt6::Widgets Qt6::PrintSupport Qt6::Svg QCustomPlotQt6::QCustomPlotQt6 hbac_core
  PRIVATE hbac_warnings)
