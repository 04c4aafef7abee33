// Empty: the object library dexplore_core_pch exists to build the area libraries' precompiled
// header (cpp/CMakeLists.txt).
