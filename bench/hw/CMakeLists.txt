# its own main: the CAN buses need a QCoreApplication
exo_add_bench(can_cycle_bench can_cycle_bench.cpp exo::hw exo::session)
