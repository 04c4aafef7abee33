// Empty: the executable dexplore_test_pch exists to build the tests' precompiled header
// (tests/cpp/CMakeLists.txt); it holds no test.
