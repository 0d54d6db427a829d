cubist_add_gtest(base_fit_test SOURCES base_fit_test.cpp LIBS cubist_baker OpenSubdiv::osdCPU)
