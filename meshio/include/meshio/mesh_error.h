// The one error type of meshio: what is wrong with an input, and a hint to fix it.
// tools/ prints it as `error: FILE: what (hint)`.
#pragma once
#include <stdexcept>
#include <string>

namespace meshio {

class MeshError : public std::runtime_error {
 public:
  MeshError(const std::string& what, const std::string& hint = "")
      : std::runtime_error(what), hint_(hint) {}
  const std::string& hint() const { return hint_; }

 private:
  std::string hint_;
};

}  // namespace meshio
