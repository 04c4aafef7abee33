// Empty: the one source of the targets that exist to build a precompiled header
// (dexplore_core_pch in cpp/CMakeLists.txt, dexplore_test_pch in tests/cpp/CMakeLists.txt).
