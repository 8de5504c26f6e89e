// Text from outside (file names, file contents) made safe to print on a terminal: control
// characters and escape sequences in a hostile file name must not reach it (they can rewrite
// the screen, set the window title or hide the rest of a message).
#pragma once

#include <string>
#include <string_view>

namespace vvrt::cli {

// C0 controls (newline and tab included), DEL, the C1 controls U+0080..U+009F and bytes that
// are not valid UTF-8 become \xHH; everything else, non-ASCII letters included, is kept.
std::string terminalSafe(std::string_view text);

}  // namespace vvrt::cli
