add_subdirectory(mien)
