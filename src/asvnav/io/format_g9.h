#pragma once
// A double as printf's %.9g writes it (9 significant digits, trailing zeros dropped), the form
// of every number in asvnav's CSV files. The text is exactly std::to_chars(general, 9)'s; it is
// faster, because formatting estimates.csv's numbers is most of the pipeline's output thread.
#include <charconv>

namespace asvnav::io {

/// Writes v into [first, last) as std::to_chars(first, last, v, std::chars_format::general, 9)
/// does and returns the same result (at most 16 characters). Given 18 bytes or more, it may
/// also write bytes of [result.ptr, first + 18).
std::to_chars_result to_chars_g9(char* first, char* last, double v);

} // namespace asvnav::io
