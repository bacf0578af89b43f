# A project that uses an installed (or built) Mien: find_package + mien_add_scripts.
# tests/cmake_package/run_test.sh builds it and checks what an edit rebuilds.
cmake_minimum_required(VERSION 3.20)
project(MienConsumer NONE)

find_package(Mien 0.1 REQUIRED)

set(scenes scenes/greeting.mien scenes/ship.mien scenes/wince.mien scenes/aligned.mien)
# Timelines: build/scenes/*.json; crew.gestures comes from modules/ (-I), aligned.mien's word
# timing from timing/scenes/aligned.words.json.
mien_add_scripts(timelines SCRIPTS ${scenes} INCLUDE_DIRS modules TIMING_DIR timing OUT_VAR timeline_files)
# The same scene as CSV samples in another folder, attached to the existing target.
mien_add_scripts(timelines SCRIPTS scenes/greeting.mien FORMAT csv OUTPUT_DIR csv OPTIONS --fps 10)
# Lint stamps: build/scenes/*.lint.
mien_add_scripts(lint LINT SCRIPTS ${scenes} INCLUDE_DIRS modules TIMING_DIR timing)

list(LENGTH timeline_files count)
message(STATUS "mien_add_scripts: ${count} timelines")
