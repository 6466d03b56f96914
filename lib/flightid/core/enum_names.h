// Names of enumerators as they appear in files and messages: every option enum
// (flightid/core/fit_options.h, flightid/core/parameter_set.h) has a table of
// {value, name} pairs and ToString / FromString built from it, so the text of
// an enumerator is written in exactly one place.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace flightid {

template <typename E>
struct EnumName {
  E value;
  const char* name;
};

// The name of `value` in `table` ("" when absent: a CHECK-worthy bug).
template <typename E, size_t N>
const char* NameOf(const EnumName<E> (&table)[N], E value) {
  for (const auto& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "";
}

// The value named `name`; false (and *value untouched) when no entry has it.
template <typename E, size_t N>
bool ValueOf(const EnumName<E> (&table)[N], std::string_view name, E* value) {
  for (const auto& entry : table) {
    if (name == entry.name) {
      *value = entry.value;
      return true;
    }
  }
  return false;
}

// "a, b or c": the names of a table, for error messages.
template <typename E, size_t N>
std::string NamesOf(const EnumName<E> (&table)[N]) {
  std::string names;
  for (size_t i = 0; i < N; ++i) {
    if (i > 0) names += i + 1 == N ? " or " : ", ";
    names += table[i].name;
  }
  return names;
}

}  // namespace flightid
