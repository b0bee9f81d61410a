#pragma once
// A decoded message of a known type as named fields, in IDL declaration order, for CSV export: scalars and
// strings have one value; a sequence named `q` has one value per element, exported as columns q1..qN.
// Doubles are written with 17 significant digits (they read back to the same bits), integers in decimal,
// booleans and enums as numbers, strings as their text.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "ntvarm/recorder/known_types.hpp"

namespace ntvarm::recorder {

// What the text of a value stands for, so that a numeric consumer (the Python reader) parses it back
// exactly: reals were written with 17 significant digits, integers (booleans, enums) in decimal.
enum class FieldKind { real, integer, text };

struct Field {
  std::string name;
  bool sequence = false;
  std::vector<std::string> values;
  FieldKind kind = FieldKind::text;
};

// Throws std::invalid_argument when the bytes are not a valid sample of the type.
std::vector<Field> decode_fields(const KnownType& type, std::span<const std::byte> cdr);

}  // namespace ntvarm::recorder
