// Escaping of control characters in messages: what a terminal would act on becomes visible text,
// UTF-8 and plain text stay as they are.
#include "app/terminal_text.hpp"

#include <gtest/gtest.h>

namespace softik::app {
namespace {

TEST(EscapeForTerminal, ControlsBecomeVisibleEscapes) {
  EXPECT_EQ(escape_for_terminal("a\x1b[31mb"), "a\\x1b[31mb");
  EXPECT_EQ(escape_for_terminal("line\nfake: error\r"), "line\\nfake: error\\r");
  EXPECT_EQ(escape_for_terminal(std::string("nul\0tab\tdel\x7f", 12)), "nul\\x00tab\\tdel\\x7f");
  EXPECT_EQ(escape_for_terminal("\xC2\x9B"
                                "2J"),
            "\\u009b2J");  // C1 CSI as UTF-8
  EXPECT_EQ(escape_for_terminal("\x9B"
                                "2J"),
            "\\x9b2J");  // raw 8-bit CSI
  EXPECT_EQ(escape_for_terminal("abc\xE2\x80\xAE"
                                "cba"),
            "abc\\u202ecba");                                // right-to-left override
  EXPECT_EQ(escape_for_terminal("\xF0\x9F"), "\\xf0\\x9f");  // truncated sequence
  EXPECT_EQ(escape_for_terminal("\xC0\xAF"), "\\xc0\\xaf");  // overlong '/'
}

TEST(EscapeForTerminal, TextAndUtf8AreKept) {
  EXPECT_EQ(escape_for_terminal("scene.toml:3:9: robot.links: is 0"),
            "scene.toml:3:9: robot.links: is 0");
  EXPECT_EQ(escape_for_terminal("Bewegung \xC3\xBC \xE2\x86\x92 \xF0\x9F\xA4\x96"),
            "Bewegung \xC3\xBC \xE2\x86\x92 \xF0\x9F\xA4\x96");
  EXPECT_EQ(escape_for_terminal(""), "");
}

}  // namespace
}  // namespace softik::app
