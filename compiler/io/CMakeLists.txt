# mien_io: writing a file atomically (a temporary beside it, fsync, rename), for the compiler side
# (WAV files in speech/, every output of tools/mien). runtime/src/atomic_file.cpp is its own.
add_library(mien_io STATIC atomic_write.cpp)
target_include_directories(mien_io PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(mien_io PRIVATE ${MIEN_WARNINGS})
