// The pre-parse scan of scene text: size, key depth and length, value nesting (one pass, no
// allocation beyond the nesting stack).
#include "app/toml_prescan.hpp"

#include <algorithm>
#include <vector>

#include "render/media/input_file.hpp"

namespace softik::app {
namespace {

class Scanner {
 public:
  Scanner(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  Status run() {
    start_key();
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (c == '\n') {
        newline();
        continue;
      }
      if (c == ' ' || c == '\t' || c == '\r') {
        advance();
        continue;
      }
      if (c == '#') {
        while (i_ < text_.size() && text_[i_] != '\n') advance();
        continue;
      }
      if (c == '"' || c == '\'') {
        const std::size_t length = skip_string();
        if (in_key_ && !key_char(length)) return error_;
        continue;
      }
      if (in_key_) {
        if (!key_token(c)) return error_;
      } else if (!value_token(c)) {
        return error_;
      }
    }
    return Status::success();
  }

 private:
  // Keys ----------------------------------------------------------------------------------------
  void start_key() {
    in_key_ = true;
    key_parts_ = 0;
    key_length_ = 0;
  }

  // One character of a key outside quotes (or a whole quoted part of `length` characters).
  bool key_char(std::size_t length) {
    if (key_parts_ == 0) key_parts_ = 1;
    key_length_ += length;
    if (key_length_ > kMaxTomlKeyLength)
      return fail("a key longer than " + std::to_string(kMaxTomlKeyLength) + " characters",
                  "keys of at most " + std::to_string(kMaxTomlKeyLength) + " characters");
    return true;
  }

  bool key_token(char c) {
    const bool at_line_start = key_parts_ == 0 && stack_.empty() && !header_;
    if (c == '[' && at_line_start) {  // a table header [a.b] or [[a.b]]
      header_ = true;
      advance();
      if (i_ < text_.size() && text_[i_] == '[') advance();
      return true;
    }
    if (c == ']' && header_) {
      header_ = false;
      in_key_ = false;  // the rest of the line is a comment or nothing
      advance();
      return true;
    }
    if (c == '=') {
      in_key_ = false;
      advance();
      return true;
    }
    if (c == '}' && !stack_.empty() && stack_.back() == '{') {  // an empty inline table {}
      in_key_ = false;
      return value_token(c);
    }
    if (c == '.') {
      ++key_parts_;
      if (key_parts_ > kMaxTomlKeyParts)
        return fail("a key with more than " + std::to_string(kMaxTomlKeyParts) + " dotted parts",
                    "at most " + std::to_string(kMaxTomlKeyParts) +
                        " parts (a scene's deepest key, [ik.secondary], has 2)");
      advance();
      return true;
    }
    advance();
    return key_char(1);
  }

  // Values --------------------------------------------------------------------------------------
  bool value_token(char c) {
    advance();
    if (c == '[' || c == '{') {
      stack_.push_back(c);
      if (stack_.size() > kMaxTomlNesting)
        return fail("arrays and inline tables nested more than " + std::to_string(kMaxTomlNesting) +
                        " deep",
                    "at most " + std::to_string(kMaxTomlNesting) + " levels of nesting");
      if (c == '{') start_key();
    } else if ((c == ']' || c == '}') && !stack_.empty()) {
      stack_.pop_back();
    } else if (c == ',' && !stack_.empty() && stack_.back() == '{') {
      start_key();
    }
    return true;
  }

  // Strings: skips one, returns its length in bytes (for key lengths). Unterminated strings end
  // the scan quietly: the parser reports them.
  std::size_t skip_string() {
    const char quote = text_[i_];
    const bool literal = quote == '\'';
    const bool multi = text_.substr(i_, 3) == std::string(3, quote);
    const std::size_t start = i_;
    for (std::size_t k = 0; k < (multi ? 3u : 1u); ++k) advance();
    while (i_ < text_.size()) {
      const char c = text_[i_];
      if (!literal && c == '\\') {
        advance();
        if (i_ < text_.size()) text_[i_] == '\n' ? newline_in_string() : advance();
        continue;
      }
      if (c == '\n') {
        if (!multi) break;  // a single-line string cannot continue
        newline_in_string();
        continue;
      }
      if (c == quote) {
        if (!multi) {
          advance();
          break;
        }
        // A run of 3 to 5 quotes closes a multi-line string ("""a""""" is a"").
        std::size_t run = 0;
        while (i_ + run < text_.size() && text_[i_ + run] == quote) ++run;
        for (std::size_t k = 0; k < (run >= 3 ? std::min<std::size_t>(run, 5) : run); ++k)
          advance();
        if (run >= 3) break;
        continue;
      }
      advance();
    }
    return i_ - start;
  }

  // Places ---------------------------------------------------------------------------------------
  void advance() {
    ++i_;
    ++column_;
  }
  void newline_in_string() {
    ++i_;
    ++line_;
    column_ = 1;
  }
  void newline() {
    newline_in_string();
    header_ = false;
    if (stack_.empty()) start_key();
  }

  bool fail(const std::string& what, const std::string& expected) {
    error_ = invalid_input(file_ + ":" + std::to_string(line_) + ":" + std::to_string(column_) +
                           ": " + what + " (expected " + expected + ")");
    return false;
  }

  std::string_view text_;
  const std::string& file_;
  std::size_t i_ = 0, line_ = 1, column_ = 1;
  bool in_key_ = true, header_ = false;
  std::size_t key_parts_ = 0, key_length_ = 0;
  std::vector<char> stack_;  // open '[' and '{' of values
  Status error_;
};

}  // namespace

Status prescan_toml(std::string_view text, const std::string& file) {
  if (text.size() > media::kMaxSceneFileBytes)
    return invalid_input(file + ": is " + std::to_string(text.size()) + " bytes, over the " +
                         media::describe_bytes(media::kMaxSceneFileBytes) +
                         " limit of a scene file (expected a scene of at most " +
                         media::describe_bytes(media::kMaxSceneFileBytes) + ")");
  return Scanner(text, file).run();
}

}  // namespace softik::app
