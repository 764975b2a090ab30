p3dx_add_test(report_plot_test SOURCES plot_test.cpp LIBS p3dx::report TIMEOUT 60)
