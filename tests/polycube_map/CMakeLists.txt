cubist_add_gtest(polycube_map_test SOURCES disc_map_test.cpp unfolded_flips_test.cpp LIBS cubist_baker)
cubist_add_gtest(polycube_map_pipeline_test SOURCES map_pipeline_test.cpp LIBS cubist_baker)
cubist_add_gtest(tunnel_loops_test SOURCES tunnel_loops_test.cpp ../support/generated_meshes.cpp LIBS cubist_baker)
cubist_add_gtest(auto_polycube_test SOURCES auto_polycube_test.cpp ../support/generated_meshes.cpp LIBS cubist_baker)
