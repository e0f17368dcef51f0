#pragma once
/// @file
/// The program's version, in one place: written as "raildyn_version" into
/// every summary.json, printed by `raildyn --version` and exported as the
/// Python module's `__version__`. It must equal CMakeLists.txt's
/// project(VERSION …); tests/core/test_version.cpp checks that.

namespace raildyn {

inline constexpr const char* kVersion = "0.1.0";

}  // namespace raildyn
