#pragma once
// Text from scene files, paths and libraries is shown in error messages; escape_for_terminal()
// makes it inert before it reaches a terminal: C0 controls (ESC sequences, carriage returns,
// newlines that could forge a line), DEL, C1 controls (U+0080..U+009F, e.g. the 8-bit CSI), the
// bidirectional overrides (U+202A..U+202E, U+2066..U+2069) and bytes that are not UTF-8 become
// visible escapes (\x1b, \n, \u009b); everything else, UTF-8 included, is kept.
#include <string>
#include <string_view>

namespace softik::app {

std::string escape_for_terminal(std::string_view text);

}  // namespace softik::app
