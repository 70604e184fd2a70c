fracmap_test(test_contact_law test_contact_law.cpp LIBS fracmap::engine)
fracmap_test(test_dynamics test_dynamics.cpp LIBS fracmap::engine)
fracmap_test(test_genesis test_genesis.cpp LIBS fracmap::engine)
fracmap_test(test_wave test_wave.cpp LIBS fracmap::engine)
fracmap_test(test_graded test_graded.cpp LIBS fracmap::engine)
fracmap_test(test_absorbing test_absorbing.cpp LIBS fracmap::engine)
fracmap_test(test_labtest test_labtest.cpp LIBS fracmap::engine)
fracmap_test(test_seismic test_seismic.cpp LIBS fracmap::engine)
fracmap_test(test_magnitudes test_magnitudes.cpp LIBS fracmap::engine)
fracmap_test(test_classify test_classify.cpp LIBS fracmap::engine)
fracmap_test(test_band_sides test_band_sides.cpp LIBS fracmap::engine)
fracmap_test(test_prefracture test_prefracture.cpp LIBS fracmap::engine)
fracmap_test(test_joints test_joints.cpp LIBS fracmap::engine)
fracmap_test(test_fluid test_fluid.cpp LIBS fracmap::engine TBB::tbb)  # includes engine/parallel.h
fracmap_test(test_field_metrics test_field_metrics.cpp LIBS fracmap::engine)
# Golden values (tests/engine/golden/, decision 0025): bit-exact state after
# short scenes; FRACMAP_REGENERATE_GOLDEN=1 rewrites them (model version bump).
fracmap_test(test_golden test_golden.cpp LIBS fracmap::engine)
target_compile_definitions(test_golden PRIVATE
  FRACMAP_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden"
  FRACMAP_MODEL_VERSION="${FRACMAP_MODEL_VERSION}")
