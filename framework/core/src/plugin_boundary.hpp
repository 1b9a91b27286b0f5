// Plugin code that runs while a tree's data or a controller is set up (createWorkspace): a value it throws that is not
// a std::exception becomes an Error naming the node or part and the call, never an escaping unknown value.
#pragma once

#include <exception>
#include <string>

#include "rmpkit/errors.hpp"

namespace rmpkit {

/// make()'s result. A std::exception passes unchanged (its message is the plugin's, and plugin tests check it); any
/// other value becomes Error(what_is_called + " threw a value that is not a std::exception"), what_is_called naming
/// the node or part and the call ("/tree/a (rmp/x): error: createWorkspace()").
template <typename Make>
auto callAtSetUp(const std::string& what_is_called, Make&& make) -> decltype(make()) {
  try {
    return make();
  } catch (const std::exception&) {
    throw;
  } catch (...) {
    throw Error(what_is_called + " threw a value that is not a std::exception");
  }
}

}  // namespace rmpkit
