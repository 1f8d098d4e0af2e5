// Translation unit for checks.hpp (keeps the library non-empty).
#include "report/checks.hpp"
