pltrack_add_test(test_tracker
  SOURCES
    test_params.cpp
    test_end_to_end.cpp
    test_filter.cpp
    test_addition.cpp
    test_chain.cpp
    test_unassigned_surface.cpp
    test_checks.cpp
    test_cli.cpp
    test_match_index.cpp
    test_parallel_loop.cpp
    extensions/test_extensions_off.cpp
    extensions/test_flanks.cpp
    extensions/test_centre_correction.cpp
    extensions/test_occupancy.cpp
    extensions/test_init_retry.cpp
    extensions/test_crossings.cpp
    extensions/test_scene_motion.cpp
    extensions/test_texture_under.cpp
    extensions/test_id_handover.cpp
    extensions/test_birth_join.cpp
    extensions/test_motion_model.cpp
    extensions/test_stall.cpp
    extensions/test_merge_evidence.cpp
  LIBS pltrack_pipeline pltrack_sim)

# Decoding ahead on a thread (tracker/read_ahead.hpp): small, so that the
# ThreadSanitizer stage (scripts/tsan.sh) builds it quickly.
pltrack_add_test(test_read_ahead
  SOURCES test_read_ahead.cpp
  LIBS pltrack_tracker)
