#pragma once
// The worse of a running worst error and a new one, for tests and the benchmark's checks: a NaN
// error counts as infinitely far. std::max(worst, NaN) returns worst, so with it a NaN result
// passes a `worst <= bound` check.
#include <cmath>
#include <limits>

namespace sinew::test {

template <class T>
T worse(T worst, T error) {
    if (std::isnan(error)) return std::numeric_limits<T>::infinity();
    return error > worst ? error : worst;
}

}  // namespace sinew::test
