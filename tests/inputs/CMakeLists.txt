# Tests of the polycube and strokes inputs (engine/polycube, baker/surface_query, baker/strokes).
cubist_add_gtest(inputs_test
  SOURCES polycube_test.cpp surface_query_test.cpp strokes_test.cpp
  LIBS cubist_baker)
