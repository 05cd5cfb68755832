add_executable(make_examples make_examples.cpp)
target_link_libraries(make_examples PRIVATE hexembed::cad)
