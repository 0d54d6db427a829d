# cubist-edit: its document, replay files and live segmentation in-process, and whole sessions
# replayed under Xvfb on lavapipe (skipped, with a message, without xvfb-run).
cubist_add_gtest(editor_unit_test
  SOURCES editor_unit_test.cpp
  LIBS cubist_editor)

find_program(CUBIST_XVFB_RUN xvfb-run)
find_program(CUBIST_OIIOTOOL oiiotool)
cubist_add_gtest(editor_replay_test
  SOURCES editor_replay_test.cpp
  LIBS cubist_editor cubist_runtime_test_support cubist_openimageio nlohmann_json::nlohmann_json
  PROPERTIES TIMEOUT 400 LABELS golden)
target_compile_definitions(editor_replay_test PRIVATE CUBIST_EDIT_EXE="$<TARGET_FILE:cubist-edit>"
  CUBIST_XVFB_RUN="${CUBIST_XVFB_RUN}" CUBIST_OIIOTOOL="${CUBIST_OIIOTOOL}")
add_dependencies(editor_replay_test cubist-edit)
