# The rooms' includes read from the sources (no library of the project linked: it reads files).
pgt_gtest_binary(architecture_tests SOURCES includes_test.cpp)
