# Figures of the issue "Sessions": recorder throughput against raw inserts, DTW, trial report.
exo_add_bench(recorder_bench recorder_bench.cpp exo::database)
exo_add_bench(dtw_bench dtw_bench.cpp exo::metrics)
# the trial report of ui/report (exo_ui_report)
exo_add_bench(report_bench report_bench.cpp exo_ui_report Qt6::Gui)
