#pragma once
// The number of fields of an aggregate (a config struct), by counting how many initializers its
// brace initialization takes. With it a test can tell that every field of a config is declared in
// its parameter table, without a list of the fields that would go stale. Not for structs with
// std::optional members (the conversion below is ambiguous there).
#include <cstddef>

namespace pgt::testing {

struct AnyField {
  template <class T>
  operator T() const;  // never called: only the conversion's existence matters
};

template <class T, class... A>
constexpr auto braces_take(int) -> decltype(T{A{}...}, true) {
  return true;
}
template <class T, class... A>
constexpr bool braces_take(...) {
  return false;
}

template <class T, class... A>
constexpr std::size_t field_count() {
  if constexpr (braces_take<T, A..., AnyField>(0)) return field_count<T, A..., AnyField>();
  else return sizeof...(A);
}

}  // namespace pgt::testing
