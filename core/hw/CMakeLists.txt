# exo::hw — CANopen CiA 402 master over Qt SerialBus, drive and sensor simulators, and the CAN
# session backend (docs/architecture.md). QtCore + QtSerialBus, and exo::control /
# exo::geometry / exo::session (Backend, RobotState, ConvexPolygon, SessionEvent) only: no
# Widgets, no MuJoCo.
exo_add_library(hw
  sdo_codec.cpp sdo_abort.cpp sdo_client.cpp sdo_server.cpp object_dictionary.cpp
  emcy.cpp cia402.cpp pdo_mapping.cpp drive_config.cpp joint_drive_config.cpp
  sensor_frames.cpp
  canopen_slave.cpp drive_node.cpp sensor_node.cpp
  can_bus.cpp master_setup.cpp canopen_master.cpp master_phases.cpp master_cycle.cpp
  frame_audit.cpp insole_support.cpp can_backend.cpp)
target_link_libraries(exo_hw PUBLIC Qt6::Core Qt6::SerialBus exo::control exo::geometry exo::session)
