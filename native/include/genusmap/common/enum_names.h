#pragma once
/// @file enum_names.h
/// One name per enumerator, written once in a table next to the enum: to_string and from_string read it, and the
/// Python binding exposes it, so an option's accepted names are never kept by hand in a second place.
///
/// Declare the table in the enum's own header, right after the enum, listing every enumerator in declaration order
/// (checked at compile time) with the name the user types or reads:
///
///   enum class BoundaryShape { circle, square };
///   template <>
///   struct EnumNames<BoundaryShape> {
///     static constexpr const char* option = "boundary";  // the option's name in messages (and in Python)
///     static constexpr std::array<EnumName<BoundaryShape>, 2> names{
///         {{BoundaryShape::circle, "circle"}, {BoundaryShape::square, "square"}}};
///   };
///
/// Then to_string(BoundaryShape::square) is "square" and from_string<BoundaryShape>("cube") throws
/// std::invalid_argument("boundary must be 'circle' or 'square', got 'cube'").

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace genusmap {

/// One row of a name table: an enumerator and its name.
template <class E>
struct EnumName {
  E value;
  const char* name;
};

/// The name table of enum E; specialise it next to E (see the file comment). The primary template has no table.
template <class E>
struct EnumNames {};

/// True for an enum with a name table.
template <class E, class = void>
struct has_enum_names : std::false_type {};
template <class E>
struct has_enum_names<E, std::void_t<decltype(EnumNames<E>::names), decltype(EnumNames<E>::option)>> : std::true_type {
};
template <class E>
inline constexpr bool has_enum_names_v = has_enum_names<E>::value;

namespace detail {

constexpr bool same_name(const char* a, const char* b) {
  for (; *a != '\0' || *b != '\0'; ++a, ++b)
    if (*a != *b) return false;
  return true;
}

/// The table lists the enumerators 0, 1, 2, ... in order, each once, with distinct non-empty names.
template <class E>
constexpr bool table_is_ordered() {
  const auto& names = EnumNames<E>::names;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (static_cast<std::size_t>(names[i].value) != i || names[i].name == nullptr || names[i].name[0] == '\0')
      return false;
    for (std::size_t j = 0; j < i; ++j)
      if (same_name(names[i].name, names[j].name)) return false;
  }
  return true;
}

}  // namespace detail

/// Every name of E's table, in the enum's order.
template <class E, class = std::enable_if_t<has_enum_names_v<E>>>
std::vector<std::string> enum_names() {
  static_assert(detail::table_is_ordered<E>(), "EnumNames<E>::names must list every enumerator in order, once");
  std::vector<std::string> out;
  for (const EnumName<E>& row : EnumNames<E>::names) out.emplace_back(row.name);
  return out;
}

/// The accepted names quoted for a message: "'a'", "'a' or 'b'", "'a', 'b' or 'c'".
template <class E, class = std::enable_if_t<has_enum_names_v<E>>>
std::string quoted_enum_names() {
  const std::vector<std::string> names = enum_names<E>();
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += "'" + names[i] + "'";
  }
  return out;
}

/// The name of `value`. Throws std::invalid_argument for a value outside the enum's table.
template <class E, class = std::enable_if_t<has_enum_names_v<E>>>
std::string to_string(E value) {
  static_assert(detail::table_is_ordered<E>(), "EnumNames<E>::names must list every enumerator in order, once");
  const auto& names = EnumNames<E>::names;
  const auto index = static_cast<std::size_t>(value);
  if (index >= names.size())
    throw std::invalid_argument(std::string(EnumNames<E>::option) + " value " + std::to_string(index) + " has no name");
  return names[index].name;
}

/// The enumerator named `name`. Throws std::invalid_argument naming the option and listing the accepted names,
/// e.g. "method must be 'auto', 'tutte' or 'bff', got 'lscm'".
template <class E, class = std::enable_if_t<has_enum_names_v<E>>>
E from_string(std::string_view name) {
  static_assert(detail::table_is_ordered<E>(), "EnumNames<E>::names must list every enumerator in order, once");
  for (const EnumName<E>& row : EnumNames<E>::names)
    if (name == row.name) return row.value;
  throw std::invalid_argument(std::string(EnumNames<E>::option) + " must be " + quoted_enum_names<E>() + ", got '" +
                              std::string(name) + "'");
}

}  // namespace genusmap
