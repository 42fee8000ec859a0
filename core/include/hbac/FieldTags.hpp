#pragma once
// What a field list (hbac/Fields.hpp) says of a field beside its type. State headers include
// this; the JSON machinery that reads the tags is in Fields.hpp, for the sources that save and
// load.

namespace hbac::fields {

struct Range {
    double lo, hi;
};
struct Nullable {};
struct AsMatrix {};
struct NullAsEmpty {};
struct Optional {};
struct MayBeAbsent {};

} // namespace hbac::fields
