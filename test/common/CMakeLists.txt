pdlvo_add_gtest(test_median SOURCES test_median.cc LIBS pdlvo_common)
