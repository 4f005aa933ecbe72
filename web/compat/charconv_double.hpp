#pragma once
// The web build only (force-included, web/web.cmake): the libc++ of Debian's emscripten
// 3.1.6 has no std::from_chars for floating point, which src/ uses to read state files
// and checkpoints. This declares it; web/compat/charconv_double.cpp implements it with
// musl's strtod (correctly rounded, "C" locale), with from_chars' rules: no leading
// whitespace or '+', hex without "0x", the value untouched on failure.
#include <charconv>

namespace std {
from_chars_result from_chars(const char* first, const char* last, double& value,
                             chars_format format = chars_format::general);
}
