add_subdirectory(core)
add_subdirectory(events)
add_subdirectory(driver)
add_subdirectory(nn)
