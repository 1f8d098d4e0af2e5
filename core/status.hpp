#pragma once
// Error channels (see docs/ARCHITECTURE.md):
//  1. programmer errors: SOFTIK_CHECK throws std::logic_error with "expected ..., got ...";
//  2. expected failures: returned as Status / Result<T> with a message naming the place (the
//     app maps the kind to an exit code, app/exit_code.hpp);
//  3. numerical outcomes: plain data in result structs (IkPoint::converged, SimLog::warnings).
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace softik {

enum class ErrorKind { InvalidInput, Runtime };

struct Error {
  ErrorKind kind = ErrorKind::Runtime;
  std::string message;
};

inline Error invalid_input(std::string message) {
  return {ErrorKind::InvalidInput, std::move(message)};
}
inline Error runtime_error(std::string message) { return {ErrorKind::Runtime, std::move(message)}; }

// Success, or one Error.
class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(Error e) : error_(std::move(e)), ok_(false) {}  // NOLINT: implicit by design
  bool ok() const { return ok_; }
  const Error& error() const { return error_; }
  static Status success() { return {}; }

 private:
  Error error_;
  bool ok_ = true;
};

// A value, or one Error.
template <class T>
class [[nodiscard]] Result {
 public:
  Result(T value) : v_(std::move(value)) {}  // NOLINT
  Result(Error e) : v_(std::move(e)) {}      // NOLINT
  bool ok() const { return v_.index() == 0; }
  const T& value() const& { return std::get<0>(v_); }
  T& value() & { return std::get<0>(v_); }
  T&& value() && { return std::get<0>(std::move(v_)); }
  const Error& error() const { return std::get<1>(v_); }
  Status status() const { return ok() ? Status() : Status(error()); }

 private:
  std::variant<T, Error> v_;
};

}  // namespace softik

// Programmer-error check: SOFTIK_CHECK(cond, "message"); throws std::logic_error.
#define SOFTIK_CHECK(cond, msg)                                                                \
  do {                                                                                         \
    if (!(cond)) {                                                                             \
      std::ostringstream softik_check_os_;                                                     \
      softik_check_os_ << __FILE__ << ":" << __LINE__ << ": check failed: " #cond ": " << msg; \
      throw std::logic_error(softik_check_os_.str());                                          \
    }                                                                                          \
  } while (0)

// Size check with "expected N, got M".
#define SOFTIK_CHECK_SIZE(actual, expected) \
  SOFTIK_CHECK((actual) == (expected), "expected " << (expected) << ", got " << (actual))
