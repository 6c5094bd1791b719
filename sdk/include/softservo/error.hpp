// softservo/error.hpp — the exceptions that cross the plugin boundary.
//
// Plugins throw only at construction, in start()/reset() and in other set-up
// calls documented as "may throw". Methods that run in the control loop never
// throw: they report through their return value (see Status in types.hpp).
#pragma once

#include <stdexcept>
#include <string>

namespace softservo {

// Base of every softservo error. what() is one readable line.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A configuration value a component cannot accept. `key` is the parameter's
// name as declared (e.g. "limit" or "object.young_modulus"); the host turns
// it into file:line:column of the offending value.
class ConfigError : public Error {
 public:
  ConfigError(std::string key, const std::string& message) : Error(message), key_(std::move(key)) {}
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

// A set-up call gave up because the host was asked to stop
// (softservo/interrupt.hpp): not a failure of the component; the run ends
// with stop_reason "interrupted".
class Interrupted : public Error {
 public:
  using Error::Error;
};

// Loading or describing a plugin library failed.
class PluginError : public Error {
 public:
  using Error::Error;
};

}  // namespace softservo
