# Executables; the only place that constructs and connects the parts (DESIGN.md).
add_subdirectory(wiring)
add_subdirectory(cli)
add_subdirectory(gui)
add_subdirectory(drive_sim)
