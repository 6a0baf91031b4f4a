// The library file: JSON with a format name and version, read with validation that names the bad
// field (`templates/3/clumps/0/spheres_m/2: radius must be positive`).
#pragma once
#include <stdexcept>
#include <string>

#include "clumplib/Library.h"

namespace clumplib {

class LibraryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Output: the JSON text of the library (spheres in the body frame, mass models in SI).
std::string library_to_json(const Library& lib);
// Inputs: JSON text; `file` names the source in messages. Throws LibraryError
// "FILE: FIELD: what" for invalid JSON, another format or version, a missing key, a wrong type,
// NaN or a non-physical value.
Library library_from_json(const std::string& text, const std::string& file);

// Atomic write (temporary file, then rename) and read; errors as LibraryError.
void write_library(const std::string& path, const Library& lib);
Library read_library(const std::string& path);

}  // namespace clumplib
