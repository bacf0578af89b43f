add_executable(mien main.cpp)
target_link_libraries(mien PRIVATE CLI11::CLI11)
