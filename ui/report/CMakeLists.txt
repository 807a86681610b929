# exo::ui_report — trial reports: the comparison data model (plain structs, no widgets, shared
# with the GUI), its CSV, and the PDF drawn with QPainter onto QPdfWriter (Qt Gui).
exo_add_library(ui_report trial_comparison.cpp trial_loader.cpp report_csv.cpp plot_painter.cpp
  report_pdf.cpp patient_progress.cpp)
target_link_libraries(exo_ui_report PUBLIC exo::metrics exo::database Qt6::Gui PRIVATE exo::control)
