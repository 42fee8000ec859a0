cmake_minimum_required(VERSION 3.21)
project(hbac-workbench VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Hierarchical backpropagated adaptive critics: a workbench")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CTest)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(Threads REQUIRED)
find_package(Qt6 6.2 REQUIRED COMPONENTS Core Concurrent Gui Widgets PrintSupport Svg Test)
find_package(QCustomPlotQt6 REQUIRED)
qt_standard_project_setup()

# Warnings for every target of this project.
add_library(hbac_warnings INTERFACE)
target_compile_options(hbac_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)

add_subdirectory(core)
add_subdirectory(widgets)
add_subdirectory(app)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
# cpack (and its check in the suite) packages what is built instead of building everything first.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
add_subdirectory(packaging)
