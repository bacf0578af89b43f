# The lint benchmark's build: one `mien lint` per generated script through mien_add_scripts(LINT),
# configured and timed by run.sh. MIEN_CORPUS_DIR is the folder generate.py wrote, MIEN_LINT_OPTIONS
# the arguments run.sh also gives the single `mien lint` process.
cmake_minimum_required(VERSION 3.20)
project(MienLintCorpus NONE)

find_package(Mien REQUIRED)
if(NOT MIEN_CORPUS_DIR)
  message(FATAL_ERROR "set -DMIEN_CORPUS_DIR=<folder of generated scripts>")
endif()
file(GLOB scripts "${MIEN_CORPUS_DIR}/*.mien")
list(LENGTH scripts count)
if(count EQUAL 0)
  message(FATAL_ERROR "no .mien script in ${MIEN_CORPUS_DIR}")
endif()
mien_add_scripts(lint LINT SCRIPTS ${scripts} OUTPUT_DIR stamps OPTIONS ${MIEN_LINT_OPTIONS})
message(STATUS "lint corpus: ${count} scripts")
