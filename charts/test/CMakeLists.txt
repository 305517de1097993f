# rope::charts unit tests: one file per header.
rope_add_test(charts_chart_test SOURCES chart_test.cc DEPS rope::charts PNG::PNG TIMEOUT 120)
rope_add_test(charts_series_statistics_test SOURCES series_statistics_test.cc DEPS rope::charts)
