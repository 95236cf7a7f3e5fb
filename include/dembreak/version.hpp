// dembreak's version; CMakeLists.txt reads the project version from these lines.
#pragma once

namespace dembreak {

inline constexpr int version_major = 0;
inline constexpr int version_minor = 1;
inline constexpr int version_patch = 0;
inline constexpr const char* version_string = "0.1.0";

} // namespace dembreak
