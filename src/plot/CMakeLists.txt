# Figures drawn with gnuplot (PNG, SVG, the script and the CSV behind each):
# used by the run loop (a run's learning curve) and by the study report.
add_library(qpole_figure figure.cc)
target_link_libraries(qpole_figure PUBLIC qpole_core)
target_link_libraries(qpole_all INTERFACE qpole_figure)
qpole_test(figure_test SOURCES figure_test.cc LIBS qpole_figure)
