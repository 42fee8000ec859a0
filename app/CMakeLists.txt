add_executable(hbac-cli cli/main.cpp)
target_link_libraries(hbac-cli PRIVATE hbac_core hbac_warnings)
install(TARGETS hbac-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
