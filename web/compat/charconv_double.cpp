#include "charconv_double.hpp"

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <string>

namespace std {

from_chars_result from_chars(const char* first, const char* last, double& value, chars_format format) {
    if (first == last || std::isspace(static_cast<unsigned char>(*first)) || *first == '+')
        return {first, errc::invalid_argument};
    const bool negative = *first == '-';
    const char* digits = first + (negative ? 1 : 0);
    if (format == chars_format::hex && last - digits >= 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X'))
        return {first, errc::invalid_argument};  // from_chars reads "0" of "0x1p3" only; refuse the prefix
    std::string text(digits, last);
    if (format == chars_format::hex) text.insert(0, "0x");
    if (negative) text.insert(0, "-");
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(text.c_str(), &end);
    std::size_t used = static_cast<std::size_t>(end - text.c_str());
    if (used == 0 || (format == chars_format::hex && used <= 2 + (negative ? 1u : 0u)))
        return {first, errc::invalid_argument};
    if (format == chars_format::hex) used -= 2;
    if (errno == ERANGE) return {first + used, errc::result_out_of_range};
    value = x;
    return {first + used, errc{}};
}

}  // namespace std
