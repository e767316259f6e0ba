// Names as data: an enum's values and their names are declared once, in an X-macro list beside
// the enum (ETL's include/etl/enum_type.h keeps values and names together the same way). The
// enum, its name table and toString(), the decoders' range checks (enumDeclared) and
// name look-ups (enumFromName) all come from that one list:
//
//   #define GCMSC_SEGMENTS(X) X(kIdle, "idle") X(kNominal, "nominal") ...
//   enum class GcmscSegment : std::uint8_t { GCMSC_SEGMENTS(GCMSC_ENUMERATOR) };
//   GCMSC_ENUM_NAMES(GcmscSegment, GCMSC_SEGMENTS)
//
// A list entry is X(enumerator, "name", more...): further columns are for other users of the
// same list (the task-file key of a ParamField). An enum with explicit values uses
// X(enumerator, value, "name") with GCMSC_ENUMERATOR_AT and GCMSC_ENUM_NAMES_AT.
// GCMSC_ENUM_NAMES defines enumTable(E) in the enum's namespace, found by argument-dependent
// look-up from the templates below. Heap-free and constexpr; the look-ups are bounded loops over
// the table.
#pragma once

#include <cstddef>
#include <iterator>
#include <string_view>
#include <type_traits>

namespace gcmsc {

/// One declared value of an enum and its stable name.
template <class E>
struct EnumName {
  E value;
  const char* name;
};

/// The number of values E declares.
template <class E>
constexpr std::size_t enumCount() {
  return std::size(enumTable(E{}));
}

/// The stable name of v, or "unknown" for a value E does not declare.
template <class E>
constexpr const char* enumName(E v) {
  for (const EnumName<E>& e : enumTable(E{})) {
    if (e.value == v) return e.name;
  }
  return "unknown";
}

/// Is raw (for instance a received byte) one of the values E declares?
template <class E>
constexpr bool enumDeclared(std::underlying_type_t<E> raw) {
  for (const EnumName<E>& e : enumTable(E{})) {
    if (static_cast<std::underlying_type_t<E>>(e.value) == raw) return true;
  }
  return false;
}

/// Is v one of the values E declares?
template <class E>
constexpr bool enumDeclared(E v) {
  return enumDeclared<E>(static_cast<std::underlying_type_t<E>>(v));
}

/// The value named `name`; false (out unchanged) if E has no such name.
template <class E>
constexpr bool enumFromName(std::string_view name, E& out) {
  for (const EnumName<E>& e : enumTable(E{})) {
    if (name == e.name) {
      out = e.value;
      return true;
    }
  }
  return false;
}

}  // namespace gcmsc

/// X for an enum's declaration: `kName,` (values 0, 1, 2, ... in list order).
#define GCMSC_ENUMERATOR(id, ...) id,
/// X for an enum with explicit values: `kName = value,`.
#define GCMSC_ENUMERATOR_AT(id, value, ...) id = value,

#define GCMSC_ENUM_ENTRY_(id, name, ...) {E::id, name},
#define GCMSC_ENUM_ENTRY_AT_(id, value, name, ...) {E::id, name},

/// The name table of Enum from its list, enumTable(Enum) for the look-ups above and
/// toString(Enum), the stable name ("unknown" for an undeclared value).
#define GCMSC_ENUM_NAMES(Enum, LIST) GCMSC_ENUM_TABLE_(Enum, LIST, GCMSC_ENUM_ENTRY_)
/// The same for a list of X(enumerator, value, "name").
#define GCMSC_ENUM_NAMES_AT(Enum, LIST) GCMSC_ENUM_TABLE_(Enum, LIST, GCMSC_ENUM_ENTRY_AT_)

#define GCMSC_ENUM_TABLE_(Enum, LIST, ENTRY)                        \
  struct Enum##Names {                                              \
    using E = Enum;                                                 \
    static constexpr ::gcmsc::EnumName<E> kTable[] = {LIST(ENTRY)}; \
  };                                                                \
  constexpr const auto& enumTable(Enum) {                           \
    return Enum##Names::kTable;                                     \
  }                                                                 \
  constexpr const char* toString(Enum v) {                          \
    return ::gcmsc::enumName(v);                                    \
  }
