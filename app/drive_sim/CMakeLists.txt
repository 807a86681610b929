# exobalance-drive-sim: the CiA 402 drives and sensor nodes on a CAN bus, backed by the MuJoCo
# model (hardware-in-the-loop simulation for the CAN backend; core/hw/README.md).
add_executable(exobalance-drive-sim main.cpp hil_simulation.cpp)
target_link_libraries(exobalance-drive-sim PRIVATE exo_app_wiring exo::hw exo::sim Qt6::Core)
